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

class SceneBuilder {
 public:
  explicit SceneBuilder(const MarkerScene& scene) : scene_(scene) {}

  visualization_msgs::Marker marker(const char* ns, int id, int type) const {
    visualization_msgs::Marker m;
    m.header.stamp = scene_.stamp;
    m.header.frame_id = frames::kMap;
    m.ns = ns;
    m.id = id;
    m.type = type;
    m.action = visualization_msgs::Marker::ADD;
    m.pose.orientation.w = 1.0;
    m.lifetime = ros::Duration(2.0);
    return m;
  }
  Eigen::Vector3d inMap(const Eigen::Vector3d& ecef) const { return scene_.map_from_earth * ecef; }
  Eigen::Vector3d inMap(const GeodeticPoint& p) const {
    Eigen::Vector3d ecef;
    ecefFromEnu(p.lat_deg, p.lon_deg, p.height_m, ecef);
    return inMap(ecef);
  }
  /// A line through @p points (geodetic), or nothing when it has fewer than two.
  void line(visualization_msgs::MarkerArray& array, visualization_msgs::Marker m,
            const std::vector<GeodeticPoint>& points) const {
    for (const GeodeticPoint& p : points) m.points.push_back(point(inMap(p)));
    if (m.points.size() >= 2) array.markers.push_back(m);
  }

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

}  // namespace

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
