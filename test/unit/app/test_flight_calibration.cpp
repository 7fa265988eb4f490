// Calibration from the flight itself: latencies and installation from an orbit over
// drifting targets, a staring hover refused term by term, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "sea_target_geolocation/estimation/flight_calibration.h"
#include "sea_target_geolocation/io/geoid_files.h"
#include "sea_target_geolocation/io/scenario.h"
#include "support.h"

namespace sea_target_geolocation {
namespace {

/// drifting_search's orbit (its wobble; the pod slewing ±15° at 10°/s across the
/// targets) with 30 ms INS and 10 ms pod latency, a (0.3°, 0.1°, −0.1°) installation
/// error and no INS attitude bias; @p hover: a hover with the pod staring instead.
Simulation flight(double duration_s, bool hover, bool slews = true) {
  Scenario s = loadScenario(std::string(SEAGEO_CONFIG_DIR) + "/scenarios/drifting_search.yaml");
  s.duration_s = duration_s;
  if (slews && !hover) {
    s.pod_mode = "scan";
    s.scan_rate_dps = 10.0;
    s.scan_half_width_deg = 15.0;
  }
  s.heading.bias_deg = s.pitch.bias_deg = s.roll.bias_deg = 0.0;
  s.ins_latency_s = 0.030;
  s.pod_latency_s = 0.010;
  s.install_misalignment_deg = {0.3, 0.1, -0.1};
  if (hover) {
    s.path = "hover";
    s.wobble_heading_deg = s.wobble_pitch_deg = s.wobble_roll_deg = 0.0;
  }
  return simulate(s);
}

/// What the processing is told: the nominal installation, no latency compensation.
Config uncompensated(const Simulation& sim) {
  Config c = sim.config;
  c.time_matching.ins_offset_s = 0.0;
  c.time_matching.pod_offset_s = 0.0;
  return c;
}

// The goals: each latency to 2 ms (a tenth of the 50 Hz sample period), each angle to
// 0.01°, with σ that cover the error (3σ here, one flight).
TEST(FlightCalibration, LatenciesAndInstallationFromAnOrbit) {
  const Simulation sim = flight(180.0, false);
  const Config config = uncompensated(sim);
  const FlightCalibration c = calibrateFromFlight(config, loadGeoidGrids(config), test::streamsOf(sim), sim.detections);
  const double truth[kFlightTerms] = {-0.030, -0.010, 180.3, 0.1, -0.1};
  const double goal[kFlightTerms] = {0.002, 0.002, 0.01, 0.01, 0.01};
  for (int k = 0; k < kFlightTerms; ++k) {
    EXPECT_TRUE(c.determined[k]) << flightTermName(k) << ": " << c.why_not[k];
    EXPECT_NEAR(c.value[k], truth[k], goal[k]) << flightTermName(k) << " σ " << c.sigma[k];
    EXPECT_LT(std::abs(c.value[k] - truth[k]), 3.0 * c.sigma[k] + 1e-9) << flightTermName(k) << " σ " << c.sigma[k];
  }
  ASSERT_FALSE(c.targets.empty());
  for (const FlightTargetFit& t : c.targets) EXPECT_LT(t.rms_after_m, t.rms_before_m) << "target " << t.id;
}

// A hover with the pod staring at still targets: nothing turns, so a latency cannot be
// told from anything; refused with the reason and the manoeuvre.
TEST(FlightCalibration, AStaringHoverDoesNotDetermineTheLatencies) {
  const Simulation sim = flight(60.0, true);
  const Config config = uncompensated(sim);
  const FlightCalibration c = calibrateFromFlight(config, loadGeoidGrids(config), test::streamsOf(sim), sim.detections);
  EXPECT_FALSE(c.determined[kTermInsOffset]);
  EXPECT_FALSE(c.determined[kTermPodOffset]);
  EXPECT_FALSE(c.allDetermined());
  EXPECT_NE(c.why_not[kTermPodOffset].find("slew"), std::string::npos) << c.why_not[kTermPodOffset];
  // What is not determined is not applied.
  const Config applied = withFlightCalibration(config, c);
  EXPECT_EQ(applied.time_matching.pod_offset_s, config.time_matching.pod_offset_s);
}

// drifting_search as it is: the pod holds target 1 at the image centre, so the whole
// geometry at t − d is nearly as consistent as at t and a latency common to both
// streams is seen only through the image's turn about its axis. Their difference is
// determined (the wobble: the INS turns, the pod turns back); their sum is refused,
// not guessed, and what was estimated stays within its σ.
TEST(FlightCalibration, APodHoldingItsTargetDoesNotDetermineACommonLatency) {
  const Simulation sim = flight(180.0, false, false);
  const Config config = uncompensated(sim);
  const FlightCalibration c = calibrateFromFlight(config, loadGeoidGrids(config), test::streamsOf(sim), sim.detections);
  EXPECT_FALSE(c.determined[kTermInsOffset]);
  EXPECT_FALSE(c.determined[kTermPodOffset]);
  EXPECT_GT(std::abs(c.correlation(kTermInsOffset, kTermPodOffset)), 0.98);
  EXPECT_NE(c.why_not[kTermInsOffset].find("correlated"), std::string::npos) << c.why_not[kTermInsOffset];
  EXPECT_LT(std::abs(c.value[kTermInsOffset] + 0.030), 3.0 * c.sigma[kTermInsOffset]);
  // The difference of the two, from the same fit: 20 ms to 2 ms.
  const double sd = std::sqrt(c.sigma[0] * c.sigma[0] + c.sigma[1] * c.sigma[1] -
                              2.0 * c.correlation(0, 1) * c.sigma[0] * c.sigma[1]);
  EXPECT_NEAR(c.value[kTermInsOffset] - c.value[kTermPodOffset], -0.020, 0.002) << "σ " << sd;
  EXPECT_LT(sd, 0.002);
  for (int k = kTermInstallHeading; k < kFlightTerms; ++k) EXPECT_TRUE(c.determined[k]) << c.why_not[k];
}

/// Target @p id of @p sim as a landmark: its truth at each second (a moving one reports
/// where it is, as AIS does), bound to its detector id when @p bound.
FlightLandmark landmarkOf(const Simulation& sim, std::int64_t id, bool bound, bool still) {
  FlightLandmark l;
  l.id = "buoy " + std::to_string(id);
  if (bound) l.target_id = id;
  const double t0 = sim.detections.front().stamp, t1 = sim.detections.back().stamp;
  for (double t = t0; t <= t1 + 1.0; t += 1.0) {
    const auto p = sim.truth.at(id, std::min(t, t1));
    if (!p) continue;
    FlightLandmark::Fix f;
    if (!still) f.stamp = t;
    f.lat_deg = p->lat_deg, f.lon_deg = p->lon_deg, f.height_m = p->height_m;
    l.fixes.push_back(f);
    if (still) break;
  }
  return l;
}

// A hover with the pod staring: every target is seen from one direction, so the
// installation only moves the targets, which are free. One landmark pins two angles
// (its position is two numbers); two landmarks in different parts of the image pin all
// three: a buoy whose position is known (found by its gate, no id given) and a vessel
// that reports its track (bound to its id, as an AIS target would be).
TEST(FlightCalibration, LandmarksDetermineWhatAHoverCannot) {
  const Simulation sim = flight(60.0, true);
  const Config config = uncompensated(sim);
  const GeoidGrids grids = loadGeoidGrids(config);
  const RecordedStreams streams = test::streamsOf(sim);
  const FlightCalibration alone = calibrateFromFlight(config, grids, streams, sim.detections);
  EXPECT_FALSE(alone.determined[kTermInstallHeading]);
  EXPECT_NE(alone.why_not[kTermInstallHeading].find("landmark"), std::string::npos) << alone.why_not[kTermInstallHeading];
  // target 1 is still at the image centre; target 5 drifts at 1 m/s off it
  const FlightCalibration c = calibrateFromFlight(config, grids, streams, sim.detections,
                                                  {landmarkOf(sim, 1, false, true), landmarkOf(sim, 5, true, false)});
  ASSERT_TRUE(c.landmarks_unseen.empty());
  const double truth[kFlightTerms] = {0, 0, 180.3, 0.1, -0.1};
  for (int k = kTermInstallHeading; k < kFlightTerms; ++k) {
    EXPECT_TRUE(c.determined[k]) << c.why_not[k];
    // 0.01°: the goal; 3σ: the σ covers the error
    EXPECT_NEAR(c.value[k], truth[k], 0.01) << flightTermName(k) << " σ " << c.sigma[k];
    EXPECT_LT(std::abs(c.value[k] - truth[k]), 3.0 * c.sigma[k]) << flightTermName(k) << " σ " << c.sigma[k];
  }
  // A landmark nowhere near any target is not used, and said.
  FlightLandmark far = landmarkOf(sim, 1, false, true);
  far.fixes.front().lat_deg += 0.05;  // 5.5 km north
  const FlightCalibration unseen = calibrateFromFlight(config, grids, streams, sim.detections, {far});
  ASSERT_EQ(unseen.landmarks_unseen.size(), 1u);
  EXPECT_FALSE(unseen.determined[kTermInstallHeading]);
}

// Boats under way: their course would be taken for a latency; refused, saying so.
TEST(FlightCalibration, TargetsMovingFastAreRefused) {
  Scenario s = loadScenario(std::string(SEAGEO_CONFIG_DIR) + "/scenarios/calibration_orbit.yaml");
  s.duration_s = 30.0;
  for (SimTarget& t : s.targets) t.velocity_east_mps = 8.0;
  const Simulation sim = simulate(s);
  const Config config = uncompensated(sim);
  try {
    calibrateFromFlight(config, loadGeoidGrids(config), test::streamsOf(sim), sim.detections);
    ADD_FAILURE() << "fast targets were accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("moving faster"), std::string::npos) << e.what();
  }
}

TEST(FlightCalibration, BadInputIsARefusalNamingWhatIsMissing) {
  const Simulation sim = flight(20.0, false);
  const Config config = uncompensated(sim);
  const RecordedStreams streams = test::streamsOf(sim);
  const GeoidGrids grids = loadGeoidGrids(config);
  EXPECT_THROW(calibrateFromFlight(config, grids, streams, {sim.detections.front()}), std::invalid_argument);
  std::vector<Detection> anonymous = sim.detections;
  for (Detection& d : anonymous) d.target_id = kNoDetectorId;
  try {
    calibrateFromFlight(config, grids, streams, anonymous);
    ADD_FAILURE() << "detections without ids were accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no ids"), std::string::npos) << e.what();
  }
  // Every target seen in a few images only.
  std::vector<Detection> few(sim.detections.begin(), sim.detections.begin() + 20);
  EXPECT_THROW(calibrateFromFlight(config, grids, streams, few), std::invalid_argument);
  // No pose for any detection: streams that end before the detections begin.
  RecordedStreams early = streams;
  early.ins.resize(10);
  early.pod.resize(10);
  EXPECT_THROW(calibrateFromFlight(config, grids, early, sim.detections), std::invalid_argument);
}

}  // namespace
}  // namespace sea_target_geolocation
