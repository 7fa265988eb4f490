/**
 * @file coverage.h
 * @brief The area searched (docs/formats.md, "coverage.geojson"): the camera's
 * footprint, limited to the band of ground range from the platform's nadir within which
 * a target can be detected (coverage.detect_range_m), swept over the flight; the area
 * newly seen in each interval (coverage.interval_s, on the grid of its whole multiples of
 * image time) and the union for the whole flight. Footprints are taken at the whole
 * multiples of coverage.sample_s (coverageSampleTime), so that a recording and its live
 * replay sweep the same footprints.
 * Polygon unions and differences by GEOS, in an azimuthal equidistant plane about the
 * first footprint's platform (GeographicLib; its scale error is below 1e-5 within 50 km);
 * areas are geodesic (GeographicLib's PolygonArea on the WGS-84 ellipsoid). The one rule
 * for `process` and the live Geolocator.
 */
#pragma once

#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sea_target_geolocation/core/config.h"
#include "sea_target_geolocation/geometry/geodesy.h"
#include "sea_target_geolocation/geometry/map_shapes.h"

namespace sea_target_geolocation {

/// One polygon: its outer ring counter-clockwise seen from above, then its holes
/// clockwise (RFC 7946 §3.1.6), each closed (the first point repeated at the end).
using CoverageRing = std::vector<GeodeticPoint>;
struct CoveragePolygon {
  std::vector<CoverageRing> rings;
};
/// A multipolygon: the sea seen, in pieces.
using CoverageArea = std::vector<CoveragePolygon>;

/// The geodesic area of @p area on WGS-84, km².
double coverageAreaKm2(const CoverageArea& area);

struct CoverageInterval {
  double start = 0.0, end = 0.0;  ///< image time
  CoverageArea area;              ///< seen in this interval and never before
  double area_km2 = 0.0;
};

/// The k-th footprint time, k × coverage.sample_s of image time.
inline double coverageSampleTime(long k, const CoverageConfig& c) { return static_cast<double>(k) * c.sample_s; }
/// The first k whose time is at or after @p t.
inline long firstCoverageSample(double t, const CoverageConfig& c) { return static_cast<long>(std::ceil(t / c.sample_s)); }

class CoverageAccumulator {
 public:
  explicit CoverageAccumulator(const CoverageConfig& config);
  ~CoverageAccumulator();
  CoverageAccumulator(const CoverageAccumulator&) = delete;
  CoverageAccumulator& operator=(const CoverageAccumulator&) = delete;

  /// Whether a footprint at @p stamp would be taken (coverage.sample_s after the last).
  bool due(double stamp) const;
  /// The footprint of the image at @p stamp seen from @p platform (only its ring is
  /// used), clipped to the detection band around the platform's nadir. Stamps must not
  /// go back (a live replay that restarts makes a new accumulator).
  void add(double stamp, const Footprint& footprint, const GeodeticPoint& platform);
  /// Closes the interval being gathered (the end of the flight).
  void finish();

  const std::vector<CoverageInterval>& intervals() const { return intervals_; }
  /// The union so far (closed intervals only).
  CoverageArea total() const;
  double totalKm2() const { return total_km2_; }
  std::size_t footprints() const { return footprints_; }
  /// Footprints with no sea inside the band (looking above the horizon, or beyond the band).
  std::size_t empty() const { return empty_; }
  const CoverageConfig& config() const { return config_; }

 private:
  struct Geos;
  void closeInterval();
  CoverageArea toArea(const void* geometry) const;

  CoverageConfig config_;
  std::unique_ptr<Geos> geos_;
  std::optional<double> last_sample_, interval_start_;
  double last_stamp_ = 0.0;
  std::vector<CoverageInterval> intervals_;
  double total_km2_ = 0.0;
  std::size_t footprints_ = 0, empty_ = 0;
};

/// coverage.geojson: a FeatureCollection with one MultiPolygon Feature per interval
/// (properties `start`, `end` ISO UTC, `area_km2`: the area first seen then) and last the
/// whole flight's (`start`, `end`, `area_km2`, `detect_range_m`, `footprints`).
std::string coverageGeojson(const CoverageAccumulator& coverage);
/// coverage.kml: the same, each interval a Placemark with its TimeSpan.
std::string coverageKml(const CoverageAccumulator& coverage);

}  // namespace sea_target_geolocation
