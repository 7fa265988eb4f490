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

}  // namespace
}  // namespace sea_target_geolocation
