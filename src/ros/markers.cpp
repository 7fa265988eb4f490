#include "sea_target_geolocation/ros/markers.h"

#include <cstdio>

#include "sea_target_geolocation/frame_chain.h"
#include "sea_target_geolocation/map_shapes.h"

namespace sea_target_geolocation {

namespace {

geometry_msgs::Point point(const Eigen::Vector3d& p) {
  geometry_msgs::Point q;
  q.x = p.x();
  q.y = p.y();
  q.z = p.z();
  return q;
}

std_msgs::ColorRGBA color(float r, float g, float b, float a = 1.0f) {
  std_msgs::ColorRGBA c;
  c.r = r;
  c.g = g;
  c.b = b;
  c.a = a;
  return c;
}

/// Markers in `map` at one stamp, sized by one scale.
class Drawer {
 public:
  Drawer(const ros::Time& stamp, const Eigen::Isometry3d& map_from_earth, double scale)
      : stamp_(stamp), map_from_earth_(map_from_earth), scale_(scale) {}

  visualization_msgs::Marker marker(const char* ns, int id, int type) const {
    visualization_msgs::Marker m;
    m.header.stamp = stamp_;
    m.header.frame_id = frames::kMap;
    m.ns = ns;
    m.id = id;
    m.type = type;
    m.action = visualization_msgs::Marker::ADD;
    m.pose.orientation.w = 1.0;
    m.lifetime = ros::Duration(2.0);
    return m;
  }
  Eigen::Vector3d inMap(const Eigen::Vector3d& ecef) const { return map_from_earth_ * ecef; }
  Eigen::Vector3d inMap(const GeodeticPoint& p) const {
    Eigen::Vector3d ecef;
    ecefFromEnu(p.lat_deg, p.lon_deg, p.height_m, ecef);
    return inMap(ecef);
  }
  /// A line through @p points (geodetic), or nothing when it has fewer than two.
  template <typename Points>
  void line(visualization_msgs::MarkerArray& array, visualization_msgs::Marker m, const Points& points) const {
    for (const GeodeticPoint& p : points) m.points.push_back(point(inMap(p)));
    if (m.points.size() >= 2) array.markers.push_back(m);
  }
  double scale() const { return scale_; }

 private:
  ros::Time stamp_;
  Eigen::Isometry3d map_from_earth_;
  double scale_;
};

class SceneBuilder : public Drawer {
 public:
  explicit SceneBuilder(const MarkerScene& scene)
      : Drawer(scene.stamp, scene.map_from_earth, scene.scale), scene_(scene) {}

  void track(visualization_msgs::MarkerArray& array) const {
    if (!scene_.track_ecef || scene_.track_ecef->size() < 2) return;
    auto m = marker("platform_track", 0, visualization_msgs::Marker::LINE_STRIP);
    m.scale.x = 8.0 * scene_.scale;
    m.color = color(0.2f, 0.6f, 1.0f);
    m.lifetime = ros::Duration(0);
    for (const auto& p : *scene_.track_ecef) m.points.push_back(point(inMap(p)));
    array.markers.push_back(m);
  }

  void footprint(visualization_msgs::MarkerArray& array) const {
    auto m = marker("camera_footprint", 0, visualization_msgs::Marker::LINE_STRIP);
    m.scale.x = 5.0 * scene_.scale;
    m.color = color(1.0f, 1.0f, 0.2f);
    line(array, m, scene_.footprint);
  }

  /// The sphere, label and 95 % ellipse of one located target.
  void target(visualization_msgs::MarkerArray& array, const TargetGeolocation& t) const {
    const int id = static_cast<int>(t.target_id);
    const GeodeticPoint where{t.lat_deg, t.lon_deg, t.height_m};
    const Eigen::Vector3d at = inMap(where);

    auto sphere = marker("targets", id, visualization_msgs::Marker::SPHERE);
    sphere.pose.position = point(at);
    sphere.scale.x = sphere.scale.y = sphere.scale.z = 30.0 * scene_.scale;
    sphere.color = color(1.0f, 0.1f, 0.1f);
    array.markers.push_back(sphere);

    auto label = marker("labels", id, visualization_msgs::Marker::TEXT_VIEW_FACING);
    label.pose.position = point(at + Eigen::Vector3d(0, 0, 60.0 * scene_.scale));
    label.scale.z = 40.0 * scene_.scale;
    label.color = color(1.0f, 1.0f, 1.0f);
    char text[96];
    std::snprintf(text, sizeof text, "%lld  %.5f, %.5f  CEP95 %.0f m", static_cast<long long>(t.target_id), t.lat_deg,
                  t.lon_deg, t.cep95_m);
    label.text = text;
    array.markers.push_back(label);

    auto ellipse = marker("uncertainty", id, visualization_msgs::Marker::LINE_STRIP);
    ellipse.scale.x = 4.0 * scene_.scale;
    ellipse.color = color(1.0f, 0.5f, 0.0f);
    line(array, ellipse, errorEllipse95(where, t.sigma_east_m, t.sigma_north_m, t.corr_east_north));
  }

