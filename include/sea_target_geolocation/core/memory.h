/**
 * @file memory.h
 * @brief Big arrays filled at once: reserved in one allocation, on transparent huge
 * pages where the kernel allows (page faults were a third of `process` in a VM).
 */
#pragma once

#include <cstddef>
#include <vector>

namespace sea_target_geolocation {

/// Lets the kernel back this memory with transparent huge pages (MADV_HUGEPAGE) when
/// it is big enough to matter; a no-op where THP is off or always on. Filling arrays
/// of tens of MB is otherwise dominated by page faults (measured: a third of
/// `process` on a one-hour flight in a VM); 2 MB pages take 512 times fewer.
void adviseHugePages(const void* data, std::size_t bytes);

/// Reserves @p v for @p n elements, on huge pages where that helps (above).
template <typename T>
void reserveLarge(std::vector<T>& v, std::size_t n) {
  v.reserve(n);
  adviseHugePages(v.data(), v.capacity() * sizeof(T));
}

}  // namespace sea_target_geolocation
