// Association by position (docs/tracking.md): detections with ids that mean nothing from
// one image to the next find their targets' tracks; close targets do not swap, not even
// when a large error common to each image moves them together; clutter is not confirmed;
// a target that leaves and comes back keeps its track only inside its coasting ellipse;
// two tracks of one target are merged; a detector gone wild is capped; a track that grew
// useless is dropped.
#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/LocalCartesian.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <map>
#include <random>
#include <set>
#include <vector>

#include "sea_target_geolocation/estimation/target_tracker.h"

namespace sea_target_geolocation {
namespace {

const GeographicLib::LocalCartesian kPlane(38.86, 121.64, 0.0, GeographicLib::Geocentric::WGS84());
constexpr double kT0 = 1.7e9;
constexpr double kImageHz = 30.0;
// A 640 × 512 image of ~0.5 m pixels: 0.08 km² of sea.
constexpr double kImageArea_m2 = 640 * 512 * 0.25;

TrackingConfig positionConfig() {
  TrackingConfig c;
  c.association = Association::Position;
  c.output_interval_s = 1.0;
  return c;
}

/// A detection at @p en (plane metres) with white noise σ @p white_m and a declared
/// common part of σ @p common_m; @p id the detector's (meaningless) id.
TrackMeasurement at(double t, const Eigen::Vector2d& en, double white_m, double common_m, std::int64_t id) {
  TrackMeasurement m;
  m.stamp = kT0 + t;
  m.target_id = id;
  kPlane.Reverse(en.x(), en.y(), 0.0, m.position.lat_deg, m.position.lon_deg, m.position.height_m);
  m.correlated_covariance = Eigen::Matrix2d::Identity() * common_m * common_m;
  m.covariance = Eigen::Matrix2d::Identity() * white_m * white_m + m.correlated_covariance;
  m.image_area_m2 = kImageArea_m2;
  return m;
}

Eigen::Vector2d planeOf(const GeodeticPoint& p) {
  double e, n, u;
  kPlane.Forward(p.lat_deg, p.lon_deg, p.height_m, e, n, u);
  return {e, n};
}

/// Feeds the image in a random order with random ids; returns, per object index, the
/// tracks its detections fed (confirmed ones).
struct Scene {
  TargetTracker tracker;
  std::map<int, std::set<std::int64_t>> tracks_of_object;
  std::mt19937_64 rng{5};
  explicit Scene(const TrackingConfig& c) : tracker(c) {}
  void image(double t, std::vector<std::pair<int, TrackMeasurement>> dets) {
    std::shuffle(dets.begin(), dets.end(), rng);
    std::vector<TrackMeasurement> image;
    for (auto& [object, m] : dets) {
      m.target_id = static_cast<std::int64_t>(image.size());  // a box number in this image
      image.push_back(m);
    }
    tracker.advanceTo(kT0 + t, [](const TrackState&) {});
    const std::vector<FedTrack> fed = tracker.addImage(image);
    for (std::size_t k = 0; k < fed.size(); ++k) {
      if (fed[k].confirmed && dets[k].first >= 0) tracks_of_object[dets[k].first].insert(fed[k].track);
    }
  }
};

TEST(Association, TwoTargetsCrossing20mApartKeepTheirTracks) {
  // Two boats on opposite courses at 2 m/s, 20 m apart where they pass; each image also
  // moves both detections by a common error of σ 3 m (declared correlated), and each by
  // 0.5 m of its own.
  Scene run(positionConfig());
  std::normal_distribution<double> own(0.0, 0.5), common(0.0, 3.0);
  for (int k = 0; k < 60 * 30; ++k) {
    const double t = k / kImageHz;
    const Eigen::Vector2d shift(common(run.rng), common(run.rng));
    const Eigen::Vector2d a(-60.0 + 2.0 * t, 0.0), b(60.0 - 2.0 * t, 20.0);
    run.image(t, {{0, at(t, a + shift + Eigen::Vector2d(own(run.rng), own(run.rng)), 0.5, 3.0, 0)},
                  {1, at(t, b + shift + Eigen::Vector2d(own(run.rng), own(run.rng)), 0.5, 3.0, 0)}});
  }
  ASSERT_EQ(run.tracks_of_object.size(), 2u);
  ASSERT_EQ(run.tracks_of_object[0].size(), 1u);
  ASSERT_EQ(run.tracks_of_object[1].size(), 1u);
  // Ours, 1 and 2 in order of confirmation (the shuffled first images decide which is which).
  EXPECT_EQ(*run.tracks_of_object[0].begin() + *run.tracks_of_object[1].begin(), 3);
  EXPECT_EQ(run.tracker.latest().size(), 2u);
}

TEST(Association, ATargetComingIntoViewBesideTrackedOnesGetsItsOwnTrack) {
  // A scanning pod before calibration: the installation's σ (declared correlated, 50 m on
  // the sea) dwarfs the targets' spacing, while the real error is a steady offset and
  // 1 m of each detection's own. Two targets are tracked when a third comes into view
  // 64 m from each: inside the whole covariance's gate of both, yet no common error can
  // make it either of them. It must be a target of its own, not their outliers.
  Scene run(positionConfig());
  std::normal_distribution<double> own(0.0, 1.0), jitter(0.0, 2.0);
  const Eigen::Vector2d offset(30.0, -20.0);
  const std::vector<Eigen::Vector2d> targets{{0, 0}, {100, 0}, {50, 40}};
  for (int k = 0; k < 30 * 30; ++k) {
    const double t = k / kImageHz;
    const Eigen::Vector2d shift = offset + Eigen::Vector2d(jitter(run.rng), jitter(run.rng));
    std::vector<std::pair<int, TrackMeasurement>> dets;
    for (int o = 0; o < (t < 10.0 ? 2 : 3); ++o) {
      const Eigen::Vector2d p = targets[o] + shift + Eigen::Vector2d(own(run.rng), own(run.rng));
      dets.push_back({o, at(t, p, 1.0, 50.0, 0)});
    }
    run.image(t, dets);
    if (t < 10.5) continue;
    ASSERT_EQ(run.tracker.latest().size(), 3u) << "at " << t << " s";  // confirmed within 0.5 s of coming into view
  }
  for (int o = 0; o < 3; ++o) EXPECT_EQ(run.tracks_of_object[o].size(), 1u) << "object " << o;
  EXPECT_EQ(run.tracks_of_object[2].count(*run.tracks_of_object[0].begin()), 0u);
  EXPECT_EQ(run.tracks_of_object[2].count(*run.tracks_of_object[1].begin()), 0u);
  EXPECT_LE(run.tracker.associationCounts().outliers, 5u);
}

/// drifting_search's picture: five targets 50–100 m apart drifting at 0.1 m/s, 10 % of
/// detections missed, @p false_alarms() false alarms an image anywhere in a 400 m square.
void fiveTargetsIn(Scene& run, int images, const std::function<int()>& false_alarms) {
  std::normal_distribution<double> own(0.0, 0.7);
  std::uniform_real_distribution<double> u(0.0, 1.0), across(-200.0, 200.0);
  const std::vector<Eigen::Vector2d> targets{{0, 0}, {60, 0}, {0, 80}, {-70, 50}, {50, 100}};
  for (int k = 0; k < images; ++k) {
    const double t = k / kImageHz;
    std::vector<std::pair<int, TrackMeasurement>> dets;
    for (int o = 0; o < 5; ++o) {
      if (u(run.rng) < 0.1) continue;
      const Eigen::Vector2d p = targets[o] + Eigen::Vector2d(0.1, -0.05) * t;
      dets.push_back({o, at(t, p + Eigen::Vector2d(own(run.rng), own(run.rng)), 0.7, 0.0, 0)});
    }
    for (int n = false_alarms(); n > 0; --n) {
      dets.push_back({-1, at(t, Eigen::Vector2d(across(run.rng), across(run.rng)), 0.7, 0.0, 0)});
    }
    run.image(t, dets);
  }
}

TEST(Association, FiveTargetsInClutterGiveFiveTracksAndNoClutterTrack) {
  // One false alarm every second image.
  Scene run(positionConfig());
  std::uniform_real_distribution<double> u(0.0, 1.0);
  fiveTargetsIn(run, 120 * 30, [&] { return u(run.rng) < 0.5 ? 1 : 0; });
  EXPECT_EQ(run.tracker.latest().size(), 5u);
  for (int o = 0; o < 5; ++o) EXPECT_EQ(run.tracks_of_object[o].size(), 1u) << "object " << o;
  EXPECT_EQ(run.tracker.associationCounts().clutter_raised_images, 0u);  // the sea gave what was configured
}

TEST(Association, ClutterDenserThanConfiguredIsSeenAndConfirmsNoTrack) {
  // A rough sea: 20 whitecaps an image where the configuration says 0.5. Taken at its
  // word, the configured density makes clutter that falls together three times in five
  // images look like a target; the density the detections show does not.
  Scene run(positionConfig());
  std::poisson_distribution<int> whitecaps(20.0);
  fiveTargetsIn(run, 120 * 30, [&] { return whitecaps(run.rng); });
  EXPECT_EQ(run.tracker.latest().size(), 5u);
  for (int o = 0; o < 5; ++o) EXPECT_EQ(run.tracks_of_object[o].size(), 1u) << "object " << o;
  const AssociationCounts& a = run.tracker.associationCounts();
  EXPECT_GE(a.clutter_raised_images, a.images - ClutterEstimate::kWindow);  // all but the first second
  // A lower bound of what was seen: below the 20 an image, above half of it.
  EXPECT_GT(a.clutter_assumed_max, 10.0);
  EXPECT_LT(a.clutter_assumed_max, 20.0);
}

/// @p images images of @p per_image false alarms each, uniform over a 0.08 km² image, each
/// with white noise σ @p white_m and a declared common part σ @p common_m; returns the
/// confirmed tracks summed over the images.
std::uint64_t confirmedInClutter(Scene& run, int images, int per_image, double white_m, double common_m) {
  std::uniform_real_distribution<double> across(-140.0, 140.0);
  std::uint64_t confirmed = 0;
  for (int k = 0; k < images; ++k) {
    const double t = k / kImageHz;
    std::vector<std::pair<int, TrackMeasurement>> dets;
    for (int j = 0; j < per_image; ++j) {
      dets.push_back({-1, at(t, Eigen::Vector2d(across(run.rng), across(run.rng)), white_m, common_m, 0)});
    }
    run.image(t, dets);
    confirmed += run.tracker.latest().size();
  }
  return confirmed;
}

TEST(Association, PureClutterIsNeverConfirmed) {
  // 10,000 images of two false alarms each.
  TrackingConfig c = positionConfig();
  c.clutter_per_image = 2.0;
  Scene run(c);
  EXPECT_EQ(confirmedInClutter(run, 10000, 2, 0.7, 0.0), 0u);
  EXPECT_GE(run.tracker.unconfirmedTracks(), 19000u);  // (almost) every false alarm began a tentative track
}

TEST(Association, ALoneFalseAlarmBesideATentativeTrackIsNoEvidence) {
  // The pod looking away from its targets before calibration: one false alarm an image,
  // each declared with a common error of σ 40 m (its whole-covariance gate spans the
  // image). Alone in its image, a false alarm paired with a tentative track measures the
  // image's displacement only by itself: fitted to itself it would look like a target.
  TrackingConfig c = positionConfig();
  c.clutter_per_image = 1.0;
  Scene run(c);
  EXPECT_EQ(confirmedInClutter(run, 3000, 1, 3.0, 40.0), 0u);
}

TEST(Association, ADetectionTooVagueToPlaceIsNotTracked) {
  // A target tracked 1 km from the platform; then, near the horizon, a detection 50 km
  // out with a σ of 20 km: inside the track's gate on paper, nowhere near it in fact.
  TargetTracker tracker(positionConfig());
  for (int k = 0; k < 30; ++k) tracker.addImage({at(k / kImageHz, {0.0, 1000.0}, 1.0, 0.0, 0)});
  ASSERT_EQ(tracker.latest().size(), 1u);
  const TrackState before = tracker.latest().front();
  TrackMeasurement far = at(1.0, {0.0, 50000.0}, 20000.0, 0.0, 0);
  const std::vector<FedTrack> fed = tracker.addImage({far});
  EXPECT_EQ(fed[0].update, TrackUpdate::Vague);
  EXPECT_EQ(tracker.associationCounts().vague_detections, 1u);
  EXPECT_EQ(tracker.associationCounts().seeded, 1u);  // (only the first detection began a track)
  ASSERT_EQ(tracker.latest().size(), 1u);
  EXPECT_EQ(tracker.latest().front().detections, before.detections);
}

/// A target seen for 60 s, hidden for 60 s, then seen again at @p back (plane metres).
std::set<std::int64_t> leaveAndComeBack(const Eigen::Vector2d& back) {
  TrackingConfig c = positionConfig();
  Scene run(c);
  std::normal_distribution<double> own(0.0, 0.5);
  const Eigen::Vector2d drift(0.2, 0.1);
  for (int k = 0; k < 240 * 30; ++k) {
    const double t = k / kImageHz;
    if (t >= 60.0 && t < 120.0) continue;
    const Eigen::Vector2d p = t < 60.0 ? Eigen::Vector2d(drift * t) : Eigen::Vector2d(back + drift * (t - 120.0));
    run.image(t, {{0, at(t, p + Eigen::Vector2d(own(run.rng), own(run.rng)), 0.5, 0.0, 0)}});
  }
  return run.tracks_of_object[0];
}

TEST(Association, ATargetBackAfter60sKeepsItsTrackInsideItsCoastingEllipse) {
  // Where its drift took it: the same track. 300 m away: another target, a new track.
  EXPECT_EQ(leaveAndComeBack(Eigen::Vector2d(0.2, 0.1) * 120.0), (std::set<std::int64_t>{1}));
  EXPECT_EQ(leaveAndComeBack(Eigen::Vector2d(300.0, 0.0)), (std::set<std::int64_t>{1, 2}));
}

TEST(Association, TwoTracksOfOneTargetAreMergedIntoTheOlder) {
  // A target tracked for a second, unseen for two, then seen 45 m from where its track
  // went (beyond twice the gate: a new track begins). As the old one coasts, its ellipse
  // grows until the new one is inside it: one target, and the older id is kept.
  TargetTracker tracker(positionConfig());
  auto feed = [&tracker](double t, const Eigen::Vector2d& en) {
    tracker.advanceTo(kT0 + t, [](const TrackState&) {});
    return tracker.addImage({at(t, en, 0.5, 0.0, 7)});
  };
  for (int k = 0; k < 30; ++k) feed(k / kImageHz, {0.0, 0.0});
  ASSERT_EQ(tracker.latest().size(), 1u);
  double two_tracks_until = 0.0;
  std::vector<FedTrack> fed;
  for (double t = 3.0; t < 100.0 && tracker.associationCounts().merged == 0; t += 1.0 / kImageHz) {
    fed = feed(t, {45.0, 0.0});
    if (tracker.size() == 2) two_tracks_until = t;
  }
  EXPECT_EQ(tracker.associationCounts().merged, 1u);
  // The detection of the merging image fed the track merged away: it is the keeper's (a
  // caller holding it for a track id would otherwise wait for a track that is gone).
  ASSERT_EQ(fed.size(), 1u);
  EXPECT_EQ(fed[0].update, TrackUpdate::Updated);
  EXPECT_EQ(fed[0].track, 1);
  EXPECT_TRUE(fed[0].confirmed && fed[0].was_confirmed);
  ASSERT_TRUE(fed[0].whitened_innovation.has_value()) << "its innovation still counts for the health check";
  EXPECT_GT(two_tracks_until, 3.5);  // (the new track lived beside the old for a while)
  ASSERT_EQ(tracker.size(), 1u);
  ASSERT_EQ(tracker.latest().size(), 1u);
  EXPECT_EQ(tracker.latest()[0].target_id, 1);
  // It took the fed one's state: where the target is now (the detections' 0.5 m σ).
  EXPECT_NEAR((planeOf(tracker.latest()[0].position) - Eigen::Vector2d(45.0, 0.0)).norm(), 0.0, 1.0);
  EXPECT_EQ(tracker.associationCounts().merged_confirmed, 1u);  // (the newer had been confirmed too)
}

TEST(Association, KeepsTheLatestDetectorIdBesideOurs) {
  TargetTracker tracker(positionConfig());
  for (int k = 0; k < 10; ++k) {
    TrackMeasurement m = at(k / kImageHz, {10.0, 10.0}, 0.5, 0.0, k < 9 ? 40 + k : kNoDetectorId);
    tracker.advanceTo(m.stamp, [](const TrackState&) {});
    tracker.addImage({m});
  }
  ASSERT_EQ(tracker.latest().size(), 1u);
  EXPECT_EQ(tracker.latest()[0].target_id, 1);
  EXPECT_EQ(tracker.latest()[0].detector_id, kNoDetectorId);  // the last came without one
  EXPECT_NEAR((planeOf(tracker.latest()[0].position) - Eigen::Vector2d(10.0, 10.0)).norm(), 0.0, 1.0);
}

TEST(Association, PureClutterDenserThanConfiguredIsNeverConfirmed) {
  // 3,000 images of 50 false alarms each, configured at 0.5.
  Scene run(positionConfig());
  EXPECT_EQ(confirmedInClutter(run, 3000, 50, 0.7, 0.0), 0u);
}

TEST(Association, CapsADetectorGoneWildAndCountsIt) {
  TargetTracker tracker(positionConfig());
  std::vector<TrackMeasurement> image;
  for (int k = 0; k < 10000; ++k) image.push_back(at(0.0, {k * 5.0, 0.0}, 0.5, 0.0, k));
  const std::vector<FedTrack> fed = tracker.addImage(image);
  ASSERT_EQ(fed.size(), image.size());
  std::size_t capped = 0;
  for (const FedTrack& f : fed) capped += f.update == TrackUpdate::Capped;
  EXPECT_EQ(capped, 10000u - 100u);
  EXPECT_EQ(tracker.associationCounts().capped, capped);
  EXPECT_EQ(tracker.size(), 100u);
}

TEST(Association, DropsATrackWhoseSigmaGrewPastUseAndSaysSo) {
  TrackingConfig c = positionConfig();
  c.max_sigma_m = 20.0;  // the drift's 1 m/s prior: past 20 m about 20 s after the last detection
  TargetTracker tracker(c);
  for (int k = 0; k < 5; ++k) {
    const double t = k / kImageHz;
    tracker.advanceTo(kT0 + t, [](const TrackState&) {});
    tracker.addImage({at(t, {0.0, 0.0}, 0.5, 0.0, 3)});
  }
  ASSERT_EQ(tracker.latest().size(), 1u);
  tracker.addImage({at(15.0, {500.0, 500.0}, 0.5, 0.0, 3)});  // far away: a new tentative track
  EXPECT_EQ(tracker.associationCounts().vague_dropped, 0u);
  tracker.addImage({at(30.0, {500.0, 500.0}, 0.5, 0.0, 3)});
  EXPECT_EQ(tracker.associationCounts().vague_dropped, 1u);
  EXPECT_TRUE(tracker.latest().empty());
}

TEST(Association, DetectorIdModeIsTheTrackerByIds) {
  TrackingConfig c = positionConfig();
  c.association = Association::DetectorId;
  TargetTracker tracker(c);
  for (int k = 0; k < 5; ++k) {
    const double t = k / kImageHz;
    // Two detections with one id, 300 m apart: by ids one track, the far one an outlier.
    const std::vector<FedTrack> fed = tracker.addImage({at(t, {0, 0}, 0.5, 0.0, 9), at(t, {300, 0}, 0.5, 0.0, 9)});
    EXPECT_EQ(fed[0].track, 9);
    if (k > 0) {
      EXPECT_EQ(fed[1].update, TrackUpdate::Outlier);
    }
  }
  const std::vector<FedTrack> fed = tracker.addImage({at(1.0, {0, 0}, 0.5, 0.0, kNoDetectorId)});
  EXPECT_EQ(fed[0].update, TrackUpdate::NoId);
  ASSERT_EQ(tracker.latest().size(), 1u);
  EXPECT_EQ(tracker.latest()[0].target_id, 9);
}

}  // namespace
}  // namespace sea_target_geolocation
