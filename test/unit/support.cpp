#include "support.h"

#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/LocalCartesian.hpp>

#include <cmath>

#include "sea_target_geolocation/geometry/gimbal.h"

namespace sea_target_geolocation::test {

Config ellipsoidConfig() {
  Config config;
  config.surface.model = "ellipsoid";
  // The worked example's straight line of sight (config/ellipsoid.yaml).
  config.atmosphere.refraction_k = 0.0;
  config.sigmas.refraction_k = 0.0;
  return config;
}

Config egm96Config() {
  Config config;
  config.surface.model = "egm96";
  return config;
}

Scenario longRangePass() {
  Scenario s;
  s.seed = 11;
  s.duration_s = 20.0;
  s.path = "line";
  s.height_m = 300.0;
  s.speed_mps = 40.0;
  s.course_deg = 0.0;
  s.focal_mm = 25.0;
  s.pod_mode = "track";
  s.track_target = 3;
  s.targets = {{1, 1500, -150, 0, 0}, {2, 3000, 100, 0, 0}, {3, 4000, 0, 0.5, 0.3}, {4, 5000, 200, 0, 0},
               {5, 2200, -300, -0.4, 0}};
  s.heading = s.pitch = s.roll = s.pan = s.tilt = AngleNoise{};
  s.position_sigma_m = s.height_sigma_m = s.pixel_sigma_px = 0.0;
  s.config.surface.model = "egm96";
  return s;
}

Observation workedExample() {
  Observation o;
  o.ins = {38.864295959, 121.640563965, 86.9, 246.54, -0.22, 2.09};
  o.pod = {36.88, 1.82, 50.0};
  o.pixel = {240.0, 336.0};
  return o;
}

RecordedStreams streamsOf(const Simulation& sim) {
  RecordedStreams streams;
  streams.ins = sim.ins;
  streams.pod = sim.pod;
  for (const auto& d : sim.detections) streams.detections.push_back({d, streams.detections.size(), nullptr});
  return streams;
}

Eigen::Vector3d ecefFromGeodetic(double lat, double lon, double h) {
  Eigen::Vector3d p;
  GeographicLib::Geocentric::WGS84().Forward(lat, lon, h, p.x(), p.y(), p.z());
  return p;
}

Eigen::Vector3d directionEnu(const InsPose& ins, const Eigen::Vector3d& point) {
  const GeographicLib::LocalCartesian local(ins.lat_deg, ins.lon_deg, ins.height_m);
  Eigen::Vector3d enu;
  double lat, lon, h;
  GeographicLib::Geocentric::WGS84().Reverse(point.x(), point.y(), point.z(), lat, lon, h);
  local.Forward(lat, lon, h, enu.x(), enu.y(), enu.z());
  return enu.normalized();
}

PodAngles pointAt(const Config& config, const InsPose& ins, const Eigen::Vector3d& direction_enu, double focal_mm) {
  return podAnglesToward(config, ins, direction_enu, focal_mm);
}

}  // namespace sea_target_geolocation::test
