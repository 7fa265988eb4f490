#include "sea_target_geolocation/core/distribution.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace sea_target_geolocation {

namespace {

// Bins: 1024 per octave from 2^-20 (1e-6 m, 1e-6 relative) to 2^31; bin 0 holds what
// is below, the last what is above.
constexpr int kSteps = 1024, kMinExponent = -19, kMaxExponent = 31;
constexpr std::size_t kBins = static_cast<std::size_t>((kMaxExponent - kMinExponent + 1) * kSteps + 2);

const double kSmallest = std::ldexp(0.5, kMinExponent);

std::size_t binOf(double v) {
  if (!(v >= kSmallest)) return 0;
  // v = m·2^e with m in [0.5, 1) (frexp's form), read from the bits of a normal double
  // (every v ≥ kSmallest is one): e is the biased exponent − 1022, and the bin within
  // the octave, ⌊(m − 0.5)·2·kSteps⌋, is the top 10 bits of the stored fraction.
  std::uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  const int e = static_cast<int>((bits >> 52) & 0x7ff) - 1022;
  if (e > kMaxExponent) return kBins - 1;
  static_assert(kSteps == 1024, "the top 10 bits of the fraction");
  return 1 + static_cast<std::size_t>((e - kMinExponent) * kSteps) + static_cast<std::size_t>((bits >> 42) & 0x3ff);
}

/// [lower, upper) of a bin.
void boundsOf(std::size_t bin, double& lower, double& upper) {
  const std::size_t k = bin - 1;
  const int e = static_cast<int>(k / kSteps) + kMinExponent;
  const double step = static_cast<double>(k % kSteps);
  lower = std::ldexp(0.5 + step / (2 * kSteps), e);
  upper = std::ldexp(0.5 + (step + 1) / (2 * kSteps), e);
}

}  // namespace

void Distribution::add(double v) {
  min_ = count_ == 0 ? v : std::min(min_, v);
  max_ = count_ == 0 ? v : std::max(max_, v);
  ++count_;
  if (bins_.empty()) {
    values_.push_back(v);
    sorted_ = false;
    if (values_.size() > kExact) toHistogram();
    return;
  }
  count(binOf(v));
}

void Distribution::count(std::size_t b) {
  if (++bins_[b] == 0) carries_[b] += 1u << 16;
}

void Distribution::count(std::size_t b, std::uint64_t n) {
  const std::uint64_t total = binCount(b) + n;
  bins_[b] = static_cast<std::uint16_t>(total & 0xffff);
  if (total > 0xffff) carries_[b] = total - (total & 0xffff);
}

void Distribution::merge(const Distribution& other) {
  if (other.count_ == 0) return;
  min_ = count_ == 0 ? other.min_ : std::min(min_, other.min_);
  max_ = count_ == 0 ? other.max_ : std::max(max_, other.max_);
  count_ += other.count_;
  if (bins_.empty() && other.bins_.empty() && values_.size() + other.values_.size() <= kExact) {
    values_.insert(values_.end(), other.values_.begin(), other.values_.end());
    sorted_ = false;
    return;
  }
  // Past kExact values in all, as add() would be by now: a histogram.
  if (bins_.empty()) toHistogram();
  if (other.bins_.empty()) {
    for (double v : other.values_) count(binOf(v));
    return;
  }
  for (std::size_t b = 0; b < kBins; ++b) {
    if (other.bins_[b] != 0 || !other.carries_.empty()) {
      const std::uint64_t n = other.binCount(b);
      if (n != 0) count(b, n);
    }
  }
}

std::uint64_t Distribution::binCount(std::size_t b) const {
  if (carries_.empty()) return bins_[b];
  const auto carry = carries_.find(b);
  return bins_[b] + (carry == carries_.end() ? 0 : carry->second);
}

void Distribution::toHistogram() {
  bins_.assign(kBins, 0);
  for (double v : values_) count(binOf(v));
  std::vector<double>().swap(values_);
}

