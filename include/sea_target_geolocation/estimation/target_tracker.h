/**
 * @file target_tracker.h
 * @brief Where each target is now and where it drifts (docs/formats.md tracks,
 * docs/tracking.md): one constant-velocity Kalman filter per target on the target's
 * local tangent plane, fed with every located detection and its own covariance, for
 * `process` and the live Tracker alike. Detections find their tracks by where they are
 * (tracking.association `position`: all the detections of an image against all tracks
 * at once, the optimal assignment; our own track ids) or by the detector's ids
 * (`detector_id`).
 *
 * The errors of a detection are of two kinds. The pixel's (and, unless configured
 * otherwise, the pod's) change from frame to frame and average out; the INS's, the
 * installation's and the surface's are the same for every frame of a pass and every
 * target of a frame, and do not. The filter averages only the first kind (its
 * measurement noise is the detection's covariance less its correlated part), and the
 * position covariance it reports adds the correlated part of the latest detection
 * back (a bias the track cannot see, bounded by what the detections say it is).
 */
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <iterator>
#include <limits>
#include <utility>
#include <functional>
#include <map>
#include <optional>
#include <vector>

#include "sea_target_geolocation/core/config.h"
#include "sea_target_geolocation/core/streams.h"
#include "sea_target_geolocation/estimation/clutter_estimate.h"
#include "sea_target_geolocation/geometry/geodesy.h"

namespace sea_target_geolocation {

/// One located detection, as the tracker takes it.
struct TrackMeasurement {
  double stamp = 0.0;
  std::int64_t target_id = 0;             ///< the detector's id (kNoDetectorId: none)
  GeodeticPoint position;                 ///< geodetic height
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();             ///< east/north, m²
  Eigen::Matrix2d correlated_covariance = Eigen::Matrix2d::Zero();  ///< its part that does not average out
  /// The sea area the whole image covers at this detection's scale (its pixel's ground
  /// area × the image's pixels, Geolocation::image_area_m2); 0 when unknown. With
  /// tracking.clutter_per_image it gives the clutter density here.
  double image_area_m2 = 0.0;
};

/// A track at one time: where the target is, how it drifts, how well that is known.
struct TrackState {
  std::int64_t target_id = 0;     ///< the track's id (`position`: ours; `detector_id`: the detector's)
  std::int64_t detector_id = kNoDetectorId;  ///< the detector's id of its latest detection
  double stamp = 0.0;
  GeodeticPoint position;
  double vel_east_mps = 0.0, vel_north_mps = 0.0;
  /// Position covariance east/north, m², the correlated part included.
  Eigen::Matrix2d position_covariance = Eigen::Matrix2d::Zero();
  Eigen::Matrix2d velocity_covariance = Eigen::Matrix2d::Zero();  ///< (m/s)²
  double cep95_m = 0.0;
  std::uint64_t detections = 0;   ///< used since the track began
  std::uint64_t rejected = 0;     ///< outliers of the gate since the track began
  std::uint64_t restarts = 0;     ///< times the track started again after outliers in a row
  double first_fix = 0.0;         ///< time of the first detection of the current start
  double last_fix = 0.0;          ///< time of the latest detection used
  double speed() const;
  /// Direction of the drift, clockwise from north, [0, 360).
  double courseDeg() const;
  double sigmaEast() const;
  double sigmaNorth() const;
  double correlationEastNorth() const;
};

/**
 * @brief Puts what arrives a little out of time order back in order, for the tracks
 * offline and live alike (the one rule): an item waits until one @p window_s newer has
 * arrived (or flush()), then the waiting ones go out oldest first, equal stamps in
 * arrival order. An item older than one already given out goes out at once (the
 * tracker counts it late). Memory: the items of one window.
 */
template <typename T>
class TimeOrderWindow {
 public:
  explicit TimeOrderWindow(double window_s) : window_s_(window_s) {}
  template <typename Release>
  void add(double stamp, T item, Release&& release) {
    if (stamp < released_) {
      release(std::move(item));
      return;
    }
    // Nearly always the newest: appended; otherwise placed after its equals.
    auto at = waiting_.end();
    while (at != waiting_.begin() && std::prev(at)->first > stamp) --at;
    waiting_.emplace(at, stamp, std::move(item));
    const double until = waiting_.back().first - window_s_;
    while (!waiting_.empty() && waiting_.front().first <= until) pop(release);
  }
  template <typename Release>
  void flush(Release&& release) {
    while (!waiting_.empty()) pop(release);
  }
  std::size_t size() const { return waiting_.size(); }

