// GOSPA by hand on small sets, and the score of a run: id switches, false-track time,
// time to a track.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sea_target_geolocation/geometry/geodesy.h"
#include "sea_target_geolocation/reporting/track_score.h"

namespace sea_target_geolocation {
namespace {

using V = Eigen::Vector2d;

TEST(Gospa, IsZeroForTheSameSet) {
  const Gospa g = gospa({V(0, 0), V(10, 0), V(0, 30)}, {V(0, 30), V(0, 0), V(10, 0)});
  EXPECT_NEAR(g.distance_m, 0.0, 1e-12);
  EXPECT_EQ(g.truth_of, (std::vector<int>{1, 2, 0}));
}

TEST(Gospa, SplitsIntoLocalisationMissedAndFalse) {
  // One estimate 3 m from its truth, a second truth missed: (9 + 50²/2)^½.
  Gospa g = gospa({V(3, 0)}, {V(0, 0), V(200, 0)});
  EXPECT_NEAR(g.localisation_m2, 9.0, 1e-12);
  EXPECT_NEAR(g.missed_m2, 1250.0, 1e-12);
  EXPECT_NEAR(g.false_m2, 0.0, 1e-12);
  EXPECT_NEAR(g.distance_m, std::sqrt(1259.0), 1e-12);
  // 60 m apart is beyond c = 50 m: one false and one missed, (2 · 50²/2)^½ = 50 m.
  g = gospa({V(60, 0)}, {V(0, 0)});
  EXPECT_NEAR(g.distance_m, 50.0, 1e-12);
  EXPECT_EQ(g.truth_of[0], -1);
  EXPECT_NEAR(gospa({}, {V(0, 0)}).distance_m, std::sqrt(1250.0), 1e-12);
  EXPECT_NEAR(gospa({V(0, 0)}, {}).false_m2, 1250.0, 1e-12);
}

TEST(Gospa, TakesTheOptimalAssignmentNotTheGreedyOne) {
  // Greedy: 5.5 → 10 (20.25) then 16 → 0 (256); optimal 5.5 → 0 (30.25) and 16 → 10 (36).
  const Gospa g = gospa({V(5.5, 0), V(16, 0)}, {V(0, 0), V(10, 0)});
  EXPECT_NEAR(g.localisation_m2, 66.25, 1e-9);
  EXPECT_NEAR(g.distance_m, std::sqrt(66.25), 1e-9);
}

GeodeticPoint east(double m) {
  GeodeticPoint p;
  const TangentPlane plane(38.86, 121.64, 0.0);
  plane.reverse(m, 0.0, 0.0, p.lat_deg, p.lon_deg, p.height_m);
  return p;
}

TrackState row(std::int64_t id, double stamp, double east_m) {
  TrackState s;
  s.target_id = id;
  s.stamp = stamp;
  s.position = east(east_m);
  return s;
}

TEST(TrackScore, CountsSwitchesFalseTimeAndTimeToATrack) {
  TruthTable truth;
  truth.add(7, std::nullopt, east(0.0));
  truth.finish();
  TrackScore score(truth, 1.0);
  const double t0 = 1.7e9;
  score.seen(7, t0 + 0.2);  // first seen; the first row time is t0 + 1
  score.seen(std::nullopt, t0 + 0.3);
  score.advance(t0 + 0.5);
  score.tracked(7, t0 + 0.9);  // its first detection that fed a confirmed track
  for (int k = 1; k <= 4; ++k) {
    score.seen(7, t0 + k - 0.1);
    score.row(row(k <= 2 ? 1 : 2, t0 + k, 2.0));  // the target's track: id 1, then id 2 (a switch)
    if (k == 4) score.row(row(9, t0 + k, 400.0));   // a track on nothing
    score.advance(t0 + k);
  }
  EXPECT_EQ(score.times, 4u);
  EXPECT_EQ(score.id_switches, 1u);
  EXPECT_NEAR(score.false_track_s, 1.0, 1e-12);
  ASSERT_EQ(score.time_to_track_s.size(), 1u);
  EXPECT_NEAR(score.time_to_track_s.percentile(50), 0.7, 1e-6);
  EXPECT_EQ(score.targetsNeverTracked(), 0u);
  // Localisation 4 m² at each time; at the last also a false track (1250 m²).
  EXPECT_NEAR(score.localisation_m2, 16.0, 1e-6);
  EXPECT_NEAR(score.false_m2, 1250.0, 1e-9);
}

}  // namespace
}  // namespace sea_target_geolocation
