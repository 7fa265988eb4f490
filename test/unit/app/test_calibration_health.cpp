// The calibration's health check at sea: the tracks' whitened innovations over a
// window flag a remount and a latency change on the orbit, and raise nothing while the
// configuration is right.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "sea_target_geolocation/app/pipeline.h"
#include "sea_target_geolocation/app/simulator.h"
#include "sea_target_geolocation/io/scenario.h"
#include "sea_target_geolocation/reporting/track_log.h"
#include "support.h"

namespace sea_target_geolocation {
namespace {

/// calibration_orbit with its configuration right (the latencies compensated, the
/// installation as built), @p duration_s long, @p change as given.
Scenario orbit(double duration_s, unsigned seed) {
  Scenario s = loadScenario(std::string(SEAGEO_CONFIG_DIR) + "/scenarios/calibration_orbit.yaml");
  s.duration_s = duration_s;
  s.seed = seed;
  s.latency_known = true;
  s.config.install.heading_deg += s.install_misalignment_deg[0];
  s.config.install.pitch_deg += s.install_misalignment_deg[1];
  s.config.install.roll_deg += s.install_misalignment_deg[2];
  return s;
}

TrackLog::HealthLog healthOf(const Scenario& s, const std::vector<std::int64_t>& landmark_targets = {}) {
  const Simulation sim = simulate(s);
  TrackLog tracks(sim.config.tracking, nullptr);
  // Targets as landmarks: still ones at their place, found by their reach (no id).
  std::vector<FlightLandmark> landmarks;
  for (const std::int64_t id : landmark_targets) {
    const auto p = sim.truth.at(id, s.start_stamp);
    FlightLandmark l;
    l.id = std::to_string(id);
    l.fixes.push_back({std::nullopt, p->lat_deg, p->lon_deg, p->height_m});
    landmarks.push_back(l);
  }
  tracks.setLandmarks(landmarks);
  Pipeline(sim.config, Model::Iesi).run(test::streamsOf(sim), nullptr, [&](const DetectionOutcome& o) { tracks.add(o); });
  tracks.finish();
  return tracks.health();
}

/// Seconds from the flight's start to the first warning (NaN: none).
double firstWarning(const Scenario& s, const TrackLog::HealthLog& h) {
  return h.first_warning ? *h.first_warning - s.start_stamp : NAN;
}

// The orbit with the pod holding target 1: while the configuration is right the mean
// NIS stays near 2 (1.8-1.9 here) and nothing is said, in each of three flights.
TEST(CalibrationHealth, NothingIsSaidWhileTheConfigurationIsRight) {
  for (unsigned seed : {5u, 6u, 7u}) {
    Scenario s = orbit(420.0, seed);
    s.pod_mode = "track";
    const TrackLog::HealthLog h = healthOf(s);
    ASSERT_GT(h.seconds.size(), 400u);
    EXPECT_EQ(h.warnings, 0u) << "seed " << seed << ": " << h.worst.describe();
    EXPECT_TRUE(h.worst.enough);
    EXPECT_LT(h.worst.mean_nis, 2.2) << h.worst.describe();
  }
}

// A 0.2° remount four minutes in, in heading (across the line of sight) or in roll (the
// pod looks sideways: along it, where the grazing angle stretches it): warned within
// 60 s of it, not before. (A pitch remount turns this sideways image about its own
// axis: the positions hardly move, and nothing can see it.)
TEST(CalibrationHealth, ARemountIsFlaggedWithinAMinute) {
  for (int axis : {0, 2}) {
    Scenario s = orbit(420.0, 5);
    s.pod_mode = "track";
    s.change.at_s = 240.0;
    s.change.install_deg[axis] = 0.2;
    const TrackLog::HealthLog h = healthOf(s);
    const double first = firstWarning(s, h);
    EXPECT_GE(first, 240.0) << "axis " << axis << ": " << h.worst.describe();
    EXPECT_LE(first, 300.0) << "axis " << axis << ": " << h.worst.describe();
    EXPECT_NE(h.worst.describe().find("expected 2"), std::string::npos);
  }
}

// An installation off by (0.3°, 0.1°, −0.1°) from the start, the configuration sure of
// it (0.02°): the tracks absorb an error that never changes, and their innovations stay
// quiet; the raft, a landmark, does not move with them and is flagged at once.
TEST(CalibrationHealth, ALandmarkSeesWhatTheTracksAbsorbed) {
  Scenario s = orbit(300.0, 5);
  s.pod_mode = "track";
  s.config.install.heading_deg -= s.install_misalignment_deg[0];  // (the configuration nominal again)
  s.config.install.pitch_deg -= s.install_misalignment_deg[1];
  s.config.install.roll_deg -= s.install_misalignment_deg[2];
  s.config.sigmas.install_deg = 0.02;
  const TrackLog::HealthLog alone = healthOf(s);
  const TrackLog::HealthLog with = healthOf(s, {1});
  std::printf("alone: %s\nwith the raft: %s\n", alone.worst.describe().c_str(), with.worst.describe().c_str());
  EXPECT_FALSE(alone.worst.landmarks_enough);
  ASSERT_TRUE(with.worst.landmarks_enough) << with.worst.describe();
  EXPECT_GT(with.worst.landmark_mean_nis, 10.0);
  ASSERT_TRUE(with.first_warning.has_value());
  EXPECT_LT(*with.first_warning - s.start_stamp, 60.0);
  // With the installation right, the raft agrees.
  Scenario right = orbit(300.0, 5);
  right.pod_mode = "track";
  const TrackLog::HealthLog agrees = healthOf(right, {1});
  ASSERT_TRUE(agrees.worst.landmarks_enough);
  EXPECT_EQ(agrees.warnings, 0u) << agrees.worst.describe();
}

}  // namespace
}  // namespace sea_target_geolocation
