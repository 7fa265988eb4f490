// A whole stream whose values fit only a wrong unit is named: angles or positions in
// radians, pixels normalised to [0, 1] or from a binned image; legal streams are not.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sea_target_geolocation/estimation/unit_checks.h"

namespace sea_target_geolocation {
namespace {

RecordedStreams flight(double angle_scale, double position_scale) {
  RecordedStreams s;
  s.ins_source = "ins.csv";
  s.pod_source = "pod.csv";
  for (int i = 0; i < 50; ++i) {
    const double t = i * 0.02;
    s.ins.push_back({t, {38.86 * position_scale, 121.64 * position_scale, 300.0, (10.0 + i) * angle_scale,
                         2.0 * angle_scale, -3.0 * angle_scale}});
    PodSample p;
    p.stamp = t;
    p.pod = {(30.0 + i) * angle_scale, -20.0 * angle_scale, 50.0};
    s.pod.push_back(p);
  }
  return s;
}

bool mentions(const std::vector<std::string>& warnings, const std::string& source, const std::string& what) {
  for (const std::string& w : warnings) {
    if (w.rfind(source, 0) == 0 && w.find(what) != std::string::npos) return true;
  }
  return false;
}

bool says(const std::string& warning, const std::string& what) { return warning.find(what) != std::string::npos; }

TEST(UnitChecks, DegreesAreQuiet) { EXPECT_TRUE(poseUnitWarnings(flight(1.0, 1.0)).empty()); }

TEST(UnitChecks, AnglesInRadiansAreNamedForEachStream) {
  const auto w = poseUnitWarnings(flight(M_PI / 180.0, 1.0));
  EXPECT_TRUE(mentions(w, "ins.csv", "heading, pitch and roll")) << (w.empty() ? "" : w[0]);
  EXPECT_TRUE(mentions(w, "pod.csv", "pan and tilt"));
  EXPECT_FALSE(mentions(w, "ins.csv", "latitude"));
}

TEST(UnitChecks, APositionInRadiansIsNamed) {
  const auto w = poseUnitWarnings(flight(1.0, M_PI / 180.0));
  EXPECT_TRUE(mentions(w, "ins.csv", "latitude and longitude"));
}

// A pod staring within ±3° is legal: without motion the pattern says nothing.
TEST(UnitChecks, AStaringPodIsNotTakenForRadians) {
  RecordedStreams s = flight(1.0, 1.0);
  for (PodSample& p : s.pod) p.pod = {1.0, -2.0, 50.0};
  EXPECT_TRUE(poseUnitWarnings(s).empty());
}

/// An INS flying @p turn_deg of a clockwise orbit of 1.5 km at 30 m/s, 50 samples a
/// second, its heading the course plus a crab of up to 15° that wind would give, written
/// by @p written (the true heading → the field's value).
std::vector<std::string> orbitWarnings(double turn_deg, double (*written)(double), bool swapped = false) {
  constexpr double kRadius_m = 1500.0, kSpeed_mps = 30.0, kMetresPerDegree = 6371000.0 * M_PI / 180.0;
  PoseUnitCheck check;
  const double seconds = turn_deg * M_PI / 180.0 * kRadius_m / kSpeed_mps;
  for (int i = 0; i * 0.02 <= seconds; ++i) {
    const double t = i * 0.02, bearing = kSpeed_mps * t / kRadius_m;  // from the centre, clockwise from north
    const double lat = 20.0 + kRadius_m * std::cos(bearing) / kMetresPerDegree;
    const double lon = 50.0 + kRadius_m * std::sin(bearing) / (kMetresPerDegree * std::cos(20.0 * M_PI / 180.0));
    const double heading = bearing * 180.0 / M_PI + 90.0 + 15.0 * std::sin(bearing);
    check.addIns({1.6829064e9 + t, {swapped ? lon : lat, swapped ? lat : lon, 300.0, written(std::fmod(heading, 360.0)), 2.0, -3.0}});
  }
  return check.warnings("ins.csv", "pod.csv");
}

double asWritten(double heading) { return heading; }
double enuYaw(double heading) { return std::fmod(450.0 - heading, 360.0); }
double negated(double heading) { return -heading; }

// A heading turning against the course is a counter-clockwise heading: named once the
// platform has turned enough (≈80°) to tell it from a crab angle.
TEST(UnitChecks, AHeadingThatTurnsAgainstTheCourseIsNamed) {
  EXPECT_TRUE(orbitWarnings(360.0, asWritten).empty()) << "a clockwise heading, 15 degrees of crab";
  const auto yaw = orbitWarnings(360.0, enuYaw);
  ASSERT_EQ(yaw.size(), 1u);
  EXPECT_TRUE(mentions(yaw, "ins.csv", "turns against the course") && says(yaw[0], "an ENU yaw")) << yaw[0];
  EXPECT_TRUE(mentions(orbitWarnings(360.0, negated), "ins.csv", "a heading negated"));
  EXPECT_EQ(orbitWarnings(100.0, enuYaw).size(), 1u) << "a turn of 100 degrees tells them apart";
  EXPECT_TRUE(orbitWarnings(40.0, enuYaw).empty()) << "40 degrees do not: both senses fit a crab";
  // Latitude and longitude swapped mirror the course as the ENU yaw mirrors the heading:
  // the warning names both.
  const auto swapped = orbitWarnings(360.0, asWritten, true);
  ASSERT_EQ(swapped.size(), 1u);
  EXPECT_TRUE(says(swapped[0], "latitude and longitude swapped")) << swapped[0];
}

// No course, nothing said: a hovering platform whose heading swings.
TEST(UnitChecks, AHoveringPlatformSaysNothingOfItsHeading) {
  PoseUnitCheck check;
  for (int i = 0; i < 30000; ++i) {
    const double t = i * 0.02;
    check.addIns({t, {38.86 + 2e-6 * std::sin(t), 121.64, 300.0, std::fmod(400.0 - 3.0 * t, 360.0), 2.0, -3.0}});
  }
  EXPECT_TRUE(check.warnings("ins.csv", "pod.csv").empty());
}

TEST(UnitChecks, NormalisedAndBinnedPixelsAreNamed) {
  CameraConfig camera;  // 640 × 512
  PixelExtent normalised, binned, full;
  for (int i = 0; i < 200; ++i) {
    normalised.add({0.2 + 0.003 * i, 0.5});
    binned.add({10.0 + 1.5 * i, 20.0 + i});
    full.add({10.0 + 3.0 * i, 20.0 + 2.0 * i});
  }
  EXPECT_NE(pixelUnitWarning(normalised, camera, "detections.csv").find("normalised"), std::string::npos);
  EXPECT_NE(pixelUnitWarning(binned, camera, "detections.csv").find("binned"), std::string::npos);
  EXPECT_EQ(pixelUnitWarning(full, camera, "detections.csv"), "");
  PixelExtent few;
  for (int i = 0; i < 5; ++i) few.add({0.5, 0.5});
  EXPECT_EQ(pixelUnitWarning(few, camera, "detections.csv"), "") << "too few detections to tell";
}

/// An INS of two minutes from @p t0 and detections over its middle minute, their stamps
/// made by @p clock from the true time.
std::string stampWarning(double t0, double (*clock)(double)) {
  RecordedStreams s;
  s.ins_source = "ins.csv";
  s.detections_source = "detections.csv";
  for (int i = 0; i <= 6000; ++i) s.ins.push_back({t0 + i * 0.02, {38.86, 121.64, 300.0, 10.0, 2.0, -3.0}});
  StampExtent d;
  for (int i = 0; i <= 1800; ++i) d.add(clock(t0 + 30.0 + i / 30.0));
  const std::vector<std::string> w = stampUnitWarnings(d, s);
  EXPECT_LE(w.size(), 1u);
  return w.empty() ? "" : w.front();
}

TEST(UnitChecks, NamesTheClockOfDetectionsThatNeverMeetTheIns) {
  const double unix_time = 1.6829064e9;
  EXPECT_EQ(stampWarning(unix_time, [](double t) { return t; }), "") << "the same clock: nothing to say";
  EXPECT_EQ(stampWarning(unix_time, [](double t) { return t + 0.3; }), "") << "a latency is not a clock";
  EXPECT_TRUE(says(stampWarning(unix_time, [](double t) { return t * 1e3; }), "detections' stamps in milliseconds"));
  EXPECT_TRUE(says(stampWarning(unix_time, [](double t) { return t * 1e6; }), "detections' stamps in microseconds"));
  EXPECT_TRUE(says(stampWarning(unix_time * 1e3, [](double t) { return t / 1e3; }), "INS's stamps in milliseconds"));
  // Smaller than the INS's Unix seconds: these are the wrong ones (milliseconds, or
  // seconds, in an LCM utime).
  EXPECT_TRUE(says(stampWarning(unix_time, [](double t) { return t / 1e3; }), "detections' stamps 1000 times too small"));
  EXPECT_TRUE(says(stampWarning(unix_time, [](double t) { return t / 1e6; }), "detections' stamps a million times too small"));
  EXPECT_TRUE(says(stampWarning(unix_time, [](double t) { return t + 8 * 3600.0; }), "8 h ahead: one stream on local time"));
  EXPECT_TRUE(says(stampWarning(unix_time, [](double t) { return t - 5 * 3600.0; }), "5 h behind"));
  EXPECT_TRUE(says(stampWarning(unix_time, [](double t) { return t - 315964800.0 + 18.0; }), "GPS seconds since 1980"));
  // Apart by nothing a clock mistake explains: said, with no guess.
  const std::string odd = stampWarning(unix_time, [](double t) { return t + 1000.0; });
  EXPECT_TRUE(says(odd, "no detection can be located: the streams are on different clocks")) << odd;
  EXPECT_TRUE(says(odd, "detections.csv") && says(odd, "ins.csv")) << "names both streams";
}

TEST(UnitChecks, NamesThePodOnAnotherClockThanTheIns) {
  RecordedStreams s = flight(1.0, 1.0);
  for (InsSample& x : s.ins) x.stamp += 1.6829064e9;
  for (PodSample& p : s.pod) p.stamp = (p.stamp + 1.6829064e9) * 1e3;
  StampExtent d;
  for (const InsSample& x : s.ins) d.add(x.stamp);
  const std::vector<std::string> w = stampUnitWarnings(d, s);
  ASSERT_EQ(w.size(), 1u) << "the detections meet the INS";
  EXPECT_TRUE(says(w[0], "pod.csv: no pod sample's stamp") && says(w[0], "the pod's stamps in milliseconds")) << w[0];
}

}  // namespace
}  // namespace sea_target_geolocation
