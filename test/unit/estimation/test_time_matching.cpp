// Time matching (docs/formats.md): exact on linear motion, wrap-safe, slerp, offsets,
// gaps, the seed's nearest rule, and repairs of unsorted streams.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "sea_target_geolocation/core/streams.h"
#include "sea_target_geolocation/estimation/time_matching.h"

namespace sea_target_geolocation {
namespace {

TimeMatchingConfig interpolate() { return TimeMatchingConfig{}; }
TimeMatchingConfig nearest() {
  TimeMatchingConfig c;
  c.mode = MatchMode::Nearest;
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
    samples.push_back({t, {0, 0, 1.0 + k}});  // the focal length says which sample it was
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
      EXPECT_EQ(ours.value.focal_mm, samples[k].pod.focal_mm);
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

// One INS row at latitude 91 interpolated with its neighbours put targets
// 2900 km off. A refused sample (out of range, or a row that did not parse but whose
// stamp did) is never interpolated and no bracket reaches across it.
TEST(Refused, ImagesWhoseBracketNeedsARefusedSampleHaveNoPose) {
  auto s = linearIns(0.0, 0.02, 20);  // 0 … 0.38
  s[10].pose.lat_deg = 91.0;          // at 0.20
  const InsMatcher m(s, 0.0, interpolate());
  EXPECT_EQ(m.size(), 19u);
  EXPECT_EQ(m.repairs().invalid, 1u);
  for (double t : {0.181, 0.19, 0.2, 0.21, 0.219}) {
    const auto r = m.at(t);
    EXPECT_FALSE(r.ok) << t;
    EXPECT_STREQ(r.why, "a sample needed at this time was refused: INS latitude not a number in [-90, 90]");
  }
  // The brackets that do not need it are untouched.
  for (double t : {0.0, 0.17, 0.179, 0.221, 0.3}) EXPECT_TRUE(m.at(t).ok) << t;
  EXPECT_NEAR(m.at(0.17).value.lat_deg, 38.0 + 1e-5 * 8.5, 1e-12);
}

TEST(Refused, RefusedByTheReaderCloseTheirBracketsToo) {
  // The reader keeps only the stamp and the reason of a row it could not use.
  const std::vector<RefusedSample> refused{{0.30, "column 'lat_deg': not a number"}, {0.39, "INS pitch not a number in [-90, 90]"}};
  const InsMatcher m(linearIns(0.0, 0.02, 19) /* 0 … 0.36 */, 0.0, interpolate(), refused);
  auto s = linearIns(0.0, 0.02, 19);
  s.erase(s.begin() + 15);  // the sample at 0.30 is the refused one
  const InsMatcher gap(s, 0.0, interpolate(), refused);
  EXPECT_FALSE(gap.at(0.29).ok);
  EXPECT_STREQ(gap.at(0.31).why, "a sample needed at this time was refused: column 'lat_deg': not a number");
  EXPECT_TRUE(gap.at(0.27).ok);
  // Past the last valid sample (0.36) the end pair would extrapolate across 0.39.
  EXPECT_FALSE(m.at(0.37).ok);
  EXPECT_FALSE(m.at(0.45).ok);
  // Before the first one nothing was refused: extrapolation as usual.
  EXPECT_TRUE(m.at(-0.05).ok);
}

TEST(Refused, ExtrapolationBeforeTheStartAndTheNearestRule) {
  const std::vector<RefusedSample> early{{-0.02, "INS height not a number in [-1000, 100000] m"}};
  const InsMatcher m(linearIns(0.0, 0.02, 10), 0.0, interpolate(), early);
  EXPECT_FALSE(m.at(-0.01).ok);
  EXPECT_TRUE(m.at(0.01).ok);
  // The seed's nearest rule: a refused sample nearer than the nearest valid one wins.
  const std::vector<RefusedSample> mid{{0.10, "INS roll not a number in [-180, 180]"}};
  auto s = linearIns(0.0, 0.02, 10);
  s.erase(s.begin() + 5);
  const InsMatcher near(s, 0.0, nearest(), mid);
  EXPECT_FALSE(near.at(0.095).ok);
  EXPECT_FALSE(near.at(0.105).ok);
  EXPECT_TRUE(near.at(0.081).ok);  // nearer to 0.08 than to 0.10
  EXPECT_TRUE(near.at(0.119).ok);
}

TEST(Refused, TheStreamsRefuseWhatTheMatchersWould) {
  RecordedStreams streams;
  streams.addIns({1.0, {38, 121, 100, 10, 0, 0}}, [] { return "a"; });
  streams.addIns({1.02, {38, 400, 100, 10, 0, 0}}, [] { return "ins.csv:3"; });
  streams.addIns({NAN, {38, 121, 100, 10, 0, 0}}, [] { return "ins.csv:4"; });
  EXPECT_EQ(streams.ins.size(), 1u);
  EXPECT_EQ(streams.rejected_ins.count, 2u);
  EXPECT_EQ(streams.rejected_ins.reasons.at("INS longitude not a number in [-180, 360]"), 1u);
  EXPECT_EQ(streams.rejected_ins.reasons.at("INS stamp not a number"), 1u);
  ASSERT_EQ(streams.rejected_ins.refused.size(), 1u);  // a sample without a time closes no bracket
  EXPECT_EQ(streams.rejected_ins.refused[0].stamp, 1.02);
  EXPECT_EQ(streams.rejected_ins.examples[0].where, "ins.csv:3");
  // Bounded: the first examples, each reason once.
  for (int i = 0; i < 100000; ++i) streams.addIns({2.0 + i, {95, 121, 100, 10, 0, 0}}, [] { return "x"; });
  EXPECT_EQ(streams.rejected_ins.examples.size(), StreamRejections::kMaxExamples);
  EXPECT_EQ(streams.rejected_ins.reasons.size(), 3u);
}

}  // namespace
}  // namespace sea_target_geolocation