 private:
  const MarkerScene& scene_;
};

/// The Tracker's markers of one track.
void trackMarkers(const Drawer& d, visualization_msgs::MarkerArray& array, const TargetTrack& t,
                  const std::deque<GeodeticPoint>* history, double horizon_s) {
  const int id = static_cast<int>(t.target_id);
  const GeodeticPoint where{t.lat_deg, t.lon_deg, t.height_m};
  const Eigen::Vector3d at = d.inMap(where);
  auto sphere = d.marker("track_latest", id, visualization_msgs::Marker::SPHERE);
  sphere.pose.position = point(at);
  sphere.scale.x = sphere.scale.y = sphere.scale.z = 20.0 * d.scale();
  sphere.color = color(0.1f, 1.0f, 0.3f);
  array.markers.push_back(sphere);

  auto label = d.marker("track_labels", id, visualization_msgs::Marker::TEXT_VIEW_FACING);
  label.pose.position = point(at + Eigen::Vector3d(0, 0, -50.0 * d.scale()));
  label.scale.z = 35.0 * d.scale();
  label.color = color(0.6f, 1.0f, 0.6f);
  char text[128];
  std::snprintf(text, sizeof text, "track %lld  %.5f, %.5f  drift %.2f m/s %03.0f°  CEP95 %.0f m",
                static_cast<long long>(t.target_id), t.lat_deg, t.lon_deg, t.speed_mps, t.course_deg, t.cep95_m);
  label.text = text;
  array.markers.push_back(label);

  auto ellipse = d.marker("track_ellipse", id, visualization_msgs::Marker::LINE_STRIP);
  ellipse.scale.x = 3.0 * d.scale();
  ellipse.color = color(0.1f, 1.0f, 0.3f);
  d.line(array, ellipse, errorEllipse95(where, t.sigma_east_m, t.sigma_north_m, t.corr_east_north));

  auto arrow = d.marker("drift_arrow", id, visualization_msgs::Marker::LINE_STRIP);
  arrow.scale.x = 3.0 * d.scale();
  arrow.color = color(1.0f, 1.0f, 1.0f);
  d.line(array, arrow, driftArrow(where, t.vel_east_mps, t.vel_north_mps, horizon_s));

  if (history) {
    auto trail = d.marker("track_history", id, visualization_msgs::Marker::LINE_STRIP);
    trail.scale.x = 2.0 * d.scale();
    trail.color = color(0.1f, 0.8f, 0.3f, 0.7f);
    d.line(array, trail, *history);
  }
}

}  // namespace

visualization_msgs::MarkerArray trackSceneMarkers(const TrackScene& scene) {
  const Drawer d(scene.stamp, scene.map_from_earth, scene.scale);
  visualization_msgs::MarkerArray array;
  if (!scene.tracks) return array;
  for (const TargetTrack& t : scene.tracks->tracks) {
    const std::deque<GeodeticPoint>* history = nullptr;
    if (scene.history) {
      const auto found = scene.history->find(t.target_id);
      if (found != scene.history->end()) history = &found->second;
    }
    trackMarkers(d, array, t, history, scene.drift_horizon_s);
  }
  return array;
}

visualization_msgs::MarkerArray sceneMarkers(const MarkerScene& scene) {
  const SceneBuilder b(scene);
  visualization_msgs::MarkerArray array;
  b.track(array);
  b.footprint(array);
  auto los = b.marker("line_of_sight", 0, visualization_msgs::Marker::LINE_LIST);
  los.scale.x = 3.0 * scene.scale;
  los.color = color(0.0f, 1.0f, 0.4f, 0.8f);
  const Eigen::Vector3d platform = b.inMap(scene.platform_ecef);
  if (scene.results) {
    for (const TargetGeolocation& t : scene.results->targets) {
      if (t.status != TargetGeolocation::OK) continue;
      los.points.push_back(point(platform));
      los.points.push_back(point(b.inMap(GeodeticPoint{t.lat_deg, t.lon_deg, t.height_m})));
      b.target(array, t);
    }
  }
  if (!los.points.empty()) array.markers.push_back(los);
  return array;
}

}  // namespace sea_target_geolocation
