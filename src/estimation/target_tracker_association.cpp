// TargetTracker::addImage: the detections of one image to the tracks (docs/tracking.md).
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <tuple>

#include "sea_target_geolocation/estimation/assignment.h"
#include "sea_target_geolocation/estimation/target_tracker.h"
#include "sea_target_geolocation/geometry/geodesy.h"

namespace sea_target_geolocation {

namespace {

constexpr double kLateTolerance_s = 1e-3;       // as target_tracker.cpp
constexpr double kMinIndependentVariance_m2 = 1e-4;
constexpr double kTwoPi = 6.283185307179586;
// The probability that a target in view is detected in an image, for the cost of a track
// that misses (docs/tracking.md, "Cost").
constexpr double kDetectionProbability = 0.9;
// New targets expected per image, beside the clutter: a detection is never free to leave.
constexpr double kNewTargetsPerImage = 0.01;
// A tentative track is less likely a target than a confirmed one (half as likely): what
// taking a detection costs it more, so that a false alarm's track does not steal a
// target's detections.
const double kTentativeCost = 2.0 * std::log(2.0);
// An unassigned detection this close to a confirmed track (its Mahalanobis distance² at
// most this many times the gate's: 5.3σ at the default gate) is the track's outlier, not a
// new target: two targets closer than that cannot be told apart by their detections.
constexpr double kNoSeedGates = 2.0;
// The image's area on the sea when the caller does not know it (1 km²).
constexpr double kUnknownImageArea_m2 = 1e6;

/// What a track that takes a detection gains against one that misses, −2 ln(P_D / (1 − P_D)).
double missGain() { return 2.0 * std::log(kDetectionProbability / (1.0 - kDetectionProbability)); }

/// ln det(2π S) of a 2 × 2 covariance.
double logNormaliser(const Eigen::Matrix2d& S) { return std::log(kTwoPi * kTwoPi * S.determinant()); }

}  // namespace

struct TargetTracker::ImagePairs {
  /// One detection: where it is, and its noise that is not common to the image.
  struct Detection {
    const TrackMeasurement* m = nullptr;
    std::size_t input = 0;  ///< its index in the image as given
    Eigen::Vector3d ecef;
    Eigen::Matrix2d R;  ///< covariance less its correlated part (floored)
  };
  std::vector<Detection> dets;
  std::vector<Track*> tracks;
  std::vector<std::int64_t> keys;
  std::vector<std::pair<Eigen::Vector4d, Eigen::Matrix4d>> predicted;  ///< each track at the image
  std::vector<Eigen::Vector3d> enu;  ///< detection i on track j's plane, at i · tracks + j
  Eigen::MatrixXd cost;              ///< detections × tracks; +∞ outside the gate
  Eigen::MatrixXd d2;                ///< the pairs' Mahalanobis distances², common errors included
  Eigen::VectorXd unassigned;
  bool ambiguous = false;            ///< a detection in the gate of several tracks