 private:
  template <typename Release>
  void pop(Release& release) {
    released_ = waiting_.front().first;
    T item = std::move(waiting_.front().second);
    waiting_.pop_front();
    release(std::move(item));
  }
  double window_s_;
  double released_ = -std::numeric_limits<double>::infinity();
  std::deque<std::pair<double, T>> waiting_;
};

/// What the tracker did with one measurement. Capped: beyond
/// tracking.max_detections_per_image in its image; NoId: `detector_id` association and
/// the detection has no id; Vague: `position`, its own σ past tracking.max_sigma_m (all
/// three located, not tracked).
enum class TrackUpdate { Started, Updated, Outlier, Restarted, Late, Capped, NoId, Vague };

/// What one detection of an image did (TargetTracker::addImage).
struct FedTrack {
  TrackUpdate update = TrackUpdate::Late;
  /// The track it fed: its id when the track is confirmed (after this detection), else
  /// its key until then (`position`: negative, never an id); 0 when it fed none.
  std::int64_t track = 0;
  bool confirmed = false;           ///< the track is confirmed after this detection
  bool was_confirmed = false;       ///< ... and was before it
  std::optional<TrackState> row;    ///< updateRow() after this detection
  /// When it updated a track: its innovation whitened by the innovation covariance
  /// (L⁻¹ν, S = LLᵀ; its squared norm is the NIS, χ²₂ when the σ hold), for the
  /// calibration's health check (calibration_health.h).
  std::optional<Eigen::Vector2d> whitened_innovation;
};

/// Counts of what association did (`position`), for the report and diagnostics.
struct AssociationCounts {
  std::uint64_t images = 0;
  std::uint64_t assigned = 0;        ///< detections that fed a track that existed before their image
  std::uint64_t seeded = 0;          ///< detections that began a tentative track
  std::uint64_t outliers = 0;        ///< unassigned detections just outside a confirmed track's gate
  std::uint64_t capped = 0;          ///< detections beyond max_detections_per_image (not tracked)
  std::uint64_t capped_images = 0;
  std::uint64_t no_id = 0;           ///< `detector_id`: detections without an id (not tracked)
  std::uint64_t vague_dropped = 0;   ///< confirmed tracks dropped when their σ passed max_sigma_m
  /// Detections whose own σ (not common to their image) passed max_sigma_m, not tracked:
  /// near the horizon, where a pixel spans kilometres, a Gaussian no longer describes
  /// where the detection is.
  std::uint64_t vague_detections = 0;
  /// Images with a detection inside the gates of several tracks once the displacement
  /// common to the image is taken out (where a soft assignment, JPDA, would differ).
  std::uint64_t ambiguous_images = 0;
  /// Detections whose second likeliest hypothesis (another track, or none) would weigh
  /// 1 % or more of the first in a soft assignment: how much JPDA could differ from GNN.
  std::uint64_t close_calls = 0;
  std::uint64_t merged = 0;          ///< tracks merged into another of the same target
  std::uint64_t merged_confirmed = 0;  ///< ... of them confirmed (the crew saw two ids for one target)
  /// Images associated assuming more false alarms than tracking.clutter_per_image says,
  /// because the detections showed more (clutter_estimate.h), and the most assumed.
  std::uint64_t clutter_raised_images = 0;
  double clutter_assumed_max = 0.0;
};

class TargetTracker {
 public:
  explicit TargetTracker(const TrackingConfig& config);
  /**
   * @brief Takes one detection. Measurements come in time order; one older than its
   * track's latest by more than a millisecond is Late (counted, not used). When its
   * track has been silent for delete_after_s it is dropped and the detection begins a
   * new one.
   */
  TrackUpdate add(const TrackMeasurement& m);
  /**
   * @brief Takes all the detections of one image (one stamp) at once, by the configured
   * association (docs/tracking.md): `detector_id` is add() for each in turn; `position`
   * assigns them to the tracks together. Returns, per detection in order, what it did.
   * Call advanceTo(stamp) first.
   */
  std::vector<FedTrack> addImage(const std::vector<TrackMeasurement>& image);
  /// Called with (key, id) when a `position` track is confirmed and gets its id.
  std::function<void(std::int64_t, std::int64_t)> on_confirmed;
  /// Called with (from, into) when a `position` track is found to be another's target and
  /// merged into it (each as FedTrack::track names it: its id, or its key if tentative).
  std::function<void(std::int64_t, std::int64_t)> on_merged;
  const AssociationCounts& associationCounts() const { return counts_; }
  /// `position`: the false alarms per image association assumes now (clutter_estimate.h).
  double clutterPerImage() const { return clutter_.perImage(); }
  /**
   * @brief Calls @p row for every output time up to and including @p stamp that has
   * not been given yet, with each live track predicted to it (output_interval_s
   * apart, on multiples of it; with 0, a row for each track at each detection, given
   * by add()). Drops tracks silent for delete_after_s. Call before add(m) with
   * m.stamp, and once at the end with the last stamp.
   */
  void advanceTo(double stamp, const std::function<void(const TrackState&)>& row);
  /// The row of the (confirmed) track the last add() updated, started or restarted
  /// (nothing after an outlier or a late detection).
  std::optional<TrackState> lastUpdated() const;
  /// The one rule of which rows an update writes, offline and live: with
  /// output_interval_s 0 a row per update (lastUpdated()); otherwise none (advanceTo()
  /// gives the rows at the interval).
  std::optional<TrackState> updateRow() const {
    return config_.output_interval_s > 0.0 ? std::nullopt : lastUpdated();
  }
  /// Every live track predicted to @p stamp (not before its latest detection).
  std::vector<TrackState> tracksAt(double stamp) const;
  /// Each live confirmed track at its latest detection.
  std::vector<TrackState> latest() const;
  /// Called with the last state of each confirmed track dropped after its silence.
  std::function<void(const TrackState&)> on_dropped;
  /// Called with the target id (`position`: the key) of each track dropped before it was confirmed.
  std::function<void(std::int64_t)> on_unconfirmed;
  std::uint64_t late() const { return late_; }
  std::size_t size() const { return tracks_.size(); }  ///< live tracks, tentative ones included
  /// Tracks dropped before they were confirmed (and those still tentative), and the
  /// detections they held.
  std::uint64_t unconfirmedTracks() const;
  std::uint64_t unconfirmedDetections() const;
  /// Whether the track of @p target_id is confirmed (false when there is none).
  bool confirmed(std::int64_t target_id) const;
  /// Whether the last add()'s target had a confirmed track before it, and has one after.
  bool lastWasConfirmed() const { return last_was_confirmed_; }
  bool lastConfirmed() const { return last_confirmed_; }
  const TrackingConfig& config() const { return config_; }

