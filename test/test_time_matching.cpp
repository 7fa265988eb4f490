// Time matching (SPEC §3.4): exact on linear motion, wrap-safe, slerp, offsets,
// gaps, the seed's nearest rule, and repairs of unsorted streams.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "sea_target_geolocation/time_matching.h"

namespace sea_target_geolocation {
namespace {

TimeMatchingConfig interpolate() { return TimeMatchingConfig{}; }
TimeMatchingConfig nearest() {
  TimeMatchingConfig c;
  c.mode = "nearest";
  return c;
}

std::vector<InsSample> linearIns(double t0, double dt, int n) {
  std::vector<InsSample> out;
  for (int i = 0; i < n; ++i) {
    const double t = t0 + i * dt;
    out.push_back({t, {38.0 + 1e-5 * i, 121.0 + 2e-5 * i, 150.0 + 0.3 * i, 10.0, 0.0, 0.0}});
  }
  return out;
}

TEST(Interpolation, ExactOnLinearMotion) {
  const InsMatcher m(linearIns(100.0, 0.02, 50), 0.0, interpolate());
  for (double t = 100.0; t <= 100.98; t += 0.0037) {
    const auto r = m.at(t);
    ASSERT_TRUE(r.ok) << r.why;
    const double i = (t - 100.0) / 0.02;
    EXPECT_NEAR(r.value.lat_deg, 38.0 + 1e-5 * i, 1e-12);
    EXPECT_NEAR(r.value.lon_deg, 121.0 + 2e-5 * i, 1e-12);
    EXPECT_NEAR(r.value.height_m, 150.0 + 0.3 * i, 1e-9);
  }
}

TEST(Interpolation, HeadingCrossingNorthHasNoSpike) {
  std::vector<InsSample> s{{0.0, {38, 121, 100, 359.9, 1.0, 2.0}}, {0.02, {38, 121, 100, 0.1, 1.0, 2.0}}};
  const InsMatcher m(s, 0.0, interpolate());
  for (double w = 0.0; w <= 1.0; w += 0.05) {
    const auto r = m.at(0.02 * w);
    ASSERT_TRUE(r.ok);
    // Along the short arc 359.9 → 0.1 only; a naive average would pass through 180.
    EXPECT_NEAR(wrapDeg180(r.value.heading_deg - (359.9 + 0.2 * w)), 0.0, 1e-3) << "w " << w;
    EXPECT_NEAR(r.value.pitch_deg, 1.0, 1e-3);
  }
}

TEST(Interpolation, AttitudeIsSlerped) {
  const InsPose a{38, 121, 100, 30.0, 10.0, -20.0}, b{38, 121, 100, 50.0, -5.0, 25.0};
  const Eigen::Quaterniond qa(rotationFromHeadingPitchRoll(deg2rad(30), deg2rad(10), deg2rad(-20)));
  const Eigen::Quaterniond qb(rotationFromHeadingPitchRoll(deg2rad(50), deg2rad(-5), deg2rad(25)));
  for (double w : {0.0, 0.25, 0.5, 0.9, 1.0}) {
    const InsPose p = interpolateIns(a, b, w);
    const Eigen::Quaterniond q(
        rotationFromHeadingPitchRoll(deg2rad(p.heading_deg), deg2rad(p.pitch_deg), deg2rad(p.roll_deg)));
    // On the great arc: the angle from a is w times the angle a→b.
    EXPECT_NEAR(qa.angularDistance(q), w * qa.angularDistance(qb), 1e-9);
    EXPECT_NEAR(q.angularDistance(qb), (1 - w) * qa.angularDistance(qb), 1e-9);
  }
  // Interpolating the Euler angles one by one would not be on that arc.
  const Eigen::Quaterniond euler_mid(rotationFromHeadingPitchRoll(deg2rad(40), deg2rad(2.5), deg2rad(2.5)));
  EXPECT_GT(std::abs(qa.angularDistance(euler_mid) - 0.5 * qa.angularDistance(qb)), 1e-3);
}

TEST(Interpolation, PodPanWrapsAndFocalFollows) {
  std::vector<PodSample> s{{0.0, {179.0, -5.0, 50.0}}, {0.02, {-179.0, -6.0, 60.0}}};
  const PodMatcher m(s, 0.0, interpolate());
  const auto mid = m.at(0.01);
  ASSERT_TRUE(mid.ok);
  EXPECT_NEAR(wrapDeg180(mid.value.pan_deg - 180.0), 0.0, 1e-9);
  EXPECT_NEAR(mid.value.tilt_deg, -5.5, 1e-12);
  EXPECT_NEAR(mid.value.focal_mm, 55.0, 1e-12);
}

TEST(Offsets, ShiftTheStreamOntoTheImageClock) {
  // INS stamps 50 ms late: an offset of −0.05 s puts sample k at k·0.02 − 0.05.
  const InsMatcher m(linearIns(0.0, 0.02, 50), -0.05, interpolate());
  const auto r = m.at(0.10);
  ASSERT_TRUE(r.ok);
  EXPECT_NEAR(r.value.height_m, 150.0 + 0.3 * (0.15 / 0.02), 1e-9);
}

TEST(Gaps, LongGapsAndOutOfRangeAreNoPose) {
  auto s = linearIns(0.0, 0.02, 10);  // 0 … 0.18
  auto later = linearIns(1.0, 0.02, 10);  // 1.0 … 1.18: a 0.82 s gap
  s.insert(s.end(), later.begin(), later.end());
  const InsMatcher m(s, 0.0, interpolate());
  EXPECT_TRUE(m.at(0.17).ok);
  const auto gap = m.at(0.5);
  EXPECT_FALSE(gap.ok);
  EXPECT_NE(std::string(gap.why).find("gap"), std::string::npos);
  EXPECT_TRUE(m.at(1.01).ok);
  // Extrapolation only up to max_gap_s (0.1 s) past either end.
  EXPECT_TRUE(m.at(-0.05).ok);
  EXPECT_FALSE(m.at(-0.2).ok);
  EXPECT_TRUE(m.at(1.25).ok);
  EXPECT_FALSE(m.at(1.40).ok);
  EXPECT_FALSE(InsMatcher({}, 0.0, interpolate()).at(0.0).ok);
  EXPECT_FALSE(m.at(NAN).ok);
}

/// The seed's rule as its notes describe it: walk forward from the last match; while
/// image − record > threshold advance; then keep the closer of this and the next;
/// accept if within the threshold.
std::optional<double> seedNearest(const std::vector<double>& records, double image, double threshold) {
  std::size_t i = 0;
  while (i < records.size() && image - records[i] > threshold) ++i;
  if (i == records.size()) return std::nullopt;
  if (i + 1 < records.size() && std::abs(records[i + 1] - image) < std::abs(records[i] - image)) ++i;
  if (std::abs(records[i] - image) > threshold) return std::nullopt;
  return records[i];
}

TEST(Nearest, MatchesTheSeedRule) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> jitter(-0.004, 0.004);
  std::vector<PodSample> samples;
  std::vector<double> stamps;
  for (int k = 0; k < 500; ++k) {
    if (k % 37 == 5) continue;  // dropouts make some images miss the window
    const double t = k * 0.02 + jitter(rng);
    samples.push_back({t, {double(k), 0, 50}});
    stamps.push_back(t);
  }
  const PodMatcher m(samples, 0.0, nearest());
  int matched = 0, missed = 0;
  for (double image = 0.0; image < 9.9; image += 1.0 / 30) {
    const auto ours = m.at(image);
    const auto seed = seedNearest(stamps, image, 0.017);
    ASSERT_EQ(ours.ok, seed.has_value()) << "image " << image;
    if (seed) {
      const std::size_t k = std::find(stamps.begin(), stamps.end(), *seed) - stamps.begin();
      EXPECT_EQ(ours.value.pan_deg, samples[k].pod.pan_deg);
      ++matched;
    } else {
      ++missed;
    }
  }
  EXPECT_GT(matched, 250);
  EXPECT_GT(missed, 0);
}

TEST(Repairs, UnsortedDuplicateAndNonFiniteSamples) {
  auto sorted = linearIns(0.0, 0.02, 20);
  auto shuffled = sorted;
  std::swap(shuffled[3], shuffled[7]);   // clock jump backwards and forwards
  shuffled.push_back(shuffled[10]);      // duplicate stamp
  shuffled.push_back({0.5, {NAN, 0, 0, 0, 0, 0}});
  const InsMatcher a(sorted, 0.0, interpolate()), b(shuffled, 0.0, interpolate());
  EXPECT_EQ(b.size(), a.size());
  EXPECT_GE(b.repairs().out_of_order, 1u);
  EXPECT_EQ(b.repairs().duplicates, 1u);
  EXPECT_EQ(b.repairs().invalid, 1u);
  for (double t = 0.0; t < 0.38; t += 0.007) EXPECT_EQ(a.at(t).value.height_m, b.at(t).value.height_m);
}

}  // namespace
}  // namespace sea_target_geolocation
