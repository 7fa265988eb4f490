#include "sea_target_geolocation/ros/markers.h"

#include <algorithm>
#include <cstdio>
#include <string>

#include "sea_target_geolocation/geometry/frame_chain.h"
#include "sea_target_geolocation/geometry/map_shapes.h"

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

/// Marker sizes (m) at marker_scale 1, chosen for rviz/seageo.rviz's operator view:
/// from above, 2 px a metre, following the targets (docs/ros.md, "The operator's view"):
/// a track's 8 m sphere is 16 px, a 12 m label 24 px high (its glyphs ≥ 12 px) — distinct from a
/// 95 % ellipse of a few tens of metres.
namespace sized {
constexpr double kTargetSphere = 4.0, kTrackSphere = 8.0, kClickSphere = 6.0;
constexpr double kLabel = 12.0;
constexpr double kEllipseLine = 1.5, kDriftLine = 1.5, kHistoryLine = 1.0, kLeader = 0.8;
constexpr double kPlatformTrack = 3.0, kFootprint = 2.5, kHorizon = 5.0, kLineOfSight = 1.2;
constexpr double kCoverage = 3.0, kCoverageLatest = 2.0;
}  // namespace sized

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
    m.scale.x = sized::kPlatformTrack * scene_.scale;
    m.color = color(0.2f, 0.6f, 1.0f);
    m.lifetime = ros::Duration(0);
    for (const auto& p : *scene_.track_ecef) m.points.push_back(point(inMap(p)));
    array.markers.push_back(m);
  }

  void footprint(visualization_msgs::MarkerArray& array) const {
    const std::vector<GeodeticPoint>& ring = scene_.footprint.ring;
    if (ring.size() < 4) return;  // (closed: at least a triangle)
    auto m = marker("camera_footprint", 0, visualization_msgs::Marker::LINE_STRIP);
    m.scale.x = sized::kFootprint * scene_.scale;
    m.color = color(1.0f, 1.0f, 0.2f);
    line(array, m, ring);
    // The area: a fan from the centroid (the footprint is convex), translucent.
    auto area = marker("camera_footprint_area", 0, visualization_msgs::Marker::TRIANGLE_LIST);
    area.scale.x = area.scale.y = area.scale.z = 1.0;
    area.color = color(1.0f, 1.0f, 0.2f, 0.15f);
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    std::vector<Eigen::Vector3d> corners;
    for (std::size_t k = 0; k + 1 < ring.size(); ++k) corners.push_back(inMap(ring[k]));
    for (const auto& p : corners) centre += p / static_cast<double>(corners.size());
    // Each triangle counter-clockwise seen from above (normal up: lit from above in
    // rviz); the ring runs either way round depending on the camera's roll.
    const Eigen::Vector3d up = (centre - inMap(Eigen::Vector3d::Zero())).normalized();
    for (std::size_t k = 0; k < corners.size(); ++k) {
      const Eigen::Vector3d& a = corners[k];
      const Eigen::Vector3d& b = corners[(k + 1) % corners.size()];
      const bool ccw = (a - centre).cross(b - centre).dot(up) > 0.0;
      for (const Eigen::Vector3d& p : {centre, ccw ? a : b, ccw ? b : a}) area.points.push_back(point(p));
    }
    array.markers.push_back(area);
    auto horizon = marker("horizon", 0, visualization_msgs::Marker::LINE_STRIP);
    horizon.scale.x = sized::kHorizon * scene_.scale;
    horizon.color = color(1.0f, 0.6f, 0.1f);
    line(array, horizon, scene_.footprint.horizon);
  }

  /// The sphere, label and 95 % ellipse of one located target.
  void target(visualization_msgs::MarkerArray& array, const TargetGeolocation& t) const {
    const int id = static_cast<int>(t.target_id);
    const GeodeticPoint where{t.lat_deg, t.lon_deg, t.height_m};
    const Eigen::Vector3d at = inMap(where);

    auto sphere = marker("targets", id, visualization_msgs::Marker::SPHERE);
    sphere.pose.position = point(at);
    sphere.scale.x = sphere.scale.y = sphere.scale.z = kSphere_m * scene_.scale;
    sphere.color = color(1.0f, 0.1f, 0.1f);
    array.markers.push_back(sphere);

    // The ellipse above the sphere's top, so that a view from above shows it over it.
    auto ellipse = marker("uncertainty", id, visualization_msgs::Marker::LINE_STRIP);
    ellipse.scale.x = sized::kEllipseLine * scene_.scale;
    ellipse.color = color(1.0f, 0.5f, 0.0f);
    GeodeticPoint lifted = where;
    lifted.height_m += 0.5 * kSphere_m * scene_.scale + 1.0;
    line(array, ellipse, errorEllipse95(lifted, t.sigma_east_m, t.sigma_north_m, t.corr_east_north));
  }

  static constexpr double kSphere_m = sized::kTargetSphere;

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
  sphere.scale.x = sphere.scale.y = sphere.scale.z = sized::kTrackSphere * d.scale();
  sphere.color = color(0.1f, 1.0f, 0.3f);
  array.markers.push_back(sphere);

  // Another colour than the sphere's: at a glance, where it is and how well it is known.
  auto ellipse = d.marker("track_ellipse", id, visualization_msgs::Marker::LINE_STRIP);
  ellipse.scale.x = sized::kEllipseLine * d.scale();
  ellipse.color = color(1.0f, 0.85f, 0.2f);
  GeodeticPoint lifted = where;
  lifted.height_m += 0.5 * sized::kTrackSphere * d.scale() + 1.0;  // above the sphere
  d.line(array, ellipse, errorEllipse95(lifted, t.sigma_east_m, t.sigma_north_m, t.corr_east_north));

  auto arrow = d.marker("drift_arrow", id, visualization_msgs::Marker::LINE_STRIP);
  arrow.scale.x = sized::kDriftLine * d.scale();
  arrow.color = color(1.0f, 1.0f, 1.0f);
  d.line(array, arrow, driftArrow(where, t.vel_east_mps, t.vel_north_mps, horizon_s));

  if (history) {
    auto trail = d.marker("track_history", id, visualization_msgs::Marker::LINE_STRIP);
    trail.scale.x = sized::kHistoryLine * d.scale();
    trail.color = color(0.1f, 0.8f, 0.3f, 0.7f);
    d.line(array, trail, *history);
  }
}

