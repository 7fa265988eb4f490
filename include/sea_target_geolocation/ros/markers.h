/**
 * @file markers.h
 * @brief The rviz markers (docs/ros.md) built from the core's shapes (map_shapes.h): the
 * Geolocator's platform track, camera footprint, line of sight to each located target,
 * the targets with labels and their 95 % ellipses; the Tracker's tracks with their
 * ellipses, drift arrows and history. Everything is given
 * in ECEF or geodetic coordinates and drawn in the `map` frame.
 */
#pragma once

#include <ros/time.h>
#include <visualization_msgs/MarkerArray.h>

#include <Eigen/Geometry>

#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <vector>

#include "sea_target_geolocation/TargetGeolocationArray.h"
#include "sea_target_geolocation/TargetTrackArray.h"
#include "sea_target_geolocation/geometry/geodesy.h"
#include "sea_target_geolocation/geometry/map_shapes.h"
#include "sea_target_geolocation/reporting/coverage.h"

namespace sea_target_geolocation {

/// What one located image shows.
struct MarkerScene {
  ros::Time stamp;
  Eigen::Isometry3d map_from_earth = Eigen::Isometry3d::Identity();
  const std::deque<Eigen::Vector3d>* track_ecef = nullptr;  ///< platform positions, oldest first
  Footprint footprint;                                       ///< cameraFootprint() of the image
  Eigen::Vector3d platform_ecef = Eigen::Vector3d::Zero();
  const TargetGeolocationArray* results = nullptr;
  double scale = 1.0;  ///< line widths and sizes (1: a helicopter at a few km)
  bool labels = true;  ///< false when the Tracker labels the targets (one label a target)
};

/**
 * @brief The markers of @p scene. Namespaces: `platform_track` (kept), and for 2 s
 * `camera_footprint` (outline), `camera_footprint_area` (the sea the image shows,
 * translucent), `horizon` (the footprint's horizon edge), `line_of_sight`, `targets`,
 * `labels`, `label_leaders`, `uncertainty` (ids are the target ids). The 95 % ellipses
 * are drawn above the spheres; labels are decluttered (placeLabels).
 */
visualization_msgs::MarkerArray sceneMarkers(const MarkerScene& scene);

/// What the Tracker shows: every track at one time, with a short history of each.
struct TrackScene {
  ros::Time stamp;
  Eigen::Isometry3d map_from_earth = Eigen::Isometry3d::Identity();
  const TargetTrackArray* tracks = nullptr;
  const std::map<std::int64_t, std::deque<GeodeticPoint>>* history = nullptr;  ///< oldest first
  double scale = 1.0;
  double drift_horizon_s = 600.0;  ///< the drift arrow's length in time
};

/**
 * @brief The markers of @p scene, per track (ids are the target ids) for 2 s:
 * `track_latest` (sphere), `track_labels`, `track_ellipse` (95 %), `drift_arrow`
 * (where the drift takes it in drift_horizon_s), `track_history`.
 */
visualization_msgs::MarkerArray trackSceneMarkers(const TrackScene& scene);

/**
 * @brief The area searched (namespace `coverage`: the flight's area outlined, blue, and
 * `coverage_latest`: the latest interval's new sea, orange; kept until replaced), each
 * ring as a line at @p height_m (the sea under the platform: the outlines lie on it).
 */
visualization_msgs::MarkerArray coverageMarkers(const ros::Time& stamp, const Eigen::Isometry3d& map_from_earth,
                                                const CoverageArea& total, const CoverageArea* latest, double height_m,
                                                double scale = 1.0);

/**
 * @brief A north arrow and a scale bar for the operator's view (namespace `view_aids`,
 * frame tracks_centre, which the view follows, so they stay in its corner): an arrow of
 * 60 m with "N" at (−@p half_width_m + 40, @p half_height_m − 80) m, and a bar of 100 m
 * with "100 m" below it at (−@p half_width_m + 40, −@p half_height_m + 40) m.
 */
visualization_msgs::MarkerArray viewAidMarkers(const ros::Time& stamp, double half_width_m, double half_height_m,
                                               double scale = 1.0);
/// Half the 3-D view of rviz/seageo.rviz at 1600 × 900, in metres at its 2 px/m: the view
/// is ≈ 915 × 810 px beside the camera overlay docked at 640 px (rviz/window_state.py).
constexpr double kOperatorViewHalfWidth_m = 225.0, kOperatorViewHalfHeight_m = 200.0;

/// The newest clicked pixel's result (namespace `clicked_pixel`, kept until the next
/// click): a white sphere where it was located and a label with its position.
visualization_msgs::MarkerArray pixelMarkers(const ros::Time& stamp, const Eigen::Isometry3d& map_from_earth,
                                             const TargetGeolocation& result, double scale = 1.0);

/// Half the width and height (m) of a label's text of @p height: 0.6·height a character
/// of its longest line, 1.3·height a line.
struct LabelBlock {
  double half_width, half_height;
};
LabelBlock labelBlock(const std::string& text, double height);

/**
 * @brief Where labels go (map), for a view from above (rviz/seageo.rviz): each label's
 * block beside its target — north, east, south or west of it, then further north or
 * south — at the first place where it overlaps no label placed before and no target
 * (a square of one label height around each), so that none hides another or a target;
 * drawn 2·@p height up, above the spheres and ellipses. A crowd beyond 12 steps keeps
 * the first place (north).
 */
std::vector<Eigen::Vector3d> placeLabels(const std::vector<Eigen::Vector3d>& anchors,
                                         const std::vector<std::string>& texts, double height);

}  // namespace sea_target_geolocation
