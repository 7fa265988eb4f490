#include "sea_target_geolocation/core/memory.h"

#include <sys/mman.h>

#include <cstdint>

namespace sea_target_geolocation {

void adviseHugePages(const void* data, std::size_t bytes) {
  constexpr std::uintptr_t kHugePage = 2u << 20;
  if (bytes < 2 * kHugePage) return;
  // Only the whole 2 MB pages inside the block can be huge.
  const auto begin = (reinterpret_cast<std::uintptr_t>(data) + kHugePage - 1) & ~(kHugePage - 1);
  const auto end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(kHugePage - 1);
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);  // advice: failure is harmless
}

}  // namespace sea_target_geolocation