/// Text markers at placeLabels() positions, with a leader line to each anchor.
void labelMarkers(const Drawer& d, visualization_msgs::MarkerArray& array, const char* ns,
                  const std::vector<std::pair<int, Eigen::Vector3d>>& anchors, const std::vector<std::string>& texts,
                  double height, const std_msgs::ColorRGBA& colour) {
  if (anchors.empty()) return;
  std::vector<Eigen::Vector3d> at;
  for (const auto& anchor : anchors) at.push_back(anchor.second);
  const std::vector<Eigen::Vector3d> placed = placeLabels(at, texts, height);
  auto leaders = d.marker((std::string(ns) + "_leaders").c_str(), 0, visualization_msgs::Marker::LINE_LIST);
  leaders.scale.x = sized::kLeader * d.scale();
  leaders.color = colour;
  leaders.color.a = 0.6f;
  for (std::size_t i = 0; i < anchors.size(); ++i) {
    auto label = d.marker(ns, anchors[i].first, visualization_msgs::Marker::TEXT_VIEW_FACING);
    label.pose.position = point(placed[i]);
    label.scale.z = height;
    label.color = colour;
    label.text = texts[i];
    array.markers.push_back(label);
    // From the target to the nearest point of its label's block.
    const LabelBlock block = labelBlock(texts[i], height);
    const Eigen::Vector3d& a = anchors[i].second;
    const Eigen::Vector3d edge(std::clamp(a.x(), placed[i].x() - block.half_width, placed[i].x() + block.half_width),
                               std::clamp(a.y(), placed[i].y() - block.half_height, placed[i].y() + block.half_height),
                               placed[i].z());
    if ((edge - a).head<2>().norm() > 0.5 * height) {
      leaders.points.push_back(point(a));
      leaders.points.push_back(point(edge));
    }
  }
  if (!leaders.points.empty()) array.markers.push_back(leaders);
}

}  // namespace

LabelBlock labelBlock(const std::string& text, double height) {
  std::size_t lines = 1, longest = 0, run = 0;
  for (char c : text) {
    if (c == '\n') {
      ++lines;
      run = 0;
    } else if ((static_cast<unsigned char>(c) & 0xC0) != 0x80) {  // a character (UTF-8 lead byte)
      longest = std::max(longest, ++run);
    }
  }
  return {0.5 * 0.6 * height * static_cast<double>(longest), 0.5 * 1.3 * height * static_cast<double>(lines)};
}

