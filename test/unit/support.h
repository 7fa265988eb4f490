// Helpers shared by the core tests: geometry set-ups and the SPEC §2 worked example.
#pragma once

#include <Eigen/Core>
#include <random>

#include "sea_target_geolocation/geolocator.h"
#include "sea_target_geolocation/simulator.h"

namespace sea_target_geolocation::test {

/// The worked example of SPEC §2 (seed §2.3).
Observation workedExample();

/// The reference hardware with the sea on the bare WGS-84 ellipsoid (surface.model
/// ellipsoid, offset 0): the geometry of SPEC §2's worked example. The default
/// surface is EGM96 (SPEC §10).
Config ellipsoidConfig();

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
