// The Geolocator's rviz markers from a scene: what is drawn, where, and what is not.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "sea_target_geolocation/geometry/map_shapes.h"
#include "sea_target_geolocation/ros/markers.h"
#include "sea_target_geolocation/geometry/rotations.h"

namespace sea_target_geolocation {
namespace {

/// map = ENU at the datum, as the FrameChain publishes it.
Eigen::Isometry3d mapFromEarth(const GeodeticPoint& datum) {
  Eigen::Vector3d origin;
  const Eigen::Matrix3d ecef_from_enu = ecefFromEnu(datum.lat_deg, datum.lon_deg, datum.height_m, origin);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = ecef_from_enu.transpose();
  t.translation() = -(ecef_from_enu.transpose() * origin);
  return t;
}

Eigen::Vector3d ecefOf(const GeodeticPoint& p) {
  Eigen::Vector3d ecef;
  ecefFromEnu(p.lat_deg, p.lon_deg, p.height_m, ecef);
  return ecef;
}

TargetGeolocation located(std::int64_t id, double lat, double lon, double sigma_m) {
  TargetGeolocation t;
  t.target_id = id;
  t.status = TargetGeolocation::OK;
  t.lat_deg = lat;
  t.lon_deg = lon;
  t.sigma_east_m = t.sigma_north_m = sigma_m;
  t.cep95_m = 2.0 * sigma_m;
  return t;
}

std::map<std::string, std::vector<const visualization_msgs::Marker*>> byNamespace(
    const visualization_msgs::MarkerArray& array) {
  std::map<std::string, std::vector<const visualization_msgs::Marker*>> out;
  for (const auto& m : array.markers) out[m.ns].push_back(&m);
  return out;
}
// (The markers point into the array: it must outlive the map.)
void byNamespace(visualization_msgs::MarkerArray&&) = delete;

TEST(Markers, LocatedTargetsGetASphereALabelAnEllipseAndALineOfSight) {
  const GeodeticPoint datum{38.9, 121.6, 0.0};
  TargetGeolocationArray results;
  results.targets.push_back(located(7, 38.91, 121.61, 10.0));
  TargetGeolocation lost;
  lost.target_id = 8;
  lost.status = TargetGeolocation::NO_POSE;
  results.targets.push_back(lost);
  const std::deque<Eigen::Vector3d> track{ecefOf({38.89, 121.6, 300.0}), ecefOf({38.895, 121.6, 300.0})};

  MarkerScene scene;
  scene.map_from_earth = mapFromEarth(datum);
  scene.track_ecef = &track;
  scene.platform_ecef = track.back();
  scene.footprint.ring = circleAround({38.91, 121.61, 0.0}, 500.0);  // (any closed ring)
  scene.results = &results;
  const visualization_msgs::MarkerArray array = sceneMarkers(scene);
  const auto ns = byNamespace(array);

  for (const char* name : {"targets", "labels", "uncertainty"}) {
    ASSERT_EQ(ns.count(name), 1u) << name;
    ASSERT_EQ(ns.at(name).size(), 1u) << name << ": the NO_POSE target is not drawn";
    EXPECT_EQ(ns.at(name)[0]->id, 7);
    EXPECT_EQ(ns.at(name)[0]->header.frame_id, "map");
  }
  // The sphere where the target is, in map = ENU at the datum (to the mm).
  const Eigen::Vector3d at = scene.map_from_earth * ecefOf({38.91, 121.61, 0.0});
  const auto& sphere = ns.at("targets")[0]->pose.position;
  EXPECT_NEAR((Eigen::Vector3d(sphere.x, sphere.y, sphere.z) - at).norm(), 0.0, 1e-3);
  // The ellipse of σ = 10 m is k95·10 m from it all round (the sea curves 0.5 mm in 25 m),
  // 3 m up: above the 4 m sphere's top, so that a view from above shows it.
  const auto& ellipse = ns.at("uncertainty")[0]->points;
  ASSERT_EQ(ellipse.size(), 37u);
  for (std::size_t i = 0; i < ellipse.size(); ++i) {
    const auto& p = ellipse[i];
    EXPECT_NEAR((Eigen::Vector3d(p.x, p.y, p.z) - at).norm(), std::hypot(kEllipse95Scale * 10.0, 3.0), 2e-3) << i;
    EXPECT_NEAR(p.z - at.z(), 3.0, 0.05) << i;
  }
  EXPECT_NE(ns.at("labels")[0]->text.find("CEP95 20 m"), std::string::npos) << ns.at("labels")[0]->text;
  ASSERT_EQ(ns.count("line_of_sight"), 1u);
  EXPECT_EQ(ns.at("line_of_sight")[0]->points.size(), 2u);  // platform → target 7 only
  ASSERT_EQ(ns.count("platform_track"), 1u);
  EXPECT_EQ(ns.at("platform_track")[0]->points.size(), 2u);
  EXPECT_EQ(ns.at("platform_track")[0]->lifetime.toSec(), 0.0);  // kept
  ASSERT_EQ(ns.count("camera_footprint"), 1u);
  EXPECT_EQ(ns.at("camera_footprint")[0]->points.size(), 37u);
  ASSERT_EQ(ns.count("camera_footprint_area"), 1u) << "the footprint is an area, not only its outline";
  EXPECT_EQ(ns.at("camera_footprint_area")[0]->points.size(), 3u * 36u);  // a fan of 36 triangles
  EXPECT_EQ(ns.count("horizon"), 0u) << "no horizon edge given, none drawn";
}

// The labels of close targets, seen as rviz/seageo.rviz sees them (from above, north
// up): no label over another, none over a target (a label height square around each),
// each near its own target. The blocks are labelBlock's (0.6 × height a character).
TEST(Markers, LabelsOfCloseTargetsDoNotOverlapFromAbove) {
  const GeodeticPoint datum{38.9, 121.6, 0.0};
  TargetGeolocationArray results;
  // Four targets within 120 m, and one 3 km away.
  results.targets = {located(1, 38.9100, 121.6100, 8.0), located(2, 38.9105, 121.6102, 8.0),
                     located(3, 38.9098, 121.6110, 8.0), located(4, 38.9110, 121.6095, 8.0),
                     located(5, 38.9370, 121.6100, 8.0)};
  MarkerScene scene;
  scene.map_from_earth = mapFromEarth(datum);
  scene.results = &results;
  const visualization_msgs::MarkerArray array = sceneMarkers(scene);
  const auto ns = byNamespace(array);
  ASSERT_EQ(ns.at("labels").size(), 5u) << "one label a target";
  const auto& labels = ns.at("labels");
  std::vector<Eigen::Vector2d> targets;
  for (const auto* m : ns.at("targets")) targets.emplace_back(m->pose.position.x, m->pose.position.y);
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const auto& a = *labels[i];
    const LabelBlock ba = labelBlock(a.text, a.scale.z);
    EXPECT_NE(a.text.find('\n'), std::string::npos) << "two lines: id and CEP95, then the position";
    for (std::size_t j = i + 1; j < labels.size(); ++j) {
      const auto& b = *labels[j];
      const LabelBlock bb = labelBlock(b.text, b.scale.z);
      const bool overlap = std::abs(a.pose.position.x - b.pose.position.x) < ba.half_width + bb.half_width &&
                           std::abs(a.pose.position.y - b.pose.position.y) < ba.half_height + bb.half_height;
      EXPECT_FALSE(overlap) << "labels " << a.text << " / " << b.text;
    }
    for (const Eigen::Vector2d& t : targets) {
      const bool covers = std::abs(a.pose.position.x - t.x()) < ba.half_width + 0.5 * a.scale.z &&
                          std::abs(a.pose.position.y - t.y()) < ba.half_height + 0.5 * a.scale.z;
      EXPECT_FALSE(covers) << "label " << a.text << " covers a target";
    }
    // Near its own target: within a few label heights of it.
    const Eigen::Vector2d own = targets[i];
    EXPECT_LT((Eigen::Vector2d(a.pose.position.x, a.pose.position.y) - own).norm(), 12.0 * a.scale.z) << a.text;
  }
  // A lone target's label sits just north of it (no leader needed).
  const auto& lone = *labels[4];
  EXPECT_NEAR(lone.pose.position.x, targets[4].x(), 1e-6);
  EXPECT_GT(lone.pose.position.y, targets[4].y());
  // Labels off (the Tracker labels the targets): none, and no leaders.
  scene.labels = false;
  const visualization_msgs::MarkerArray quiet = sceneMarkers(scene);
  EXPECT_EQ(byNamespace(quiet).count("labels"), 0u);
  EXPECT_EQ(byNamespace(quiet).count("labels_leaders"), 0u);
}

TEST(Markers, NothingToDrawGivesNoEmptyMarkers) {
  MarkerScene scene;
  const std::deque<Eigen::Vector3d> one{Eigen::Vector3d(6378137.0, 0, 0)};
  scene.track_ecef = &one;                  // a single position is no line
  scene.footprint.ring = {{38.9, 121.6, 0.0}};  // nor is a single corner
  TargetGeolocationArray none;
  scene.results = &none;
  EXPECT_TRUE(sceneMarkers(scene).markers.empty());
}

TEST(Markers, TracksGetTheirLatestPositionEllipseDriftArrowAndHistory) {
  const GeodeticPoint datum{38.9, 121.6, 0.0};
  TargetTrackArray tracks;
  TargetTrack t;
  t.target_id = 4;
  t.lat_deg = 38.91;
  t.lon_deg = 121.61;
  t.vel_north_mps = 0.5;  // drifting north at 0.5 m/s: 300 m in the 600 s of the arrow
  t.speed_mps = 0.5;
  t.sigma_east_m = t.sigma_north_m = 5.0;
  t.cep95_m = 12.2;
  tracks.tracks.push_back(t);
  const std::map<std::int64_t, std::deque<GeodeticPoint>> history{
      {4, {{38.9095, 121.61, 0.0}, {38.9098, 121.61, 0.0}, {38.91, 121.61, 0.0}}}};
  TrackScene scene;
  scene.map_from_earth = mapFromEarth(datum);
  scene.tracks = &tracks;
  scene.history = &history;
  const visualization_msgs::MarkerArray array = trackSceneMarkers(scene);
  const auto ns = byNamespace(array);
  for (const char* name : {"track_latest", "track_labels", "track_ellipse", "drift_arrow", "track_history"}) {
    ASSERT_EQ(ns.count(name), 1u) << name;
    EXPECT_EQ(ns.at(name)[0]->id, 4);
    EXPECT_EQ(ns.at(name)[0]->header.frame_id, "map");
  }
  const Eigen::Vector3d at = scene.map_from_earth * ecefOf({38.91, 121.61, 0.0});
  const auto& arrow = ns.at("drift_arrow")[0]->points;
  ASSERT_EQ(arrow.size(), 5u);  // tail, tip, barb, tip, barb
  const Eigen::Vector3d tip(arrow[1].x, arrow[1].y, arrow[1].z);
  // 300 m north of the target (1 cm: the sea curves 7 mm over 300 m).
  EXPECT_NEAR((tip - at).norm(), 300.0, 0.01);
  // North in map is the datum's: 0.01° of longitude away the meridian is turned by
  // Δλ·sin φ = 0.0063°, 3.3 cm over 300 m.
  EXPECT_NEAR(tip.x() - at.x(), -300.0 * deg2rad(0.01 * std::sin(deg2rad(38.91))), 0.005);
  EXPECT_GT(tip.y() - at.y(), 299.9);
  const auto& ellipse = ns.at("track_ellipse")[0]->points;
  ASSERT_EQ(ellipse.size(), 37u);
  // 5 m up: above the 8 m sphere.
  for (const auto& p : ellipse) EXPECT_NEAR((Eigen::Vector3d(p.x, p.y, p.z) - at).norm(), std::hypot(kEllipse95Scale * 5.0, 5.0), 2e-3);
  // Yellow, not the sphere's green: at a glance, the target and how well it is known.
  EXPECT_NE(ns.at("track_ellipse")[0]->color.g, ns.at("track_latest")[0]->color.g);
  EXPECT_EQ(ns.at("track_history")[0]->points.size(), 3u);
  EXPECT_NE(ns.at("track_labels")[0]->text.find("drift 0.50 m/s 000"), std::string::npos) << ns.at("track_labels")[0]->text;
}

TEST(Markers, AClickedPixelIsASphereAndALabelWhereItWasLocated) {
  const GeodeticPoint datum{38.9, 121.6, 0.0};
  const Eigen::Isometry3d map_from_earth = mapFromEarth(datum);
  const visualization_msgs::MarkerArray array = pixelMarkers(ros::Time(1), map_from_earth, located(-1, 38.91, 121.61, 5.0));
  ASSERT_EQ(array.markers.size(), 2u);
  const Eigen::Vector3d at = map_from_earth * ecefOf({38.91, 121.61, 0.0});
  const auto& p = array.markers[0].pose.position;
  EXPECT_NEAR((Eigen::Vector3d(p.x, p.y, p.z) - at).norm(), 0.0, 1e-3);
  EXPECT_EQ(array.markers[0].ns, "clicked_pixel");
  EXPECT_NE(array.markers[1].text.find("38.91000, 121.61000"), std::string::npos) << array.markers[1].text;
  TargetGeolocation lost = located(-1, 38.91, 121.61, 5.0);
  lost.status = TargetGeolocation::NO_POSE;
  EXPECT_TRUE(pixelMarkers(ros::Time(1), map_from_earth, lost).markers.empty()) << "nothing drawn where nothing was located";
}

}  // namespace
}  // namespace sea_target_geolocation

namespace sea_target_geolocation {
namespace {

TEST(Markers, TheViewHasANorthArrowAndAHundredMetreBar) {
  const visualization_msgs::MarkerArray aids =
      viewAidMarkers(ros::Time(100.0), kOperatorViewHalfWidth_m, kOperatorViewHalfHeight_m);
  ASSERT_EQ(aids.markers.size(), 3u);
  for (const auto& m : aids.markers) {
    EXPECT_EQ(m.header.frame_id, "tracks_centre");  // the frame the view follows: they stay in its corner
    EXPECT_EQ(m.ns, "view_aids");
  }
  const auto& lines = aids.markers[0].points;
  ASSERT_EQ(lines.size(), 12u);
  EXPECT_NEAR(lines[1].y - lines[0].y, 60.0, 1e-9);  // the arrow points north (+y of map)
  EXPECT_NEAR(lines[0].x, lines[1].x, 1e-9);
  EXPECT_NEAR(lines[7].x - lines[6].x, 100.0, 1e-9);  // the bar is 100 m
  EXPECT_EQ(aids.markers[1].text, "N");
  EXPECT_EQ(aids.markers[2].text, "100 m");
}

}  // namespace
}  // namespace sea_target_geolocation
