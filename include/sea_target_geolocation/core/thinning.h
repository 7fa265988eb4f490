/**
 * @file thinning.h
 * @brief Every n-th element of a stream of unknown length in bounded memory.
 */
#pragma once

#include <cstdint>
#include <vector>

namespace sea_target_geolocation {

/**
 * @brief Offers the @p index-th element (0, 1, 2, … in order) of a stream to @p kept,
 * which holds the elements whose index is a multiple of @p every. When @p kept would
 * pass @p max elements, every other one is dropped and @p every doubles: the kept
 * elements stay evenly spread over the whole stream, never more than @p max (≥ 2).
 */
template <class T>
void keepThinned(std::vector<T>& kept, std::uint64_t& every, std::uint64_t index, const T& value, std::size_t max) {
  if (index % every != 0) return;
  kept.push_back(value);
  if (kept.size() <= max) return;
  std::size_t n = 0;
  for (std::size_t i = 0; i < kept.size(); i += 2) kept[n++] = kept[i];
  kept.resize(n);
  every *= 2;
}

}  // namespace sea_target_geolocation