  const Eigen::Vector3d& at(std::size_t i, std::size_t j) const { return enu[i * tracks.size() + j]; }
  Eigen::Vector2d innovation(std::size_t i, std::size_t j) const { return at(i, j).head<2>() - predicted[j].first.head<2>(); }
  /// The averaged part of the pair's innovation covariance.
  Eigen::Matrix2d independent(std::size_t i, std::size_t j) const {
    return predicted[j].second.topLeftCorner<2, 2>() + dets[i].R;
  }
};

std::vector<FedTrack> TargetTracker::addImage(const std::vector<TrackMeasurement>& image) {
  std::vector<FedTrack> fed(image.size());
  if (image.empty()) return fed;
  if (config_.association == Association::Position) {
    associate(image, fed);
    return fed;
  }
  for (std::size_t i = 0; i < image.size(); ++i) {
    const TrackMeasurement& m = image[i];
    if (m.target_id == kNoDetectorId) {
      fed[i].update = TrackUpdate::NoId;
      ++counts_.no_id;
      continue;
    }
    fed[i].update = add(m);
    fed[i].track = fed[i].update == TrackUpdate::Late ? 0 : m.target_id;
    fed[i].was_confirmed = last_was_confirmed_;
    fed[i].confirmed = last_confirmed_;
    fed[i].row = updateRow();
  }
  return fed;
}

FedTrack TargetTracker::fedOf(TrackUpdate update, std::int64_t key, const Track& t, bool was_confirmed) const {
  FedTrack f;
  f.update = update;
  f.track = t.confirmed ? t.id : key;
  f.confirmed = t.confirmed;
  f.was_confirmed = was_confirmed;
  if (t.confirmed && config_.output_interval_s <= 0.0) f.row = stateOf(t, t.stamp);
  return f;
}

std::int64_t TargetTracker::seed(const TrackMeasurement& m) {
  const std::int64_t key = next_key_++;
  Track& t = tracks_[key];
  t.ours = true;
  t.origin = m.position;
  t.plane = TangentPlane(m.position);
  const Eigen::Matrix3d ecef_from_enu = ecefFromEnu(m.position.lat_deg, m.position.lon_deg, m.position.height_m, t.origin_ecef);
  t.enu_from_ecef = ecef_from_enu.transpose();
  start(t, m, Eigen::Vector2d::Zero(), 0.0);
  t.first_image = image_;
  hit(t, key);
  return key;
}

void TargetTracker::dropVague(double stamp) {
  const double limit = config_.max_sigma_m * config_.max_sigma_m;
  for (auto it = tracks_.begin(); it != tracks_.end();) {
    const Eigen::Matrix2d P = predicted(it->second, stamp).second.topLeftCorner<2, 2>();
    const double half = 0.5 * P.trace();
    const double largest = half + std::sqrt(std::max(0.0, half * half - P.determinant()));
    if (largest > limit) {
      counts_.vague_dropped += it->second.confirmed;
      it = drop(it);
    } else {
      ++it;
    }
  }
}

TargetTracker::ImagePairs TargetTracker::pairsOf(const std::vector<TrackMeasurement>& image, std::size_t n,
                                                 double stamp) {
  ImagePairs p;
  // In an order of their own (west to east, south to north), not the detector's: the
  // tracks and their ids do not depend on the order an image lists its detections in.
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&image](std::size_t a, std::size_t b) {
    const GeodeticPoint &pa = image[a].position, &pb = image[b].position;
    return std::tie(pa.lon_deg, pa.lat_deg, a) < std::tie(pb.lon_deg, pb.lat_deg, b);
  });
  p.dets.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const TrackMeasurement& m = image[order[i]];
    p.dets[i].m = &m;
    p.dets[i].input = order[i];
    ecefFromGeodetic(m.position.lat_deg, m.position.lon_deg, m.position.height_m, p.dets[i].ecef);
    p.dets[i].R = m.covariance - m.correlated_covariance;
    p.dets[i].R.diagonal() = p.dets[i].R.diagonal().cwiseMax(kMinIndependentVariance_m2);
  }
  for (auto& [key, t] : tracks_) {
    p.tracks.push_back(&t);
    p.keys.push_back(key);
    p.predicted.push_back(predicted(t, stamp));
  }
  const std::size_t m = p.tracks.size();
  p.enu.resize(n * m);
  p.cost.resize(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(m));
  p.d2.resize(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(m));
  p.unassigned.resize(static_cast<Eigen::Index>(n));
  const double miss_gain = missGain();
  for (std::size_t i = 0; i < n; ++i) {
    const TrackMeasurement& d = *p.dets[i].m;
    const double area = d.image_area_m2 > 0.0 ? d.image_area_m2 : kUnknownImageArea_m2;
    p.unassigned(i) = -2.0 * std::log((config_.clutter_per_image + kNewTargetsPerImage) / area);
    for (std::size_t j = 0; j < m; ++j) {
      const Track& t = *p.tracks[j];
      p.enu[i * m + j] = t.enu_from_ecef * (p.dets[i].ecef - t.origin_ecef);
      const Eigen::Vector2d nu = p.innovation(i, j);
      // The gate and the first assignment allow for the errors common to the image.
      const Eigen::Matrix2d G = p.independent(i, j) + d.correlated_covariance + t.correlated;
      const double d2 = p.d2(i, j) = nu.dot(G.ldlt().solve(nu));
      p.cost(i, j) = d2 <= gate_ && t.stamp <= stamp + kLateTolerance_s
                         ? d2 + logNormaliser(G) - miss_gain + (t.confirmed ? 0.0 : kTentativeCost)
                         : std::numeric_limits<double>::infinity();
    }
  }
  return p;
}

