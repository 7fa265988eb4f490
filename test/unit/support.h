// Helpers shared by the unit tests: geometry set-ups, the worked example of
// docs/frames.md, a simulated pass.
#pragma once

#include <Eigen/Core>
#include <random>

#include "sea_target_geolocation/geometry/geolocator.h"
#include "sea_target_geolocation/app/simulator.h"
#include "sea_target_geolocation/io/scenario.h"

namespace sea_target_geolocation::test {

/// Draws for the random geometry sweeps, the same on every run.
struct Sweep {
  std::mt19937_64 rng{20230101};
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }
};

/// The worked example of docs/frames.md.
Observation workedExample();

/// The reference hardware with the sea on the bare WGS-84 ellipsoid (surface.model
/// ellipsoid, offset 0) and a straight line of sight (no refraction): the geometry of
/// the worked example, config/ellipsoid.yaml.
Config ellipsoidConfig();

/// The reference hardware over EGM96 (the default surface, named).
Config egm96Config();

/// A straight noise-free pass at 300 m with five targets 1.5 to 5 km ahead, a wide
/// lens tracking target 3, over EGM96.
Scenario longRangePass();

/// ECEF of a geodetic point.
Eigen::Vector3d ecefFromGeodetic(double lat_deg, double lon_deg, double height_m);

/// Distance in metres between two ECEF points.
inline double distance(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return (a - b).norm(); }

/// Pan and tilt (degrees, in the configured sign convention) that put the optical
/// axis along @p direction_enu for this INS attitude and installation.
PodAngles pointAt(const Config& config, const InsPose& ins, const Eigen::Vector3d& direction_enu, double focal_mm);

/// A simulated flight as the streams `process` reads (every detection parsed).
RecordedStreams streamsOf(const Simulation& simulation);

/// Unit vector from the platform to a point, in the platform's ENU frame.
Eigen::Vector3d directionEnu(const InsPose& ins, const Eigen::Vector3d& point_ecef);

}  // namespace sea_target_geolocation::test
