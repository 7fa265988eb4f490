// Helpers shared by the libFuzzer targets: the readers take paths, so an input is
// written to a file in memory (/dev/shm) first.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

namespace sea_target_geolocation::fuzz {

inline std::string writeInput(const std::uint8_t* data, std::size_t size, const char* suffix) {
  static const std::string path = "/dev/shm/seageo_fuzz_" + std::to_string(::getpid()) + suffix;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) __builtin_trap();
  if (size) std::fwrite(data, 1, size, f);
  std::fclose(f);
  return path;
}

/// A value that must never leave a reader as a result.
inline void requireFinite(double v) {
  if (!(v == v) || v - v != 0) __builtin_trap();
}

}  // namespace sea_target_geolocation::fuzz