void TargetTracker::secondCosts(ImagePairs& p, const std::vector<int>& first) const {
  // The displacement common to the image (INS attitude, installation, surface): estimated
  // from the pairs of the first assignment, its prior the correlated covariance.
  Eigen::Matrix2d info = Eigen::Matrix2d::Zero(), common = Eigen::Matrix2d::Zero();
  Eigen::Vector2d weighted = Eigen::Vector2d::Zero();
  int pairs = 0;
  for (std::size_t i = 0; i < first.size(); ++i) {
    if (first[i] == kUnassigned) continue;
    const std::size_t j = static_cast<std::size_t>(first[i]);
    const Eigen::Matrix2d W = p.independent(i, j).inverse();
    info += W;
    weighted += W * p.innovation(i, j);
    common += p.dets[i].m->correlated_covariance + p.tracks[j]->correlated;
    ++pairs;
  }
  Eigen::Vector2d shift = Eigen::Vector2d::Zero();
  Eigen::Matrix2d shift_cov = Eigen::Matrix2d::Zero();
  if (pairs > 0) {
    common /= pairs;
    common.diagonal() = common.diagonal().cwiseMax(kMinIndependentVariance_m2);
    shift_cov = (common.inverse() + info).inverse();
    shift = shift_cov * weighted;
  }
  const double miss_gain = missGain();
  for (std::size_t i = 0; i < p.dets.size(); ++i) {
    int in_gate = 0;
    for (std::size_t j = 0; j < p.tracks.size(); ++j) {
      if (!std::isfinite(p.cost(i, j))) continue;
      ++in_gate;
      const Eigen::Vector2d nu = p.innovation(i, j) - shift;
      const Eigen::Matrix2d S = p.independent(i, j) + shift_cov;
      p.cost(i, j) = nu.dot(S.ldlt().solve(nu)) + logNormaliser(S) - miss_gain +
                     (p.tracks[j]->confirmed ? 0.0 : kTentativeCost);
    }
    p.ambiguous = p.ambiguous || in_gate > 1;
  }
}

std::optional<std::size_t> TargetTracker::nearConfirmed(const ImagePairs& p, std::size_t i) const {
  std::optional<std::size_t> nearest;
  for (std::size_t j = 0; j < p.tracks.size(); ++j) {
    if (!p.tracks[j]->confirmed || !(p.d2(i, j) <= kNoSeedGates * gate_)) continue;
    if (!nearest || p.d2(i, j) < p.d2(i, *nearest)) nearest = j;
  }
  return nearest;
}

void TargetTracker::applyAssignment(ImagePairs& p, const std::vector<int>& to, std::vector<FedTrack>& fed) {
  std::vector<char> fed_tracks(p.tracks.size(), 0);
  for (std::size_t i = 0; i < p.dets.size(); ++i) {
    const TrackMeasurement& d = *p.dets[i].m;
    if (to[i] == kUnassigned) {
      if (const auto near = nearConfirmed(p, i)) {
        // Just outside a confirmed track's gate: its target's tail, not a new target.
        ++p.tracks[*near]->rejected;
        FedTrack& f = fed[p.dets[i].input];
        f.update = TrackUpdate::Outlier;
        f.track = p.tracks[*near]->id;
        f.confirmed = f.was_confirmed = true;
        ++counts_.outliers;
        continue;
      }
      const std::int64_t key = seed(d);
      fed[p.dets[i].input] = fedOf(TrackUpdate::Started, key, tracks_.at(key), false);
      ++counts_.seeded;
      continue;
    }
    const std::size_t j = static_cast<std::size_t>(to[i]);
    Track& t = *p.tracks[j];
    const bool was_confirmed = t.confirmed;
    fed_tracks[j] = 1;
    if (!t.confirmed) {
      // This detection's evidence for a target against clutter (docs/tracking.md).
      const double cost = p.cost(i, j) - kTentativeCost + missGain();
      t.score += 0.5 * (p.unassigned(i) - cost) + std::log(kDetectionProbability);
    }
    applyUpdate(t, p.predicted[j].first, p.predicted[j].second, p.innovation(i, j), p.dets[i].R, d, p.at(i, j).z());
    hit(t, p.keys[j]);
    fed[p.dets[i].input] = fedOf(TrackUpdate::Updated, p.keys[j], t, was_confirmed);
    ++counts_.assigned;
  }
  for (std::size_t j = 0; j < p.tracks.size(); ++j) {
    if (!fed_tracks[j] && !p.tracks[j]->confirmed) p.tracks[j]->score += std::log(1.0 - kDetectionProbability);
  }
}