std::vector<Eigen::Vector3d> placeLabels(const std::vector<Eigen::Vector3d>& anchors,
                                         const std::vector<std::string>& texts, double height) {
  // Rectangles in the sea plane (x east, y north): centre and half sizes.
  struct Box {
    Eigen::Vector2d c;
    double hw, hh;
    bool overlaps(const Box& o) const { return std::abs(c.x() - o.c.x()) < hw + o.hw && std::abs(c.y() - o.c.y()) < hh + o.hh; }
  };
  const double keep = 0.5 * height;  // around each target: its sphere and a margin
  std::vector<Box> taken;
  for (const Eigen::Vector3d& a : anchors) taken.push_back({a.head<2>(), keep, keep});
  std::vector<Eigen::Vector3d> placed;
  for (std::size_t i = 0; i < anchors.size(); ++i) {
    const LabelBlock b = labelBlock(texts[i], height);
    const Eigen::Vector2d a = anchors[i].head<2>();
    const double gap = keep + 0.3 * height;
    // Nearest first: north, east, south, west of the target, then further north and south.
    std::vector<Eigen::Vector2d> offsets{{0, gap + b.half_height}, {gap + b.half_width, 0}, {0, -gap - b.half_height},
                                         {-gap - b.half_width, 0}};
    for (int k = 1; k <= 12; ++k) {
      const double step = k * (2 * b.half_height + 0.3 * height);
      offsets.push_back({0, gap + b.half_height + step});
      offsets.push_back({0, -gap - b.half_height - step});
    }
    Box chosen{a + offsets.front(), b.half_width, b.half_height};
    for (const Eigen::Vector2d& o : offsets) {
      const Box candidate{a + o, b.half_width, b.half_height};
      if (std::none_of(taken.begin(), taken.end(), [&](const Box& t) { return candidate.overlaps(t); })) {
        chosen = candidate;
        break;
      }
    }
    taken.push_back(chosen);
    // Above the spheres and the ellipses (drawn a few metres up), so that nothing covers it.
    placed.emplace_back(chosen.c.x(), chosen.c.y(), anchors[i].z() + 2.0 * height);
  }
  return placed;
}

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
  // One label a track (the target's), decluttered.
  std::vector<std::pair<int, Eigen::Vector3d>> anchors;
  std::vector<std::string> texts;
  for (const TargetTrack& t : scene.tracks->tracks) {
    char text[128];
    std::snprintf(text, sizeof text, "T%lld  drift %.2f m/s %03.0f°\n%.5f, %.5f  CEP95 %.0f m",
                  static_cast<long long>(t.target_id), t.speed_mps, t.course_deg, t.lat_deg, t.lon_deg, t.cep95_m);
    anchors.emplace_back(static_cast<int>(t.target_id), d.inMap(GeodeticPoint{t.lat_deg, t.lon_deg, t.height_m}));
    texts.push_back(text);
  }
  labelMarkers(d, array, "track_labels", anchors, texts, sized::kLabel * scene.scale, color(0.6f, 1.0f, 0.6f));
  return array;
}

visualization_msgs::MarkerArray pixelMarkers(const ros::Time& stamp, const Eigen::Isometry3d& map_from_earth,
                                             const TargetGeolocation& result, double scale) {
  const Drawer d(stamp, map_from_earth, scale);
  visualization_msgs::MarkerArray array;
  if (result.status != TargetGeolocation::OK) return array;
  const Eigen::Vector3d at = d.inMap(GeodeticPoint{result.lat_deg, result.lon_deg, result.height_m});
  auto sphere = d.marker("clicked_pixel", 0, visualization_msgs::Marker::SPHERE);
  sphere.pose.position = point(at);
  sphere.scale.x = sphere.scale.y = sphere.scale.z = sized::kClickSphere * scale;
  sphere.color = color(1.0f, 1.0f, 1.0f);
  sphere.lifetime = ros::Duration(0);
  array.markers.push_back(sphere);
  auto label = d.marker("clicked_pixel", 1, visualization_msgs::Marker::TEXT_VIEW_FACING);
  label.pose.position = point(at + Eigen::Vector3d(0, -1.5 * sized::kLabel * scale, 2.0));
  label.scale.z = sized::kLabel * scale;
  label.color = color(1.0f, 1.0f, 1.0f);
  label.lifetime = ros::Duration(0);
  char text[96];
  std::snprintf(text, sizeof text, "clicked  %.5f, %.5f  CEP95 %.0f m", result.lat_deg, result.lon_deg, result.cep95_m);
  label.text = text;
  array.markers.push_back(label);
  return array;
}

visualization_msgs::MarkerArray coverageMarkers(const ros::Time& stamp, const Eigen::Isometry3d& map_from_earth,
                                                const CoverageArea& total, const CoverageArea* latest, double height_m,
                                                double scale) {
  const Drawer d(stamp, map_from_earth, scale);
  visualization_msgs::MarkerArray array;
  auto outline = [&](const char* ns, const CoverageArea& area, std_msgs::ColorRGBA c, double width) {
    auto m = d.marker(ns, 0, visualization_msgs::Marker::LINE_LIST);
    m.scale.x = width * scale;
    m.color = c;
    m.lifetime = ros::Duration(0);  // kept until the next interval replaces it
    for (const CoveragePolygon& polygon : area) {
      for (const CoverageRing& ring : polygon.rings) {
        for (std::size_t i = 0; i + 1 < ring.size(); ++i) {
          m.points.push_back(point(d.inMap(GeodeticPoint{ring[i].lat_deg, ring[i].lon_deg, height_m})));
          m.points.push_back(point(d.inMap(GeodeticPoint{ring[i + 1].lat_deg, ring[i + 1].lon_deg, height_m})));
        }
      }
    }
    // An empty LINE_LIST is an error in rviz: DELETE the namespace's marker instead.
    if (m.points.empty()) m.action = visualization_msgs::Marker::DELETE;
    array.markers.push_back(m);
  };
  outline("coverage", total, color(0.2f, 0.5f, 1.0f, 0.9f), sized::kCoverage);
  if (latest) outline("coverage_latest", *latest, color(1.0f, 0.65f, 0.0f, 0.9f), sized::kCoverageLatest);
  return array;
}

