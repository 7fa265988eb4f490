/**
 * @file map_writer.h
 * @brief The maps of a `process` run: results.geojson and results.kml.
 */
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sea_target_geolocation/reporting/coverage.h"
#include "sea_target_geolocation/reporting/outcome.h"
#include "sea_target_geolocation/geometry/surface.h"
#include "sea_target_geolocation/reporting/track_log.h"
#include "sea_target_geolocation/io/truth.h"

namespace sea_target_geolocation {

/**
 * @brief GeoJSON and KML of a run: the platform track (1 s), each target's truth,
 * its estimates (individual points with their time and uncertainty when the whole run
 * has at most @p max_individual_points, else one multi-point per target thinned to at
 * most @p max_points_per_target in GeoJSON and a tenth of that in KML, the thinning
 * said in its name),
 * and the 95 % circle of each target's mean estimate; with tracks, each target's track
 * with its times (GeoJSON `coordTimes`, KML `gx:Track` for Google Earth's time slider),
 * its latest position with the 95 % ellipse and a drift arrow (where the drift takes
 * it in kDriftArrow_s).
 *
 * It keeps what the maps show, not every estimate (results.csv has those): memory
 * stays bounded however long the flight.
 */
class MapWriter {
 public:
  explicit MapWriter(std::size_t max_individual_points = 5000, std::size_t max_points_per_target = 20000)
      : max_individual_(max_individual_points), max_thinned_(std::max<std::size_t>(2, max_points_per_target)) {}
  // Movable, not copyable: it keeps a pointer into its own map.
  MapWriter(MapWriter&&) = default;
  MapWriter& operator=(MapWriter&&) = default;
  MapWriter(const MapWriter&) = delete;
  MapWriter& operator=(const MapWriter&) = delete;
  void add(const DetectionOutcome& outcome);
  /// The platform track at 1 s, heights made ellipsoidal by @p heights (GeoJSON, RFC 7946)
  /// and above mean sea level by @p egm96 (KML's `absolute`, Google Earth's EGM96).
  void addPlatformTrack(const std::vector<InsSample>& ins, const InsHeightModel& heights, const GeoidModel& egm96);
  void addTruth(const TruthTable& truth);
  void addTracks(const TrackLog& tracks);
  /// The area searched over the flight (map.png's overview draws it; coverage.geojson has it).
  void addCoverage(CoverageArea area) { coverage_ = std::move(area); }
  const CoverageArea& coverage() const { return coverage_; }
  static constexpr double kDriftArrow_s = 600.0;
  std::string geojson() const;
  std::string kml() const;

  struct Estimate {
    double stamp, lat, lon, cep95;
    std::optional<double> error;
  };
  /// One target's estimates as the maps see them.
  struct Target {
    std::uint64_t count = 0;
    double first_lon = 0.0;  ///< longitudes are averaged as offsets from this (antimeridian)
    double lat_sum = 0.0, lon_offset_sum = 0.0, cep95_sum = 0.0;
    std::uint64_t every = 1;  ///< thinned keeps the estimates whose index is a multiple of this
    std::vector<std::array<double, 3>> thinned;  ///< lat, lon, stamp
    std::vector<Estimate> individual;  ///< all of them, while the run has few enough
  };
  const std::map<std::int64_t, Target>& targets() const { return targets_; }
  /// The platform track: stamp, lat, lon, ellipsoidal height, MSL height (1 s apart).
  const std::vector<std::array<double, 5>>& platformTrack() const { return track_; }
  /// Each target's truth: one point, or its track at 1 s.
  const std::map<std::int64_t, std::vector<GeodeticPoint>>& truth() const { return truth_; }
  /// The mean of a target's estimates and the mean of their CEP95 radii.
  struct Mean {
    double lat, lon, cep95;
  };
  static Mean meanOf(const Target& target);
  /// A target's track: its tracks.csv rows and its latest state.
  struct TrackLine {
    std::vector<std::array<double, 3>> points;  ///< stamp, lat, lon of each tracks.csv row
    TrackState latest;
  };
  const std::map<std::int64_t, TrackLine>& trackLines() const { return tracks_; }
  /// Whether the maps carry individual points (the run has few enough).
  bool individual() const { return located_ <= max_individual_; }

 private:
  std::size_t max_individual_, max_thinned_;
  std::map<std::int64_t, Target> targets_;
  Target* last_target_ = nullptr;  ///< targets_[last_id_]
  std::int64_t last_id_ = 0;
  std::vector<std::array<double, 5>> track_;  // stamp, lat, lon, ellipsoidal height, MSL height
  CoverageArea coverage_;
  std::map<std::int64_t, std::vector<GeodeticPoint>> truth_;
  std::map<std::int64_t, TrackLine> tracks_;
  void appendPlatformGeojson(const std::function<void(const char*)>& begin_feature,
                             const std::function<void(const std::string&)>& end_feature, std::string& j) const;
  void appendTruthGeojson(const std::function<void(const char*)>& begin_feature,
                          const std::function<void(const std::string&)>& end_feature, std::string& j) const;
  void appendTargetsGeojson(const std::function<void(const char*)>& begin_feature,
                            const std::function<void(const std::string&)>& end_feature, std::string& j) const;
  void appendTracksGeojson(const std::function<void(const char*)>& begin_feature,
                           const std::function<void(const std::string&)>& end_feature, std::string& j) const;
  void appendTrackKml(std::int64_t id, std::string& k) const;
  /// A target's mean with its 95 % circle, and its estimates (each, or thinned).
  void appendEstimatesKml(const Target& target, std::string& k) const;
  std::size_t expectedGeojsonBytes() const;
  std::size_t located_ = 0;
};

}  // namespace sea_target_geolocation