  /// A measurement older than its track's state by more than this is late.
  static constexpr double kLateTolerance_s = 1e-3;
  /// The part of a detection's covariance the filter averages: the whole less its
  /// correlated part, floored at (1 cm)² per axis so that a configuration calling every
  /// error correlated still gives the filter a noise.
  static Eigen::Matrix2d independentCovariance(const TrackMeasurement& m);

 private:
  /// One target's filter: state (east, north, v_east, v_north) on the tangent plane at
  /// its first detection.
  struct Track {
    explicit Track(const GeodeticPoint& at) : origin(at) {}
    std::int64_t id = 0;           ///< its id once confirmed (`detector_id`: from the start)
    bool ours = false;             ///< `position`: its id is ours, given at confirmation
    /// `position`: the log-likelihood ratio, target against clutter, of its detections
    /// after the first (and its misses) while tentative (docs/tracking.md, "Track life").
    double score = 0.0;
    std::int64_t detector_id = kNoDetectorId;
    GeodeticPoint origin;
    /// The tangent plane at origin, made when first used and kept (GeographicLib's is not
    /// cheap to make, and most tentative tracks of a cluttered image never need it).
    const TangentPlane& plane() const {
      if (!plane_) plane_.emplace(origin);
      return *plane_;
    }
    Eigen::Vector4d x = Eigen::Vector4d::Zero();
    Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
    double stamp = 0.0;        ///< time of x
    double up_m = 0.0;         ///< the latest detection's height on the plane
    Eigen::Matrix2d correlated = Eigen::Matrix2d::Zero();  ///< of the latest detection
    Eigen::Vector2d whitened = Eigen::Vector2d::Zero();    ///< the latest update's innovation, whitened
    std::uint64_t detections = 0, rejected = 0, restarts = 0;
    int outliers_in_row = 0;
    double first_fix = 0.0;
    bool confirmed = false;
    std::uint64_t first_image = 0;
    std::vector<std::uint64_t> hits;  ///< images of its latest confirm_hits detections, oldest first
    Eigen::Vector3d origin_ecef = Eigen::Vector3d::Zero();        ///< `position`: the plane in ECEF
    Eigen::Matrix3d enu_from_ecef = Eigen::Matrix3d::Identity();