visualization_msgs::MarkerArray viewAidMarkers(const ros::Time& stamp, double half_width_m, double half_height_m,
                                               double scale) {
  const Drawer d(stamp, Eigen::Isometry3d::Identity(), scale);
  visualization_msgs::MarkerArray array;
  auto inCentre = [&](visualization_msgs::Marker m) {
    m.header.frame_id = frames::kTracksCentre;
    m.lifetime = ros::Duration(0);
    m.color = color(1.0f, 1.0f, 1.0f);
    return m;
  };
  const double x = -half_width_m + 40.0;
  const double north_y = half_height_m - 80.0, bar_y = -half_height_m + 40.0;
  auto arrow = inCentre(d.marker("view_aids", 0, visualization_msgs::Marker::LINE_LIST));
  arrow.scale.x = 2.0 * scale;
  const std::vector<Eigen::Vector3d> north{{x, north_y, 5}, {x, north_y + 60, 5}, {x, north_y + 60, 5},
                                           {x - 10, north_y + 42, 5}, {x, north_y + 60, 5}, {x + 10, north_y + 42, 5}};
  for (const Eigen::Vector3d& p : north) arrow.points.push_back(point(p));
  // The scale bar with end ticks: 100 m.
  const std::vector<Eigen::Vector3d> bar{{x, bar_y, 5},       {x + 100, bar_y, 5},      {x, bar_y - 6, 5},
                                         {x, bar_y + 6, 5},   {x + 100, bar_y - 6, 5},  {x + 100, bar_y + 6, 5}};
  for (const Eigen::Vector3d& p : bar) arrow.points.push_back(point(p));
  array.markers.push_back(arrow);
  auto n = inCentre(d.marker("view_aids", 1, visualization_msgs::Marker::TEXT_VIEW_FACING));
  n.pose.position = point(Eigen::Vector3d(x, north_y + 75, 5));
  n.scale.z = 1.4 * sized::kLabel * scale;
  n.text = "N";
  array.markers.push_back(n);
  auto metres = inCentre(d.marker("view_aids", 2, visualization_msgs::Marker::TEXT_VIEW_FACING));
  metres.pose.position = point(Eigen::Vector3d(x + 50, bar_y - 16, 5));
  metres.scale.z = sized::kLabel * scale;
  metres.text = "100 m";
  array.markers.push_back(metres);
  return array;
}

visualization_msgs::MarkerArray sceneMarkers(const MarkerScene& scene) {
  const SceneBuilder b(scene);
  visualization_msgs::MarkerArray array;
  b.track(array);
  b.footprint(array);
  auto los = b.marker("line_of_sight", 0, visualization_msgs::Marker::LINE_LIST);
  los.scale.x = sized::kLineOfSight * scene.scale;
  los.color = color(0.45f, 0.7f, 1.0f, 0.5f);  // faint, and no colour of a track's
  const Eigen::Vector3d platform = b.inMap(scene.platform_ecef);
  std::vector<std::pair<int, Eigen::Vector3d>> anchors;
  std::vector<std::string> texts;
  if (scene.results) {
    for (const TargetGeolocation& t : scene.results->targets) {
      if (t.status != TargetGeolocation::OK) continue;
      const Eigen::Vector3d at = b.inMap(GeodeticPoint{t.lat_deg, t.lon_deg, t.height_m});
      los.points.push_back(point(platform));
      los.points.push_back(point(at));
      b.target(array, t);
      char text[96];
      std::snprintf(text, sizeof text, "%lld  CEP95 %.0f m\n%.5f, %.5f", static_cast<long long>(t.target_id),
                    t.cep95_m, t.lat_deg, t.lon_deg);
      anchors.emplace_back(static_cast<int>(t.target_id), at);
      texts.push_back(text);
    }
  }
  if (scene.labels) labelMarkers(b, array, "labels", anchors, texts, sized::kLabel * scene.scale, color(1.0f, 1.0f, 1.0f));
  if (!los.points.empty()) array.markers.push_back(los);
  return array;
}

}  // namespace sea_target_geolocation
