// Per-target tracks: the filter is consistent on white errors, stays honest when part
// of the error is common to every frame, gates outliers, coasts through gaps, drops
// silent tracks, follows a target that turns; tracks are confirmed before written.
#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/LocalCartesian.hpp>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "sea_target_geolocation/estimation/target_tracker.h"

namespace sea_target_geolocation {
namespace {

const GeographicLib::LocalCartesian kPlane(38.86, 121.64, 0.0, GeographicLib::Geocentric::WGS84());

/// A target on the tangent plane at kPlane: where it is at t.
struct Motion {
  Eigen::Vector2d start{300.0, 400.0};
  Eigen::Vector2d velocity{0.3, -0.2};
  double turn_at = 1e9;                 ///< after this the velocity is turn_velocity
  Eigen::Vector2d turn_velocity{0.0, 0.0};
  Eigen::Vector2d at(double t) const {
    if (t <= turn_at) return start + velocity * t;
    return start + velocity * turn_at + turn_velocity * (t - turn_at);
  }
  Eigen::Vector2d velocityAt(double t) const { return t <= turn_at ? velocity : turn_velocity; }
};

GeodeticPoint onPlane(const Eigen::Vector2d& en) {
  GeodeticPoint p;
  kPlane.Reverse(en.x(), en.y(), 0.0, p.lat_deg, p.lon_deg, p.height_m);
  return p;
}

Eigen::Vector2d planeOf(const GeodeticPoint& p) {
  double e, n, u;
  kPlane.Forward(p.lat_deg, p.lon_deg, p.height_m, e, n, u);
  return {e, n};
}

/// A measurement of @p motion at t with white noise of σ @p white_m per axis plus a
/// common @p bias whose covariance @p correlated is declared.
TrackMeasurement measure(const Motion& motion, double t, double white_m, const Eigen::Vector2d& bias,
                         const Eigen::Matrix2d& correlated, std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, white_m);
  TrackMeasurement m;
  m.stamp = 1.7e9 + t;
  m.target_id = 7;
  m.position = onPlane(motion.at(t) + bias + Eigen::Vector2d(g(rng), g(rng)));
  m.covariance = Eigen::Matrix2d::Identity() * white_m * white_m + correlated;
  m.correlated_covariance = correlated;
  return m;
}

/// NEES of @p s against the truth at its time.
double nees(const TrackState& s, const Motion& motion) {
  const Eigen::Vector2d d = planeOf(s.position) - motion.at(s.stamp - 1.7e9);
  return d.dot(s.position_covariance.inverse() * d);
}

/// The filter alone: every track confirmed at its first detection (the track life has
/// tests of its own below).
TrackingConfig quietConfig() {
  TrackingConfig c;
  c.output_interval_s = 1.0;
  c.confirm_hits = 1;
  c.confirm_window = 1;
  return c;
}

/// Runs one track over @p duration_s at @p rate_hz; returns its state at the end.
TrackState runTrack(TargetTracker& tracker, const Motion& motion, double duration_s, double rate_hz, double white_m,
                    const Eigen::Vector2d& bias, const Eigen::Matrix2d& correlated, std::mt19937_64& rng) {
  const int steps = static_cast<int>(std::lround(duration_s * rate_hz));
  for (int k = 0; k <= steps; ++k) tracker.add(measure(motion, k / rate_hz, white_m, bias, correlated, rng));
  return tracker.latest().at(0);
}

TEST(TargetTracker, IsConsistentOnWhiteErrors) {
  // The filter's own model as the truth: a drift whose velocity walks by
  // velocity_walk_mps_per_sqrt_s (exact discretisation of the white acceleration),
  // seen at 10 Hz for 120 s with 3 m of white noise. Over 200 runs the NEES of the end
  // state is χ²₂: mean 2 (±0.2 at 2σ for 200 runs: bounds 1.6–2.4).
  const TrackingConfig config = quietConfig();
  const double q = config.velocity_walk_mps_per_sqrt_s * config.velocity_walk_mps_per_sqrt_s, dt = 0.1;
  Eigen::Matrix2d Q;  // one axis: position, velocity
  Q << q * dt * dt * dt / 3, q * dt * dt / 2, q * dt * dt / 2, q * dt;
  const Eigen::Matrix2d LQ = Q.llt().matrixL();
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  double sum = 0.0;
  const int runs = 200;
  for (int r = 0; r < runs; ++r) {
    TargetTracker tracker(config);
    Eigen::Vector4d truth(300.0, 400.0, 0.3, -0.2);  // e, n, ve, vn
    for (int k = 0; k <= 1200; ++k) {
      if (k > 0) {
        for (int a = 0; a < 2; ++a) {
          const Eigen::Vector2d w = LQ * Eigen::Vector2d(g(rng), g(rng));
          truth(a) += truth(a + 2) * dt + w(0);
          truth(a + 2) += w(1);
        }
      }
      TrackMeasurement m;
      m.stamp = 1.7e9 + k * dt;
      m.target_id = 7;
      m.position = onPlane(truth.head<2>() + 3.0 * Eigen::Vector2d(g(rng), g(rng)));
      m.covariance = Eigen::Matrix2d::Identity() * 9.0;
      tracker.add(m);
    }
    const TrackState s = tracker.latest().at(0);
    const Eigen::Vector2d d = planeOf(s.position) - truth.head<2>();
    sum += d.dot(s.position_covariance.inverse() * d);
    // Every detection used or gated (1.2 of 1201 expected outside a 0.999 gate).
    EXPECT_EQ(s.detections + s.rejected, 1201u);
    EXPECT_LE(s.rejected, 8u);
  }
  EXPECT_GT(sum / runs, 1.6);
  EXPECT_LT(sum / runs, 2.4);
}

TEST(TargetTracker, FindsAConstantDriftWithinACentimetrePerSecond) {
  // 0.36 m/s drift, 3 m noise at 10 Hz for 120 s: drift RMS over 50 runs below 0.05 m/s.
  std::mt19937_64 rng(15);
  double vel_sq = 0.0;
  const int runs = 50;
  Motion motion;
  for (int r = 0; r < runs; ++r) {
    TargetTracker tracker(quietConfig());
    const TrackState s = runTrack(tracker, motion, 120.0, 10.0, 3.0, Eigen::Vector2d::Zero(), Eigen::Matrix2d::Zero(), rng);
    vel_sq += (Eigen::Vector2d(s.vel_east_mps, s.vel_north_mps) - motion.velocity).squaredNorm();
  }
  EXPECT_LT(std::sqrt(vel_sq / runs), 0.05);
}

TEST(TargetTracker, KeepsTheCommonErrorInItsCovariance) {
  // A bias drawn per run from N(0, C) (C: 6 m × 4 m), the same for every detection of
  // the run, beside 3 m of white noise: averaging cannot remove it. The track's
  // covariance keeps C: NEES mean near 2 and 95 % coverage within 90–99 %. Declared as
  // white instead (correlated part zero), the same errors give a NEES over 10 — the
  // overconfidence a √N shrink of everything would report.
  std::mt19937_64 rng(9);
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Matrix2d C;
  C << 36.0, 6.0, 6.0, 16.0;
  const Eigen::Matrix2d L = C.llt().matrixL();
  const int runs = 300;
  double honest = 0.0, naive = 0.0;
  int inside = 0;
  Motion motion;
  for (int r = 0; r < runs; ++r) {
    const Eigen::Vector2d bias = L * Eigen::Vector2d(g(rng), g(rng));
    std::mt19937_64 same(r);
    TargetTracker a(quietConfig()), b(quietConfig());
    const TrackState sa = runTrack(a, motion, 60.0, 10.0, 3.0, bias, C, same);
    std::mt19937_64 again(r);
    for (int k = 0; k <= 600; ++k) {
      TrackMeasurement m = measure(motion, k / 10.0, 3.0, bias, C, again);
      m.correlated_covariance.setZero();
      b.add(m);
    }
    const double n = nees(sa, motion);
    honest += n;
    inside += n <= -2.0 * std::log(0.05);
    naive += nees(b.latest().at(0), motion);
  }
  EXPECT_GT(honest / runs, 1.5);
  EXPECT_LT(honest / runs, 2.6);
  EXPECT_GE(inside, 0.90 * runs);
  EXPECT_LE(inside, 0.99 * runs);
  EXPECT_GT(naive / runs, 10.0);
}

TEST(TargetTracker, GatesAnOutlierAndCountsIt) {
  std::mt19937_64 rng(3);
  TargetTracker tracker(quietConfig());
  Motion motion;
  runTrack(tracker, motion, 30.0, 10.0, 2.0, Eigen::Vector2d::Zero(), Eigen::Matrix2d::Zero(), rng);
  const TrackState before = tracker.latest().at(0);
  TrackMeasurement wild = measure(motion, 30.1, 2.0, Eigen::Vector2d(200.0, 0.0), Eigen::Matrix2d::Zero(), rng);
  EXPECT_EQ(tracker.add(wild), TrackUpdate::Outlier);
  const TrackState after = tracker.latest().at(0);
  EXPECT_EQ(after.rejected, 1u);
  EXPECT_EQ(after.detections, before.detections);
  // The state did not move toward it (mm: the same state, predicted by no time).
  EXPECT_LT(geodesicDistance(after.position.lat_deg, after.position.lon_deg, before.position.lat_deg,
                             before.position.lon_deg), 1e-3);
  // A good detection next is used again.
  EXPECT_EQ(tracker.add(measure(motion, 30.2, 2.0, Eigen::Vector2d::Zero(), Eigen::Matrix2d::Zero(), rng)),
            TrackUpdate::Updated);
}

TEST(TargetTracker, CoastsThroughAGapAlongItsDrift) {
  // 60 s of detections, 40 s without, then detections again: the rows of the gap go on
  // along the drift (within 3 m of the truth) with a CEP95 that grows every second,
  // and the first detection after it updates the same track.
  std::mt19937_64 rng(4);
  TargetTracker tracker(quietConfig());
  Motion motion;
  std::vector<TrackState> rows;
  auto row = [&](const TrackState& s) { rows.push_back(s); };
  for (int k = 0; k <= 600; ++k) {
    const TrackMeasurement m = measure(motion, k / 10.0, 2.0, Eigen::Vector2d::Zero(), Eigen::Matrix2d::Zero(), rng);
    tracker.advanceTo(m.stamp, row);
    tracker.add(m);
  }
  const std::size_t before_gap = rows.size();
  const TrackMeasurement resumed = measure(motion, 100.0, 2.0, Eigen::Vector2d::Zero(), Eigen::Matrix2d::Zero(), rng);
  tracker.advanceTo(resumed.stamp, row);
  ASSERT_EQ(rows.size(), before_gap + 40);  // 61 s … 100 s
  for (std::size_t i = before_gap; i < rows.size(); ++i) {
    EXPECT_GT(rows[i].cep95_m, rows[i - 1].cep95_m);
    EXPECT_LT((planeOf(rows[i].position) - motion.at(rows[i].stamp - 1.7e9)).norm(), 3.0);
    EXPECT_NEAR(rows[i].last_fix - 1.7e9, 60.0, 0.05);
  }
  EXPECT_EQ(tracker.add(resumed), TrackUpdate::Updated);
}

TEST(TargetTracker, DropsASilentTrackAndStartsAgain) {
  std::mt19937_64 rng(6);
  TrackingConfig c = quietConfig();
  c.delete_after_s = 30.0;
  TargetTracker tracker(c);
  Motion motion;
  std::vector<TrackState> rows;
  auto row = [&](const TrackState& s) { rows.push_back(s); };
  for (int k = 0; k <= 20; ++k) {
    const TrackMeasurement m = measure(motion, 0.5 * k, 2.0, {0, 0}, Eigen::Matrix2d::Zero(), rng);
    tracker.advanceTo(m.stamp, row);
    tracker.add(m);
  }
  const TrackMeasurement later = measure(motion, 100.0, 2.0, {0, 0}, Eigen::Matrix2d::Zero(), rng);
  tracker.advanceTo(later.stamp, row);
  // Rows while coasting, none after 30 s of silence.
  ASSERT_FALSE(rows.empty());
  EXPECT_LE(rows.back().stamp - rows.back().last_fix, 30.0 + 1e-9);
  EXPECT_GE(rows.back().stamp - rows.back().last_fix, 29.0);
  EXPECT_TRUE(tracker.tracksAt(later.stamp).empty());
  EXPECT_EQ(tracker.add(later), TrackUpdate::Started);
  EXPECT_EQ(tracker.latest().at(0).detections, 1u);
}

TEST(TargetTracker, FollowsATargetThatTurns) {
  // 0.5 m/s north for 120 s, then 0.5 m/s east (a 90° turn, 0.71 m/s of change): 60 s
  // after the turn the drift is within 0.1 m/s of the new one and the position within
  // 3 m, by the filter's own process noise or by a restart after outliers in a row.
  std::mt19937_64 rng(8);
  Motion motion;
  motion.velocity = {0.0, 0.5};
  motion.turn_at = 120.0;
  motion.turn_velocity = {0.5, 0.0};
  TargetTracker tracker(quietConfig());
  const TrackState s = runTrack(tracker, motion, 180.0, 10.0, 2.0, {0, 0}, Eigen::Matrix2d::Zero(), rng);
  EXPECT_LT((Eigen::Vector2d(s.vel_east_mps, s.vel_north_mps) - motion.turn_velocity).norm(), 0.1);
  EXPECT_LT((planeOf(s.position) - motion.at(180.0)).norm(), 3.0);
  EXPECT_NEAR(s.courseDeg(), 90.0, 12.0);
}

TEST(TargetTracker, RestartsAfterOutliersInARow) {
  // The id jumps 500 m (the detector gave it to another object): after
  // restart_after_outliers outliers the track starts again there, counting them.
  std::mt19937_64 rng(10);
  TargetTracker tracker(quietConfig());
  Motion motion;
  const std::uint64_t rejected_before =
      runTrack(tracker, motion, 20.0, 10.0, 2.0, {0, 0}, Eigen::Matrix2d::Zero(), rng).rejected;
  const Eigen::Vector2d jump(500.0, 0.0);
  std::vector<TrackUpdate> updates;
  for (int k = 1; k <= 12; ++k) {
    updates.push_back(tracker.add(measure(motion, 20.0 + 0.1 * k, 2.0, jump, Eigen::Matrix2d::Zero(), rng)));
  }
  for (int k = 0; k < 9; ++k) EXPECT_EQ(updates[k], TrackUpdate::Outlier) << k;
  EXPECT_EQ(updates[9], TrackUpdate::Restarted);
  EXPECT_EQ(updates[10], TrackUpdate::Updated);
  const TrackState s = tracker.latest().at(0);
  EXPECT_EQ(s.restarts, 1u);
  EXPECT_EQ(s.rejected - rejected_before, 9u);  // the tenth began the new start
  EXPECT_LT((planeOf(s.position) - motion.at(21.2) - jump).norm(), 5.0);
}

TEST(TargetTracker, CountsALateDetectionWithoutUsingIt) {
  std::mt19937_64 rng(11);
  TargetTracker tracker(quietConfig());
  Motion motion;
  runTrack(tracker, motion, 5.0, 10.0, 2.0, {0, 0}, Eigen::Matrix2d::Zero(), rng);
  EXPECT_EQ(tracker.add(measure(motion, 2.0, 2.0, {0, 0}, Eigen::Matrix2d::Zero(), rng)), TrackUpdate::Late);
  EXPECT_EQ(tracker.late(), 1u);
  EXPECT_EQ(tracker.latest().at(0).detections, 51u);
}

TEST(TargetTracker, WritesRowsOnWholeIntervals) {
  std::mt19937_64 rng(12);
  TrackingConfig c = quietConfig();
  c.output_interval_s = 2.0;
  TargetTracker tracker(c);
  Motion motion;
  std::vector<double> stamps;
  for (int k = 0; k <= 87; ++k) {
    const TrackMeasurement m = measure(motion, 0.25 + k / 10.0, 2.0, {0, 0}, Eigen::Matrix2d::Zero(), rng);
    tracker.advanceTo(m.stamp, [&](const TrackState& s) { stamps.push_back(s.stamp - 1.7e9); });
    tracker.add(m);
  }
  // 1.7e9 + 0.25 … + 8.95: rows at 2, 4, 6, 8 s (multiples of 2 s of the epoch).
  ASSERT_EQ(stamps.size(), 4u);
  for (std::size_t i = 0; i < stamps.size(); ++i) EXPECT_NEAR(stamps[i], 2.0 * (i + 1), 1e-6);
}

TEST(TargetTracker, WritesNothingForTheSilenceBetweenTwoFlights) {
  // Two recordings a year apart in one log: rows while the first track coasts
  // (delete_after_s, 120 s), none for the year between.
  std::mt19937_64 rng(13);
  TargetTracker tracker(quietConfig());
  Motion motion;
  std::size_t rows = 0;
  auto row = [&](const TrackState&) { ++rows; };
  for (double t : {0.0, 3.15e7}) {
    const TrackMeasurement m = measure(motion, t, 2.0, {0, 0}, Eigen::Matrix2d::Zero(), rng);
    tracker.advanceTo(m.stamp, row);
    tracker.add(m);
  }
  EXPECT_EQ(rows, 120u);  // 1 … 120 s (the tick at 0 s comes before the first detection)
}

/// A measurement of target @p id at image time @p t (seconds from 1.7e9), at a fixed place.
TrackMeasurement at(std::int64_t id, double t) {
  TrackMeasurement m;
  m.stamp = 1.7e9 + t;
  m.target_id = id;
  m.position = onPlane({100.0 * id, 0.0});
  m.covariance = Eigen::Matrix2d::Identity() * 4.0;
  return m;
}

TEST(TrackLife, ConfirmedAfterHitsWithinTheWindowAndOnlyThenWritten) {
  // confirm_hits 3 within confirm_window 5 images: a target seen in every image is
  // confirmed at its third detection; no row and no latest state before that.
  TrackingConfig c;
  c.output_interval_s = 0.0;  // a row per detection used
  TargetTracker tracker(c);
  std::vector<int> rows_after;
  for (int k = 0; k < 6; ++k) {
    tracker.add(at(1, k / 30.0));
    rows_after.push_back(tracker.lastUpdated() ? 1 : 0);
  }
  EXPECT_EQ(rows_after, (std::vector<int>{0, 0, 1, 1, 1, 1}));
  EXPECT_TRUE(tracker.confirmed(1));
  EXPECT_EQ(tracker.latest().size(), 1u);
  EXPECT_EQ(tracker.latest()[0].detections, 6u);  // (the tentative ones count)
  EXPECT_EQ(tracker.unconfirmedTracks(), 0u);
}

TEST(TrackLife, ANewIdInEveryImageIsNeverConfirmed) {
  // A detector numbering every detection anew: tentative tracks that die within the
  // window, counted, never a row, and never more than a window's worth alive.
  TrackingConfig c;
  TargetTracker tracker(c);
  std::size_t rows = 0, most_alive = 0;
  for (int k = 0; k < 3000; ++k) {
    tracker.advanceTo(1.7e9 + k / 30.0, [&](const TrackState&) { ++rows; });
    tracker.add(at(1000 + k, k / 30.0));
    most_alive = std::max(most_alive, tracker.size());
  }
  EXPECT_EQ(rows, 0u);
  EXPECT_TRUE(tracker.latest().empty());
  EXPECT_EQ(tracker.unconfirmedTracks(), 3000u);
  EXPECT_EQ(tracker.unconfirmedDetections(), 3000u);
  EXPECT_LE(most_alive, static_cast<std::size_t>(c.confirm_window));
}

TEST(TrackLife, HitsSpreadWiderThanTheWindowDoNotConfirm) {
  // Seen in images 0, 3 and 6 (other targets in between) with confirm 3 of 5: the
  // tentative track is dropped at image 5, and image 6 begins another.
  TrackingConfig c;
  TargetTracker tracker(c);
  for (int k = 0; k <= 6; ++k) {
    if (k % 3 == 0) tracker.add(at(1, k / 30.0));
    tracker.add(at(2, k / 30.0));
  }
  EXPECT_FALSE(tracker.confirmed(1));
  EXPECT_TRUE(tracker.confirmed(2));
  EXPECT_EQ(tracker.unconfirmedTracks(), 2u);  // (the first dropped, the second still tentative)
  EXPECT_EQ(tracker.unconfirmedDetections(), 3u);
}

TEST(TimeOrderWindow, GivesOutInTimeOrderWhatCameWithinTheWindow) {
  // Arrival: 0.0, 0.5 (a), 0.3, 0.5 (b), 1.2, 2.0, 0.1 (too late: 0.3 is out), 2.1; window 1 s.
  TimeOrderWindow<std::string> w(1.0);
  std::vector<std::string> out;
  auto release = [&](std::string s) { out.push_back(std::move(s)); };
  w.add(0.0, "0.0", release);
  w.add(0.5, "0.5a", release);
  w.add(0.3, "0.3", release);
  w.add(0.5, "0.5b", release);
  EXPECT_TRUE(out.empty());
  w.add(1.2, "1.2", release);  // what is 1 s older than 1.2: 0.0
  EXPECT_EQ(out, (std::vector<std::string>{"0.0"}));
  w.add(2.0, "2.0", release);  // 0.3, 0.5a, 0.5b (equal stamps in arrival order)
  EXPECT_EQ(out, (std::vector<std::string>{"0.0", "0.3", "0.5a", "0.5b"}));
  w.add(0.1, "0.1", release);  // older than 0.5, already out: at once
  EXPECT_EQ(out.back(), "0.1");
  w.add(2.1, "2.1", release);
  EXPECT_EQ(w.size(), 3u);
  w.flush(release);
  EXPECT_EQ(out, (std::vector<std::string>{"0.0", "0.3", "0.5a", "0.5b", "0.1", "1.2", "2.0", "2.1"}));
}

}  // namespace
}  // namespace sea_target_geolocation
