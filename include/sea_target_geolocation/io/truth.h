/**
 * @file truth.h
 * @brief Surveyed or simulated truth (truth.csv, docs/formats.md): a static position or a track
 * per target, and the error of an estimate against it (docs/frames.md).
 */
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sea_target_geolocation/geometry/geodesy.h"
#include "sea_target_geolocation/geometry/geolocator.h"

namespace sea_target_geolocation {

/// Surveyed or simulated truth per target: one static position, or a track.
class TruthTable {
 public:
  void add(std::int64_t target_id, std::optional<double> stamp, const GeodeticPoint& point);
  /// Sorts the tracks; call once after the last add().
  void finish();
  /// The truth of a target at a time: static, or interpolated on its track (nothing
  /// outside the track's time span or for unknown targets).
  std::optional<GeodeticPoint> at(std::int64_t target_id, double stamp) const;
  /// at() with its ECEF position and normal: a static target's computed once, a track's
  /// interpolated between its points' (computed once, in finish()). The interpolated
  /// point lies on the chord, d²/8R below the surface for points d apart (2e-8 m at 1 m,
  /// 2 cm at 1 km), along the normal: the footpoint distances of the truth errors move by
  /// far less than that.
  std::optional<GeodeticEcefPoint> ecefAt(std::int64_t target_id, double stamp) const;
  bool empty() const { return targets_.empty(); }
  std::vector<std::int64_t> targets() const;
  struct Entry {
    double stamp;
    GeodeticPoint point;
  };
  const std::vector<Entry>& track(std::int64_t target_id) const { return targets_.at(target_id).track; }
  bool isStatic(std::int64_t target_id) const;

  /// Which truth target a detection (its frame and the detector's id) is — from
  /// truth_detections.csv (docs/formats.md); nothing for clutter or a detection the file
  /// does not name. Without that file, the detector's id is the target's.
  std::optional<std::int64_t> objectOf(std::int64_t frame, std::int64_t detector_id) const;
  /// Names the truth target (nothing: clutter) of the detection (@p frame, @p detector_id).
  void addDetection(std::int64_t frame, std::int64_t detector_id, std::optional<std::int64_t> object);
  bool namesDetections() const { return names_detections_; }

 private:
  struct Target {
    std::vector<Entry> track;
    bool is_static = false;
    /// By finish(): geodeticEcefPoint of every entry of a track (of the first of a static target).
    std::vector<GeodeticEcefPoint> points;
  };
  std::map<std::int64_t, Target> targets_;
  bool names_detections_ = false;
  std::map<std::pair<std::int64_t, std::int64_t>, std::optional<std::int64_t>> detections_;
  /// Where a stamp falls on a target's track: entries upper − 1 and upper, weight w of
  /// upper; or, when single, the entry upper alone (a static target, the track's end).
  struct Bracket {
    const Target* target;
    std::size_t upper;
    double w;
    bool single;
  };
  std::optional<Bracket> bracket(std::int64_t target_id, double stamp) const;
  static GeodeticPoint pointOf(const Bracket& at);
};

TruthTable readTruthCsv(const std::string& path);
/// Adds truth_detections.csv (`frame,target_id,object_id`; an empty object_id is clutter)
/// to @p truth. A frame and id given twice is an error (the ids of one image are unique).
void readTruthDetectionsCsv(const std::string& path, TruthTable& truth);
/// One row per detection: its frame, the detector's id, the object (nothing: clutter).
struct DetectionObject {
  std::int64_t frame, detector_id;
  std::optional<std::int64_t> object;
};
void writeTruthDetectionsCsv(const std::string& path, const std::vector<DetectionObject>& rows);

void writeTruthCsv(const std::string& path, const TruthTable& truth);

/// Error against truth (docs/frames.md): geodesic distance estimate → truth, and that
/// divided by the geodesic distance platform → truth.
struct TruthError {
  double error_m = 0.0;
  double rel_error = 0.0;
};
TruthError compareWithTruth(const Geolocation& estimate, const InsPose& platform, const GeodeticPoint& truth);
/// The same from geodeticEcefPoint() of the platform and of the truth, which a caller
/// may keep for the detections of an image and for a static target.
TruthError compareWithTruth(const Geolocation& estimate, const GeodeticEcefPoint& platform,
                            const GeodeticEcefPoint& truth);

}  // namespace sea_target_geolocation
