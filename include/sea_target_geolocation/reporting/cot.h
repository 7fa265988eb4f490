/**
 * @file cot.h
 * @brief Cursor-on-Target 2.0 events for TAK (ATAK, WinTAK, TAK Server): one per
 * confirmed track, and one for the platform with its sensor's field of view
 * (docs/formats.md "Cursor-on-Target"). The one rule for `process` (tracks.cot.xml),
 * `convert --cot` and the live CotSender; each event is a whole XML document of its own.
 */
#pragma once

#include <map>
#include <optional>
#include <string>

#include "sea_target_geolocation/core/config.h"
#include "sea_target_geolocation/estimation/pose_timeline.h"
#include "sea_target_geolocation/estimation/target_tracker.h"

namespace sea_target_geolocation {

class TrackLog;

/// What ±1σ holds in one dimension, erf(1/√2): the probability of CoT's `ce` circle.
/// MITRE's CoT 2.0 event schema (Event-PUBLIC.xsd, 2003; public release 2005) says a
/// `ce`/`le` that is an error is "the one sigma point for a zero mean normal"
/// distribution; for a horizontal error we give the circle holding that probability of
/// the whole 2-D error (not the 39 % a circle of radius 1σ holds), and `le` = the
/// height's 1σ.
constexpr double kCotCircularProbability = 0.6826894921370859;

/// A track's event: uid `<platform_uid>.T<id>`, type cot.target_type, how `m-i`
/// (mensurated from imagery; `m-p`, predicted, when the state is more than a second past
/// its latest detection), time and start the state's stamp, stale its latest detection
/// + @p delete_after_s (when the tracker would drop it; at least a second after start),
/// point with ce (kCotCircularProbability) and le (@p height_sigma_m, the sea surface's 1σ),
/// detail: contact callsign, track course and speed (m/s) with their 1σ, a link to the
/// platform that produced it, remarks (detections, CEP95, drift, detector id).
std::string cotTrackEvent(const TrackState& state, const CotConfig& cot, double delete_after_s, double height_sigma_m);

/// The platform as TAK draws it: where it is, how well, where it moves, and its sensor.
struct PlatformView {
  double stamp = 0.0;
  GeodeticPoint position;  ///< ellipsoidal height
  double ce_m = 0.0, le_m = 0.0;
  std::optional<double> course_deg, speed_mps;  ///< over the ground, when known
  /// The sensor's boresight (the principal point's line of sight), clockwise from true
  /// north and above the horizontal; its fields of view across and along the image at
  /// the current focal length; the range to where the boresight meets the sea (or to the
  /// horizon when it looks above it).
  double sensor_azimuth_deg = 0.0, sensor_elevation_deg = 0.0;
  double sensor_fov_deg = 0.0, sensor_vfov_deg = 0.0, sensor_range_m = 0.0;
};

/// The view at a prepared pose (OK), or nothing.
std::optional<PlatformView> platformView(const Geolocator& locator, const PoseGeometry& pose, double stamp);
/// The view at image time @p t from a timeline (its platform and pod), or nothing
/// without a pose; course and speed from the INS over the second before.
std::optional<PlatformView> platformViewAt(const Geolocator& locator, const PoseTimeline& timeline, double t);

/// The platform's event: uid cot.platform_uid, type cot.platform_type, how `m-g`, stale
/// after @p stale_after_s; detail: contact, track (when known), sensor (azimuth,
/// elevation, fov, vfov, range, model).
std::string cotPlatformEvent(const PlatformView& view, const CotConfig& cot, double stale_after_s);

/// tracks.cot.xml: an `<events>` element holding each confirmed target's latest state.
std::string cotEventsDocument(const TrackLog& tracks, const CotConfig& cot, double height_sigma_m);

/// At most one event per uid every @p min_interval_s (of the stamps given): the rate
/// limit offline and live. Memory: one entry per uid seen.
class CotRateLimiter {
 public:
  explicit CotRateLimiter(double min_interval_s) : min_interval_s_(min_interval_s) {}
  /// Whether an event for @p uid at @p stamp may go (and, if so, remembers it).
  bool allow(const std::string& uid, double stamp);
  /// Forgets a uid (a track dropped), so that the map stays bounded.
  void forget(const std::string& uid) { last_.erase(uid); }

 private:
  double min_interval_s_;
  std::map<std::string, double> last_;
};

/// The uid of a track's events.
std::string cotTrackUid(const CotConfig& cot, std::int64_t target_id);

}  // namespace sea_target_geolocation
