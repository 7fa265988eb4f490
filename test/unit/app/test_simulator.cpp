// The simulator: the same seed gives the same flight, and only targets in view are
// detected.
#include <gtest/gtest.h>

#include "sea_target_geolocation/app/simulator.h"
#include "sea_target_geolocation/io/scenario.h"
#include "support.h"

namespace sea_target_geolocation {
namespace {

TEST(Simulator, SameSeedSameFlightOtherSeedOtherNoise) {
  Scenario s = test::longRangePass();
  setTable21Noise(s);
  const Simulation a = simulate(s), b = simulate(s);
  s.seed = 12;
  const Simulation c = simulate(s);
  ASSERT_EQ(a.ins.size(), b.ins.size());
  for (std::size_t i = 0; i < a.ins.size(); ++i) ASSERT_EQ(a.ins[i].pose.heading_deg, b.ins[i].pose.heading_deg);
  EXPECT_NE(a.ins[5].pose.heading_deg, c.ins[5].pose.heading_deg);
}

TEST(Simulator, OnlyTargetsInViewAreDetected) {
  Scenario s = test::longRangePass();
  s.targets.push_back({9, -3000, 0, 0, 0});  // behind the camera
  s.targets.push_back({10, 80000, 0, 0, 0});  // beyond the horizon of a 300 m platform (62 km)
  const Simulation sim = simulate(s);
  for (const auto& d : sim.detections) {
    EXPECT_NE(d.target_id, 9);
    EXPECT_NE(d.target_id, 10);
  }
}

}  // namespace
}  // namespace sea_target_geolocation
