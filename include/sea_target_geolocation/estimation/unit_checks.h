/**
 * @file unit_checks.h
 * @brief Values that are legal one by one but whose whole-stream pattern fits only a
 * wrong unit or convention (docs/reliability.md, "Units"): pod or INS angles in radians,
 * a position in radians, a heading counter-clockwise (an ENU yaw), pixels normalised to
 * [0, 1] or from a binned image, detection stamps on another clock or scale than the
 * INS's. Each is a warning
 * naming the stream and the unit suspected, not a refusal: a pod staring within ±π
 * degrees is legal. Values that cannot be physical at all are refused where they are
 * read (config.h's checkPhysical, CameraModel::focalProblem, validation.h).
 */
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "sea_target_geolocation/geometry/camera.h"
#include "sea_target_geolocation/core/streams.h"

namespace sea_target_geolocation {

/**
 * @brief The INS and pod streams' patterns of a wrong unit or convention, gathered a
 * sample at a time and judged on demand: offline over a recording (poseUnitWarnings()),
 * live over what came since the histories last started.
 *
 * Beside the ranges that only radians fill, the heading's sense of turning: heading_deg
 * is clockwise from true north, so over ground that the platform covers at speed the
 * course minus the heading (the crab angle) stays nearly constant. A heading written
 * counter-clockwise (an ENU yaw as ROS REP 103 has it, 90° − heading, or a negated one)
 * turns against the course: then course + heading is what stays, and course − heading
 * spreads as the platform turns. Without a turn of about 80° or more both stay, and
 * nothing is said; a hovering or slow platform (under 20 m in 10 s) says nothing.
 */
class PoseUnitCheck {
 public:
  void addIns(const InsSample& sample);
  void addPod(const PodSample& sample);
  /// The warnings so far (empty: none), each beginning with the stream's name.
  std::vector<std::string> warnings(const std::string& ins_source, const std::string& pod_source) const;

 private:
  struct Range {
    double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
    void add(double v) { lo = v < lo ? v : lo, hi = v > hi ? v : hi; }
    double span() const { return hi - lo; }
    bool within(double a, double b) const { return lo >= a && hi <= b; }
  };
  /// The mean resultant of angles (degrees): its length in [0, 1] says how closely they agree.
  struct Resultant {
    double c = 0.0, s = 0.0;
    std::size_t n = 0;
    void add(double deg);
    double length() const;
    double meanDeg() const;
  };
  std::string headingSense(const std::string& source) const;

  std::size_t ins_count_ = 0, pod_count_ = 0;
  Range lat_, lon_, heading_, pitch_, roll_, pan_, tilt_;
  std::optional<InsSample> anchor_;  ///< where the current stretch of ground began
  double anchor_cos_lat_ = 1.0;
  Resultant crab_;     ///< course − heading over each stretch
  Resultant against_;  ///< course + heading
};

/// The warnings the INS and pod streams of a recording deserve (empty: none).
std::vector<std::string> poseUnitWarnings(const RecordedStreams& streams);

/// The range of the pixels of a detection stream, for pixelUnitWarning().
struct PixelExtent {
  std::uint64_t count = 0;
  double min_u = std::numeric_limits<double>::infinity(), max_u = -std::numeric_limits<double>::infinity();
  double min_v = std::numeric_limits<double>::infinity(), max_v = -std::numeric_limits<double>::infinity();
  void add(const Pixel& p) {
    ++count;
    min_u = p.u < min_u ? p.u : min_u;
    max_u = p.u > max_u ? p.u : max_u;
    min_v = p.v < min_v ? p.v : min_v;
    max_v = p.v > max_v ? p.v : max_v;
  }
};

/// The warning a detection stream's pixels deserve for this camera (empty: none).
std::string pixelUnitWarning(const PixelExtent& pixels, const CameraConfig& camera, const std::string& source);

/// The first and last stamp of a stream, for stampUnitWarnings().
struct StampExtent {
  std::uint64_t count = 0;
  double first = std::numeric_limits<double>::infinity(), last = -std::numeric_limits<double>::infinity();
  void add(double stamp) {
    ++count;
    first = stamp < first ? stamp : first;
    last = stamp > last ? stamp : last;
  }
};

/**
 * @brief The warnings the pod stream and the detections deserve when none of their stamps
 * falls within the INS's (empty: none, or they overlap): every detection is then
 * NO_POSE, and the spans usually say why — stamps in milliseconds, microseconds or
 * nanoseconds (either side; beside an INS on Unix seconds, stamps 1000 or a million
 * times smaller are the wrong ones), a whole number of hours apart (local time for UTC), GPS
 * seconds since 1980-01-06 for Unix time, or 18 s (GPS time for UTC).
 */
std::vector<std::string> stampUnitWarnings(const StampExtent& detections, const RecordedStreams& streams);

/// The stamps of the three streams and the names they are said by (files, topics).
struct StreamStamps {
  StampExtent ins, pod, detections;
  std::string ins_source, pod_source, detections_source;
};

/// stampUnitWarnings() on the streams' extents alone: the live Geolocator's, over the
/// stamps of one diagnostics period.
std::vector<std::string> stampUnitWarnings(const StreamStamps& stamps);

/// Every warning above that a recording deserves, in this order: its pose streams', its
/// detections' pixels' (for @p camera) and stamps' — what `process` and `calibrate
/// --from-flight` say of their inputs alike.
std::vector<std::string> recordingUnitWarnings(const RecordedStreams& streams, const PixelExtent& pixels,
                                               const StampExtent& detection_stamps, const CameraConfig& camera);

}  // namespace sea_target_geolocation
