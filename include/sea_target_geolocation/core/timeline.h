/**
 * @file timeline.h
 * @brief Lookups by time, defined once: in a sequence sorted by its entries' `stamp`
 * (seconds), where a time falls — the first entry after it, the pair around it, the last
 * entry at or before it — and, in a map keyed by stamp, the entry nearest a time within
 * a tolerance. Every lookup by time goes through these: time matching (and so the live
 * standard inputs' orientations), truth tracks, KLV's frame-centre heights, the
 * overlay's and the viewer's results.
 */
#pragma once

#include <algorithm>
#include <cstddef>
#include <iterator>

namespace sea_target_geolocation::timeline {

/// Index of the first entry stamped after @p t (the size when none is).
template <typename Seq>
std::size_t firstAfter(const Seq& seq, double t) {
  const auto it = std::upper_bound(std::begin(seq), std::end(seq), t,
                                   [](double v, const auto& e) { return v < e.stamp; });
  return static_cast<std::size_t>(it - std::begin(seq));
}

/// Index of the first entry stamped at or after @p t (the size when none is).
template <typename Seq>
std::size_t firstAtOrAfter(const Seq& seq, double t) {
  const auto it = std::lower_bound(std::begin(seq), std::end(seq), t,
                                   [](const auto& e, double v) { return e.stamp < v; });
  return static_cast<std::size_t>(it - std::begin(seq));
}

/**
 * @brief firstAfter for a sequence sampled at a steady rate (a simulated or logged
 * track): the index guessed from @p t's place between the first and last stamps, and
 * its neighbours, are tried before the binary search. Same answer, fewer comparisons.
 */
template <typename Seq>
std::size_t firstAfterSteady(const Seq& seq, double t) {
  const std::size_t n = std::size(seq);
  if (n >= 2) {
    const double first = seq[0].stamp, span = seq[n - 1].stamp - first;
    if (span > 0.0 && t >= first && t <= seq[n - 1].stamp) {
      const auto guess = static_cast<std::size_t>((t - first) / span * static_cast<double>(n - 1)) + 1;
      for (std::size_t k = guess > 1 ? guess - 1 : 1; k < std::min(n, guess + 2); ++k) {
        if (t < seq[k].stamp && !(t < seq[k - 1].stamp)) return k;
      }
    }
  }
  return firstAfter(seq, t);
}

/// The index i of the pair (i, i + 1) to interpolate @p t between — or, before the
/// first or after the last entry, to extrapolate from: stamp[i] ≤ t < stamp[i + 1],
/// clamped to [0, n − 2]. The sequence holds at least two entries.
template <typename Seq>
std::size_t pairAround(const Seq& seq, double t) {
  const std::size_t i = firstAfter(seq, t);
  if (i == 0) return 0;
  return std::min(i - 1, std::size(seq) - 2);
}

/// The last entry stamped at or before @p t, or null.
template <typename Seq>
auto lastAtOrBefore(const Seq& seq, double t) -> decltype(&*std::begin(seq)) {
  const std::size_t i = firstAfter(seq, t);
  return i == 0 ? nullptr : &*(std::begin(seq) + static_cast<std::ptrdiff_t>(i - 1));
}

/**
 * @brief The entry of @p by_stamp (a std::map keyed by stamp) nearest to @p t within
 * @p tolerance_s, or end(): how an image meets the results of the same image when the
 * two are stamped by different clocks or rounded differently. @p final says whether a
 * later entry could still be nearer: only while no entry at or after @p t has arrived
 * (entries arrive in stamp order).
 */
template <typename Map>
typename Map::const_iterator nearestWithin(const Map& by_stamp, double t, double tolerance_s, bool* final) {
  auto after = by_stamp.lower_bound(t);
  if (final) *final = after != by_stamp.end();
  auto best = by_stamp.end();
  double best_gap = tolerance_s;
  if (after != by_stamp.end() && after->first - t <= best_gap) {
    best = after;
    best_gap = after->first - t;
  }
  if (after != by_stamp.begin()) {
    auto before = std::prev(after);
    if (t - before->first <= tolerance_s && (best == by_stamp.end() || t - before->first < best_gap)) best = before;
  }
  return best;
}

}  // namespace sea_target_geolocation::timeline