   private:
    mutable std::optional<TangentPlane> plane_;
  };
  /// The detections of one image against the tracks, in `position` association.
  struct ImagePairs;
  /// The track's state and covariance predicted to @p stamp (not before its own time).
  std::pair<Eigen::Vector4d, Eigen::Matrix4d> predicted(const Track& track, double stamp) const;
  TrackState stateOf(const Track& track, double stamp) const;
  /// Every live track at @p stamp, or at its latest detection.
  std::vector<TrackState> states(std::optional<double> stamp) const;
  void start(Track& track, const TrackMeasurement& m, const Eigen::Vector2d& en, double up);
  void dropSilent(double stamp);
  std::map<std::int64_t, Track>::iterator drop(std::map<std::int64_t, Track>::iterator it);
  /// Counts @p stamp's image; on a new one, drops the tentative tracks it ends.
  void nextImage(double stamp);
  /// A detection used by @p track: confirms it once confirm_hits fall in confirm_window images.
  void hit(Track& track, std::int64_t key);
  /// add() for an existing track: late, an outlier, a restart or an update.
  TrackUpdate updateTrack(Track& t, const TrackMeasurement& m);
  /// The Kalman update of @p t from its prediction (x, P) with @p innovation of noise @p R.
  void applyUpdate(Track& t, const Eigen::Vector4d& x, const Eigen::Matrix4d& P, const Eigen::Vector2d& innovation,
                   const Eigen::Matrix2d& R, const TrackMeasurement& m, double up);
  /// addImage() in `position` association (target_tracker_association.cpp).
  void associate(const std::vector<TrackMeasurement>& image, std::vector<FedTrack>& fed);
  /// The first @p image_count detections of @p image (less the vague ones) against every
  /// track: innovations, the gate and the first costs, the cost of leaving each unassigned
  /// (docs/tracking.md, "Cost").
  void pairsOf(const std::vector<TrackMeasurement>& image, std::size_t image_count, double stamp, ImagePairs& pairs);
  /// The image's first @p n detections, less the vague ones, in our order, with their ECEF
  /// and the noise not common to the image.
  void takeDetections(const std::vector<TrackMeasurement>& image, std::size_t n, ImagePairs& pairs) const;
  /// Every track predicted to @p stamp (and those grown vague dropped).
  void predictTracks(double stamp, ImagePairs& pairs);
  /// Merging: @p keep takes the state of @p fed (at @p fed_ecef), on its own plane.
  void takeState(Track& keep, const Track& fed, const Eigen::Vector3d& fed_ecef) const;
  /// The detection–track pairs that are each other's cheapest (for the common displacement).
  std::vector<int> mutualNearest(const ImagePairs& pairs) const;
  /// Every detection and track of the image on one plane, for the quick look at far pairs.
  void commonPlane(ImagePairs& pairs) const;
  /// The costs again with the displacement common to the image taken out.
  void secondCosts(ImagePairs& pairs, const std::vector<int>& first) const;
  /// The confirmed track whose gate, widened kNoSeedGates times, holds unassigned detection @p i.
  std::optional<std::size_t> nearConfirmed(const ImagePairs& pairs, std::size_t i) const;
  /// Updates the assigned tracks and seeds a track at each unassigned detection.
  void applyAssignment(ImagePairs& pairs, const std::vector<int>& to, std::vector<FedTrack>& fed);
  /// A new tentative track at @p m (`position`); returns its key.
  std::int64_t seed(const TrackMeasurement& m);
  /// After an image: a track that took no detection and one that did, inside each other's
  /// gate, are one target; the confirmed (else the older) keeps its id and takes the fed
  /// one's state. The detections of the image that fed (or were the outliers of) the track
  /// merged away are then the keeper's, in @p fed.
  void mergeDuplicates(ImagePairs& pairs, std::vector<FedTrack>& fed);
  /// The entries of @p fed that name track @p from (as FedTrack::track does) now name
  /// @p keeper (key @p key).
  void refeed(std::vector<FedTrack>& fed, std::int64_t from, std::int64_t key, const Track& keeper) const;
  /// Whether any fed and silent track of the image are close enough to be looked at for a
  /// merge (and, if so, every track on the common plane).
  bool mayMerge(ImagePairs& pairs) const;
  /// Whether a position covariance's largest 1σ passed max_sigma_m.
  bool vague(const Eigen::Matrix2d& position) const;
  bool vague(const Eigen::Matrix4d& P) const { return vague(Eigen::Matrix2d(P.topLeftCorner<2, 2>())); }
  /// What the caller gets back for a detection that fed @p track (key @p key), into @p f.
  void setFed(FedTrack& f, TrackUpdate update, std::int64_t key, const Track& track, bool was_confirmed) const;

  TrackingConfig config_;
  double gate_;  ///< χ²₂ quantile of gate_probability
  std::map<std::int64_t, Track> tracks_;
  std::uint64_t image_ = 0;  ///< images seen (distinct stamps, in time order)
  double image_stamp_ = -std::numeric_limits<double>::infinity();
  std::uint64_t unconfirmed_tracks_ = 0, unconfirmed_detections_ = 0;
  std::optional<double> next_output_;
  std::optional<std::int64_t> last_updated_;  ///< the track the last add() used
  bool last_was_confirmed_ = false, last_confirmed_ = false;
  std::uint64_t late_ = 0;
  /// `position`: the keys of new tracks, increasing from far below any detector's id, so
  /// that the tracks stay in the order they began.
  std::int64_t next_key_ = std::numeric_limits<std::int64_t>::min() / 2;
  std::int64_t next_id_ = 1;    ///< `position`: ids in order of confirmation
  AssociationCounts counts_;
  ClutterEstimate clutter_;  ///< `position`: the false alarms per image to assume
};

}  // namespace sea_target_geolocation