void TargetTracker::associate(const std::vector<TrackMeasurement>& image, std::vector<FedTrack>& fed) {
  const double stamp = image.front().stamp;
  if (stamp < image_stamp_ - kLateTolerance_s) {  // older than an image already tracked
    for (FedTrack& f : fed) f.update = TrackUpdate::Late;
    late_ += image.size();
    return;
  }
  ++counts_.images;
  nextImage(stamp);
  dropSilent(stamp);
  dropVague(stamp);
  const std::size_t n = std::min(image.size(), static_cast<std::size_t>(config_.max_detections_per_image));
  if (image.size() > n) {
    ++counts_.capped_images;
    counts_.capped += image.size() - n;
    for (std::size_t i = n; i < image.size(); ++i) fed[i].update = TrackUpdate::Capped;
  }
  ImagePairs pairs = pairsOf(image, n, stamp);
  const std::vector<int> first = assignMinCost(pairs.cost, pairs.unassigned);
  secondCosts(pairs, first);
  counts_.ambiguous_images += pairs.ambiguous;
  applyAssignment(pairs, assignMinCost(pairs.cost, pairs.unassigned), fed);
  mergeDuplicates(stamp);
}

void TargetTracker::mergeDuplicates(double stamp) {
  struct Where {
    std::int64_t key;
    Track* track;
    Eigen::Vector3d ecef;
    Eigen::Matrix2d P;
    bool updated;
  };
  std::vector<Where> all;
  bool any_silent = false;
  for (auto& [key, t] : tracks_) {
    const auto [x, P] = predicted(t, stamp);
    const Eigen::Vector3d enu(x(0), x(1), t.up_m);
    all.push_back({key, &t, t.origin_ecef + t.enu_from_ecef.transpose() * enu, P.topLeftCorner<2, 2>(),
                   std::abs(t.stamp - stamp) <= kLateTolerance_s});
    any_silent = any_silent || !all.back().updated;
  }
  if (!any_silent) return;
  std::vector<std::int64_t> gone;
  for (std::size_t a = 0; a < all.size(); ++a) {
    for (std::size_t b = a + 1; b < all.size(); ++b) {
      Where &older = all[a], &newer = all[b];  // (keys increase with age)
      if (older.updated == newer.updated || !older.track || !newer.track) continue;
      const Eigen::Vector2d d = (older.track->enu_from_ecef * (newer.ecef - older.ecef)).head<2>();
      if (d.dot((older.P + newer.P).ldlt().solve(d)) > gate_) continue;
      // One target: the confirmed (else the older) keeps its id.
      Where& keep = newer.track->confirmed && !older.track->confirmed ? newer : older;
      Where& lose = &keep == &older ? newer : older;
      Track& k = *keep.track;
      const Track& l = *lose.track;
      const std::int64_t from = l.confirmed ? l.id : lose.key;
      if (lose.updated) {
        // The survivor takes the latest state (on its own plane) of the one that was fed.
        const auto [x, P] = predicted(l, stamp);
        Eigen::Vector3d here = k.enu_from_ecef * (lose.ecef - k.origin_ecef);
        k.x << here.head<2>(), x.tail<2>();
        k.P = P;
        k.stamp = l.stamp;
        k.up_m = here.z();
        k.correlated = l.correlated;
        k.detector_id = l.detector_id;
        keep.updated = true;
      }
      k.detections += l.detections;
      ++counts_.merged;
      counts_.merged_confirmed += l.confirmed;
      gone.push_back(lose.key);
      lose.track = nullptr;
      if (on_merged) on_merged(from, k.confirmed ? k.id : keep.key);
    }
  }
  for (std::int64_t key : gone) tracks_.erase(key);
}

}  // namespace sea_target_geolocation