double Distribution::orderStatistic(std::uint64_t k) const {
  if (bins_.empty()) {
    if (!sorted_) {
      std::sort(values_.begin(), values_.end());
      sorted_ = true;
    }
    return values_[k];
  }
  if (k == 0) return min_;
  if (k + 1 == count_) return max_;
  std::uint64_t before = 0;
  for (std::size_t b = 0; b < kBins; ++b) {
    const std::uint64_t in_bin = binCount(b);
    if (before + in_bin <= k) {
      before += in_bin;
      continue;
    }
    double lower = min_, upper = max_;
    if (b > 0 && b + 1 < kBins) boundsOf(b, lower, upper);
    // The values of a bin spread evenly over it, each at the middle of its share.
    const double at = lower + (upper - lower) * (static_cast<double>(k - before) + 0.5) / static_cast<double>(in_bin);
    return std::clamp(at, min_, max_);
  }
  return max_;
}

namespace {

/// The percentile rule, once: position p/100·(n − 1) among the n values in order,
/// linearly between the order statistics either side (kth(k): the k-th smallest).
template <typename Kth>
double interpolatedPercentile(std::uint64_t n, double p, const Kth& kth) {
  if (n == 0) return 0.0;
  const double position = p / 100.0 * static_cast<double>(n - 1);
  const auto below = static_cast<std::uint64_t>(std::floor(position));
  const std::uint64_t above = std::min(below + 1, n - 1);
  const double a = kth(below);
  return a + (position - static_cast<double>(below)) * (kth(above) - a);
}

}  // namespace

double Distribution::percentile(double p) const {
  return interpolatedPercentile(count_, p, [this](std::uint64_t k) { return orderStatistic(k); });
}

double sortedPercentile(const std::vector<double>& sorted, double p) {
  return interpolatedPercentile(sorted.size(), p, [&sorted](std::uint64_t k) { return sorted[k]; });
}

double percentile(std::vector<double> values, double p) {
  std::sort(values.begin(), values.end());
  return sortedPercentile(values, p);
}

std::vector<std::uint64_t> Distribution::histogram(double lower, double upper, int n) const {
  std::vector<std::uint64_t> counts(static_cast<std::size_t>(n) + 2, 0);
  if (n <= 0 || !(upper > lower)) return counts;
  const double width = (upper - lower) / n;
  // Slots in value order: −1 below, 0 … n−1 the bins, n at or above; stored below at n, above at n+1.
  auto slotOf = [&](double v) -> int {
    if (v < lower) return -1;
    if (v >= upper) return n;
    return std::min(static_cast<int>((v - lower) / width), n - 1);
  };
  auto index = [n](int slot) { return static_cast<std::size_t>(slot < 0 ? n : slot == n ? n + 1 : slot); };
  if (bins_.empty()) {
    for (double v : values_) ++counts[index(slotOf(v))];
    return counts;
  }
  std::vector<double> shares(counts.size(), 0.0);
  for (std::size_t b = 0; b < kBins; ++b) {
    const auto in_bin = static_cast<double>(binCount(b));
    if (in_bin == 0) continue;
    double from = min_, to = max_;
    if (b > 0 && b + 1 < kBins) boundsOf(b, from, to);
    from = std::max(from, min_);
    to = std::min(to, max_);
    const int first = slotOf(from), last = slotOf(to);
    if (first == last || !(to > from)) {
      shares[index(first)] += in_bin;
      continue;
    }
    // The bin's values spread evenly over [from, to]: shared by overlap with each slot.
    for (int k = first; k <= last; ++k) {
      const double k_from = k < 0 ? -INFINITY : lower + width * k;
      const double k_to = k >= n ? INFINITY : k < 0 ? lower : lower + width * (k + 1);
      const double overlap = std::min(to, k_to) - std::max(from, k_from);
      if (overlap > 0) shares[index(k)] += in_bin * overlap / (to - from);
    }
  }
  for (std::size_t k = 0; k < counts.size(); ++k) counts[k] = static_cast<std::uint64_t>(std::llround(shares[k]));
  return counts;
}

}  // namespace sea_target_geolocation
