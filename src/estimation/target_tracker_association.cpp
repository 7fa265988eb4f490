// TargetTracker::addImage: the detections of one image to the tracks (docs/tracking.md).
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <tuple>

#include "sea_target_geolocation/estimation/assignment.h"
#include "sea_target_geolocation/estimation/target_tracker.h"
#include "sea_target_geolocation/geometry/geodesy.h"

namespace sea_target_geolocation {

namespace {

// The floor of the common displacement's prior covariance, per axis: (1 cm)².
constexpr double kMinCommonVariance_m2 = 1e-4;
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
// An unassigned detection this close to a confirmed track (its Mahalanobis distance², the
// image's common displacement out, at most this many times the gate's: 5.3σ at the
// default gate) is the track's outlier, not a new target: two targets closer than that
// cannot be told apart by their detections.
constexpr double kNoSeedGates = 2.0;
// How much wider than the gate a pair may look on the image's common plane and still be
// looked at on its track's own (ImagePairs::det_at).
constexpr double kFarMargin = 1.05;
// A second hypothesis within this much cost (−2 ln of a likelihood ratio) of the first
// would weigh 1 % or more in a soft assignment: 2 ln 100.
const double kSoftWeight = 2.0 * std::log(100.0);
// The image's area on the sea when the caller does not know it (1 km²).
constexpr double kUnknownImageArea_m2 = 1e6;

/// A constant-velocity state and covariance @p dt later, written out (F P Fᵀ with F = [I dt·I;
/// 0 I] in place, plus the white-acceleration noise of spectral density @p q per axis): the
/// prediction of target_tracker.cpp without its 4 × 4 products, for the many pairs of an image.
std::pair<Eigen::Vector4d, Eigen::Matrix4d> predictConstantVelocity(const Eigen::Vector4d& x, const Eigen::Matrix4d& P,
                                                                     double dt, double q) {
  std::pair<Eigen::Vector4d, Eigen::Matrix4d> out{x, P};
  if (!(dt > 0.0)) return out;
  Eigen::Vector4d& y = out.first;
  Eigen::Matrix4d& Q = out.second;
  y.head<2>() += dt * x.tail<2>();
  Q.topRows<2>() += dt * Q.bottomRows<2>();
  Q.leftCols<2>() += dt * Q.rightCols<2>();
  const double dt2 = dt * dt;
  for (int a = 0; a < 2; ++a) {
    Q(a, a) += q * dt2 * dt / 3.0;
    Q(a, a + 2) += q * dt2 / 2.0;
    Q(a + 2, a) += q * dt2 / 2.0;
    Q(a + 2, a + 2) += q * dt;
  }
  return out;
}

/// What a track that takes a detection gains against one that misses, −2 ln(P_D / (1 − P_D)).
double missGain() { return 2.0 * std::log(kDetectionProbability / (1.0 - kDetectionProbability)); }

/// ln det(2π S) of a 2 × 2 covariance, from its determinant.
double logNormaliser(double det) { return std::log(kTwoPi * kTwoPi * det); }

/// νᵀ S⁻¹ ν of a 2 × 2 covariance S (symmetric, positive definite) with its determinant.
double mahalanobis2(const Eigen::Matrix2d& S, const Eigen::Vector2d& nu, double& det) {
  det = S(0, 0) * S(1, 1) - S(0, 1) * S(0, 1);
  return (S(1, 1) * nu.x() * nu.x() - 2.0 * S(0, 1) * nu.x() * nu.y() + S(0, 0) * nu.y() * nu.y()) / det;
}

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
  // (cost, d2 and unassigned hold at least detections × tracks: kept from image to image,
  // the blocks of this image's size are the problem's)
  Eigen::MatrixXd cost;              ///< detections × tracks; +∞ outside the gate
  Eigen::MatrixXd d2;                ///< the pairs' Mahalanobis distances², common errors included
  Eigen::VectorXd unassigned;
  std::vector<std::size_t> order;    ///< the detections in our order (their input indices)
  std::vector<std::size_t> vague;    ///< the input indices of those too vague to track
  std::vector<Eigen::Matrix2d> own;  ///< by input index: the noise not common to the image
  /// East/north on one plane for the whole image (the first track's) and the trace of the
  /// covariance each brings to a pair's gate: far pairs are known far without their plane.
  std::vector<Eigen::Vector2d> det_at, track_at;
  std::vector<double> det_trace, track_trace;
  bool ambiguous = false;            ///< a detection in the gate of several tracks
  std::vector<char> fed;             ///< per track: it took a detection of this image
  std::vector<std::size_t> fed_ones, silent_ones;  ///< mergeDuplicates(): the tracks fed, and silent ones worth a look
  std::uint64_t close_calls = 0;     ///< detections whose second hypothesis weighs ≥ 1 % of the first
  CandidatePairs finite;  ///< the pairs in the gate, detection-major (the rest stay +∞)
  /// The image's common displacement as the first assignment's pairs measure it, and its
  /// covariance (secondCosts()); `lone`: the detection of the only such pair, if one.
  Eigen::Vector2d shift = Eigen::Vector2d::Zero();
  Eigen::Matrix2d shift_cov = Eigen::Matrix2d::Zero();
  int measured_by = 0;  ///< pairs that measured it
  std::size_t lone = 0;

  void reserve(std::size_t n, std::size_t m) {
    const auto rows = static_cast<Eigen::Index>(n), cols = static_cast<Eigen::Index>(m);
    if (cost.rows() < rows || cost.cols() < cols) {
      cost.resize(std::max(rows, cost.rows()), std::max(cols, cost.cols()));
      d2.resize(cost.rows(), cost.cols());
    }
    if (unassigned.size() < rows) unassigned.resize(rows);
  }
  Eigen::Ref<const Eigen::MatrixXd> costs() const {
    return cost.topLeftCorner(static_cast<Eigen::Index>(dets.size()), static_cast<Eigen::Index>(tracks.size()));
  }
  Eigen::Ref<const Eigen::VectorXd> leaving() const { return unassigned.head(static_cast<Eigen::Index>(dets.size())); }
  const Eigen::Vector3d& at(std::size_t i, std::size_t j) const { return enu[i * tracks.size() + j]; }
  Eigen::Vector2d innovation(std::size_t i, std::size_t j) const { return at(i, j).head<2>() - predicted[j].first.head<2>(); }
  /// The averaged part of the pair's innovation covariance.
  Eigen::Matrix2d independent(std::size_t i, std::size_t j) const {
    return predicted[j].second.topLeftCorner<2, 2>() + dets[i].R;
  }
  /// A silent track worth a look for a merge: confirmed, or tentative with more than one
  /// detection (a false alarm's track of one detection ends by itself).
  bool worthALook(std::size_t j) const { return tracks[j]->confirmed || tracks[j]->detections > 1; }
  /// Track j where it is now (ECEF): as fed in this image, or as predicted (silent).
  Eigen::Vector3d whereIs(std::size_t j) const {
    const Track& t = *tracks[j];
    const Eigen::Vector4d& x = fed[j] ? t.x : predicted[j].first;
    return t.origin_ecef + t.enu_from_ecef.transpose() * Eigen::Vector3d(x(0), x(1), t.up_m);
  }
  /// Tracks a and b not known apart by the quick look on the common plane (as in pairsOf).
  bool closeOnPlane(std::size_t a, std::size_t b, double gate) const {
    return !((track_at[a] - track_at[b]).squaredNorm() > kFarMargin * gate * (track_trace[a] + track_trace[b]) + 1.0);
  }
  /// The image's common displacement for the pair (i, j) and its covariance. A lone pair
  /// would explain itself away (a false alarm beside a tentative track would fit it
  /// exactly, and count as evidence of a target): its detection is judged on its whole
  /// covariance, the displacement at its prior. (With no pair at all no pair is in the
  /// gate, and nearConfirmed() judges on the whole covariance.)
  std::pair<Eigen::Vector2d, Eigen::Matrix2d> commonShift(std::size_t i, std::size_t j) const {
    if (measured_by != 1 || lone != i) return {shift, shift_cov};
    Eigen::Matrix2d prior = dets[i].m->correlated_covariance + tracks[j]->correlated;
    prior.diagonal() = prior.diagonal().cwiseMax(kMinCommonVariance_m2);
    return {Eigen::Vector2d::Zero(), prior};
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
    if (fed[i].update == TrackUpdate::Updated) fed[i].whitened_innovation = tracks_.at(m.target_id).whitened;
  }
  return fed;
}

void TargetTracker::setFed(FedTrack& f, TrackUpdate update, std::int64_t key, const Track& t, bool was_confirmed) const {
  f.update = update;
  f.track = t.confirmed ? t.id : key;
  f.confirmed = t.confirmed;
  f.was_confirmed = was_confirmed;
  f.row.reset();
  if (t.confirmed && config_.output_interval_s <= 0.0) f.row = stateOf(t, t.stamp);
  f.whitened_innovation.reset();
}

std::int64_t TargetTracker::seed(const TrackMeasurement& m) {
  const std::int64_t key = next_key_++;
  Track& t = tracks_.try_emplace(key, m.position).first->second;
  t.ours = true;
  const Eigen::Matrix3d ecef_from_enu = ecefFromEnu(m.position.lat_deg, m.position.lon_deg, m.position.height_m, t.origin_ecef);
  t.enu_from_ecef = ecef_from_enu.transpose();
  start(t, m, Eigen::Vector2d::Zero(), 0.0);
  t.first_image = image_;
  hit(t, key);
  return key;
}

bool TargetTracker::vague(const Eigen::Matrix2d& position) const {
  const double half = 0.5 * position.trace();
  const double largest = half + std::sqrt(std::max(0.0, half * half - position.determinant()));
  return largest > config_.max_sigma_m * config_.max_sigma_m;
}

void TargetTracker::takeDetections(const std::vector<TrackMeasurement>& image, std::size_t n, ImagePairs& p) const {
  // In an order of their own (west to east, south to north), not the detector's: the
  // tracks and their ids do not depend on the order an image lists its detections in.
  std::vector<std::size_t>& order = p.order;
  order.clear();
  p.vague.clear();
  p.own.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    p.own[i] = independentCovariance(image[i]);
    (vague(p.own[i]) ? p.vague : order).push_back(i);  // (a vague one is not tracked: associate())
  }
  std::sort(order.begin(), order.end(), [&image](std::size_t a, std::size_t b) {
    const GeodeticPoint &pa = image[a].position, &pb = image[b].position;
    return std::tie(pa.lon_deg, pa.lat_deg, a) < std::tie(pb.lon_deg, pb.lat_deg, b);
  });
  p.dets.resize(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    const TrackMeasurement& m = image[order[i]];
    p.dets[i].m = &m;
    p.dets[i].input = order[i];
    p.dets[i].ecef = ecefFromGeodeticQuick(m.position.lat_deg, m.position.lon_deg, m.position.height_m);
    p.dets[i].R = p.own[order[i]];
  }
}

void TargetTracker::predictTracks(double stamp, ImagePairs& p) {
  p.tracks.clear();
  p.keys.clear();
  p.predicted.clear();
  // Each track predicted to the image once; one whose σ grew past max_sigma_m goes.
  const double q = config_.velocity_walk_mps_per_sqrt_s * config_.velocity_walk_mps_per_sqrt_s;
  for (auto it = tracks_.begin(); it != tracks_.end();) {
    const Track& t = it->second;
    p.predicted.push_back(predictConstantVelocity(t.x, t.P, std::max(0.0, stamp - t.stamp), q));
    if (vague(p.predicted.back().second)) {
      p.predicted.pop_back();
      counts_.vague_dropped += it->second.confirmed;
      it = drop(it);
      continue;
    }
    p.tracks.push_back(&it->second);
    p.keys.push_back(it->first);
    ++it;
  }
}

void TargetTracker::pairsOf(const std::vector<TrackMeasurement>& image, std::size_t image_count, double stamp,
                            ImagePairs& p) {
  p.ambiguous = false;
  p.close_calls = 0;
  p.finite.clear();
  takeDetections(image, image_count, p);
  predictTracks(stamp, p);
  const std::size_t n = p.dets.size();
  const std::size_t m = p.tracks.size();
  p.enu.resize(n * m);
  p.reserve(n, m);
  commonPlane(p);
  const double miss_gain = missGain();
  const double clutter = clutter_.perImage();  // (before this image's own seeds count)
  double previous_area = 0.0, leave_cost = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const TrackMeasurement& d = *p.dets[i].m;
    const double area = d.image_area_m2 > 0.0 ? d.image_area_m2 : kUnknownImageArea_m2;
    // (the detections of an image share their area: one logarithm, not one each)
    if (i == 0 || !(area == previous_area)) {
      previous_area = area;
      leave_cost = -2.0 * std::log((clutter + kNewTargetsPerImage) / area);
    }
    p.unassigned(i) = leave_cost;
    for (std::size_t j = 0; j < m; ++j) {
      const Track& t = *p.tracks[j];
      // Far apart on the common plane (its rotation from the track's is below a milliradian
      // within 6 km: 5 % and 1 m² of margin): outside the widest use of the gate.
      if ((p.det_at[i] - p.track_at[j]).squaredNorm() >
          kFarMargin * kNoSeedGates * gate_ * (p.det_trace[i] + p.track_trace[j]) + 1.0) {
        p.d2(i, j) = p.cost(i, j) = std::numeric_limits<double>::infinity();
        continue;
      }
      p.enu[i * m + j] = t.enu_from_ecef * (p.dets[i].ecef - t.origin_ecef);
      const Eigen::Vector2d nu = p.innovation(i, j);
      // The gate and the first assignment allow for the errors common to the image.
      const Eigen::Matrix2d G = p.independent(i, j) + d.correlated_covariance + t.correlated;
      // Far outside (d² ≥ |ν|² / λmax ≥ |ν|² / trace): not worth the solve.
      if (nu.squaredNorm() > kNoSeedGates * gate_ * G.trace()) {
        p.d2(i, j) = p.cost(i, j) = std::numeric_limits<double>::infinity();
        continue;
      }
      double det;
      const double d2 = p.d2(i, j) = mahalanobis2(G, nu, det);
      const bool in_gate = d2 <= gate_ && t.stamp <= stamp + kLateTolerance_s;
      p.cost(i, j) = in_gate ? d2 + logNormaliser(det) - miss_gain + (t.confirmed ? 0.0 : kTentativeCost)
                             : std::numeric_limits<double>::infinity();
      if (in_gate) p.finite.emplace_back(i, j);
    }
  }
}

std::vector<int> TargetTracker::mutualNearest(const ImagePairs& p) const {
  // The pairs each the other's cheapest (of the whole-covariance costs, inside the gate):
  // enough to estimate the image's common displacement, without solving for it.
  const std::size_t n = p.dets.size(), m = p.tracks.size();
  std::vector<int> to(n, kUnassigned), best_det(m, kUnassigned);
  for (const auto& [i, j] : p.finite) {
    if (to[i] == kUnassigned || p.cost(i, j) < p.cost(i, static_cast<std::size_t>(to[i]))) to[i] = static_cast<int>(j);
    if (best_det[j] == kUnassigned || p.cost(i, j) < p.cost(static_cast<std::size_t>(best_det[j]), j)) {
      best_det[j] = static_cast<int>(i);
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (to[i] != kUnassigned && best_det[static_cast<std::size_t>(to[i])] != static_cast<int>(i)) to[i] = kUnassigned;
  }
  return to;
}

void TargetTracker::commonPlane(ImagePairs& p) const {
  const std::size_t n = p.dets.size(), m = p.tracks.size();
  p.det_at.resize(n);
  p.det_trace.resize(n);
  p.track_at.resize(m);
  p.track_trace.resize(m);
  if (m == 0) return;
  const Eigen::Matrix<double, 2, 3> plane = p.tracks.front()->enu_from_ecef.topRows<2>();
  for (std::size_t i = 0; i < n; ++i) {
    p.det_at[i] = plane * p.dets[i].ecef;
    p.det_trace[i] = p.dets[i].R.trace() + p.dets[i].m->correlated_covariance.trace();
  }
  for (std::size_t j = 0; j < m; ++j) {
    const Track& t = *p.tracks[j];
    const Eigen::Vector4d& x = p.predicted[j].first;
    p.track_at[j] = plane * (t.origin_ecef + t.enu_from_ecef.transpose() * Eigen::Vector3d(x(0), x(1), t.up_m));
    p.track_trace[j] = p.predicted[j].second.topLeftCorner<2, 2>().trace() + t.correlated.trace();
  }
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
    p.lone = i;
    ++pairs;
  }
  p.shift.setZero();
  p.shift_cov.setZero();
  p.measured_by = pairs;
  if (pairs > 0) {
    common /= pairs;
    common.diagonal() = common.diagonal().cwiseMax(kMinCommonVariance_m2);
    p.shift_cov = (common.inverse() + info).inverse();
    p.shift = p.shift_cov * weighted;
  }
  const double miss_gain = missGain();
  for (std::size_t k = 0; k < p.finite.size();) {
    const std::size_t i = p.finite[k].first;
    int plausible = 0;  // tracks this detection could be, once the common displacement is out
    // The two likeliest of its hypotheses (each track in reach, or none): a soft
    // assignment (JPDA) would give the second a weight exp(−Δ/2) of the first.
    double best = p.unassigned(i), second = std::numeric_limits<double>::infinity();
    for (; k < p.finite.size() && p.finite[k].first == i; ++k) {
      const std::size_t j = p.finite[k].second;
      const auto [shift, shift_cov] = p.commonShift(i, j);
      double det;
      const double d2 = mahalanobis2(p.independent(i, j) + shift_cov, p.innovation(i, j) - shift, det);
      plausible += d2 <= gate_;
      // Beyond twice the gate once the common displacement is out: not this track's.
      p.cost(i, j) = d2 <= kNoSeedGates * gate_
                         ? d2 + logNormaliser(det) - miss_gain + (p.tracks[j]->confirmed ? 0.0 : kTentativeCost)
                         : std::numeric_limits<double>::infinity();
      if (!std::isfinite(p.cost(i, j))) continue;
      second = std::min(second, std::max(best, p.cost(i, j)));
      best = std::min(best, p.cost(i, j));
    }
    p.ambiguous = p.ambiguous || plausible > 1;
    p.close_calls += second - best < kSoftWeight;
  }
}

std::optional<std::size_t> TargetTracker::nearConfirmed(const ImagePairs& p, std::size_t i) const {
  // Judged as the assignment is, once the image's common displacement is out: an error
  // common to the image moves a target and its neighbour alike, so it cannot make them
  // one. (With no other pair to measure it, on the whole covariance, as the gate is.)
  std::optional<std::size_t> nearest;
  double nearest_d2 = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < p.tracks.size(); ++j) {
    if (!p.tracks[j]->confirmed || !(p.d2(i, j) <= kNoSeedGates * gate_)) continue;
    double det, d2 = p.d2(i, j);
    if (p.measured_by > 0) d2 = mahalanobis2(p.independent(i, j) + p.shift_cov, p.innovation(i, j) - p.shift, det);
    if (d2 <= kNoSeedGates * gate_ && d2 < nearest_d2) {
      nearest = j;
      nearest_d2 = d2;
    }
  }
  return nearest;
}

void TargetTracker::applyAssignment(ImagePairs& p, const std::vector<int>& to, std::vector<FedTrack>& fed) {
  std::vector<char>& fed_tracks = p.fed;
  fed_tracks.assign(p.tracks.size(), 0);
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
      setFed(fed[p.dets[i].input], TrackUpdate::Started, key, tracks_.at(key), false);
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
    setFed(fed[p.dets[i].input], TrackUpdate::Updated, p.keys[j], t, was_confirmed);
    fed[p.dets[i].input].whitened_innovation = t.whitened;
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
  const std::size_t n = std::min(image.size(), static_cast<std::size_t>(config_.max_detections_per_image));
  if (image.size() > n) {
    ++counts_.capped_images;
    counts_.capped += image.size() - n;
    for (std::size_t i = n; i < image.size(); ++i) fed[i].update = TrackUpdate::Capped;
  }
  // The clutter seen: the detections beyond the cap now, those that begin tracks below.
  clutter_.nextImage();
  clutter_.count(image.size() - n);
  if (clutter_.raised()) {
    ++counts_.clutter_raised_images;
    counts_.clutter_assumed_max = std::max(counts_.clutter_assumed_max, clutter_.perImage());
  }
  const std::uint64_t seeded_before = counts_.seeded;
  // (one set of buffers per thread, kept from image to image: no allocation per image)
  static thread_local ImagePairs scratch;
  ImagePairs& pairs = scratch;
  pairsOf(image, n, stamp, pairs);
  for (std::size_t i : pairs.vague) fed[i].update = TrackUpdate::Vague;
  counts_.vague_detections += pairs.vague.size();
  const std::vector<int> first = mutualNearest(pairs);
  secondCosts(pairs, first);
  counts_.ambiguous_images += pairs.ambiguous;
  counts_.close_calls += pairs.close_calls;
  applyAssignment(pairs, assignMinCost(pairs.costs(), pairs.leaving(), pairs.finite), fed);
  clutter_.count(counts_.seeded - seeded_before);
  mergeDuplicates(pairs, fed);
}

void TargetTracker::takeState(Track& keep, const Track& fed, const Eigen::Vector3d& fed_ecef) const {
  const Eigen::Vector3d here = keep.enu_from_ecef * (fed_ecef - keep.origin_ecef);
  keep.x << here.head<2>(), fed.x.tail<2>();
  keep.P = fed.P;
  keep.stamp = fed.stamp;
  keep.up_m = here.z();
  keep.correlated = fed.correlated;
  keep.detector_id = fed.detector_id;
}

bool TargetTracker::mayMerge(ImagePairs& p) const {
  p.fed_ones.clear();
  p.silent_ones.clear();
  for (std::size_t j = 0; j < p.tracks.size(); ++j) {
    if (p.fed[j]) p.fed_ones.push_back(j);
    else if (p.worthALook(j)) p.silent_ones.push_back(j);
  }
  if (p.fed_ones.empty() || p.silent_ones.empty()) return false;
  // Each track on the common plane: the silent ones are where commonPlane() put them.
  const Eigen::Matrix<double, 2, 3> plane = p.tracks.front()->enu_from_ecef.topRows<2>();
  p.track_trace.resize(p.tracks.size());
  for (std::size_t j = 0; j < p.tracks.size(); ++j) {
    if (p.fed[j]) p.track_at[j] = plane * p.whereIs(j);
    p.track_trace[j] = (p.fed[j] ? p.tracks[j]->P : p.predicted[j].second).topLeftCorner<2, 2>().trace();
  }
  // The first merge is of a fed and a silent track close as the image left them: with no
  // such pair there is none at all (the usual image), known from fed × silent pairs alone.
  return std::any_of(p.fed_ones.begin(), p.fed_ones.end(), [&](std::size_t a) {
    return std::any_of(p.silent_ones.begin(), p.silent_ones.end(), [&](std::size_t b) { return p.closeOnPlane(a, b, gate_); });
  });
}

void TargetTracker::refeed(std::vector<FedTrack>& fed, std::int64_t from, std::int64_t key, const Track& keeper) const {
  for (FedTrack& f : fed) {
    if (f.track != from || (f.update != TrackUpdate::Updated && f.update != TrackUpdate::Outlier)) continue;
    if (f.update == TrackUpdate::Outlier) {  // (only a confirmed track has outliers, and keeps its place)
      f.track = keeper.id;
      continue;
    }
    // (a keeper already confirmed was so before this detection: its own entry, or an
    // earlier image, told of its confirmation)
    const std::optional<Eigen::Vector2d> whitened = f.whitened_innovation;
    setFed(f, f.update, key, keeper, f.was_confirmed || keeper.confirmed);
    f.whitened_innovation = whitened;
  }
}

void TargetTracker::mergeDuplicates(ImagePairs& p, std::vector<FedTrack>& fed) {
  if (!mayMerge(p)) return;
  std::vector<std::int64_t> gone;
  for (std::size_t a = 0; a < p.tracks.size(); ++a) {
    for (std::size_t b = a + 1; b < p.tracks.size(); ++b) {
      if (p.fed[a] == p.fed[b] || !p.tracks[a] || !p.tracks[b] || !p.worthALook(p.fed[a] ? b : a) ||
          !p.closeOnPlane(a, b, gate_)) {
        continue;
      }
      // (keys increase with age: a is the older)
      const Eigen::Matrix2d Pa = (p.fed[a] ? p.tracks[a]->P : p.predicted[a].second).topLeftCorner<2, 2>();
      const Eigen::Matrix2d Pb = (p.fed[b] ? p.tracks[b]->P : p.predicted[b].second).topLeftCorner<2, 2>();
      const Eigen::Matrix2d S = Pa + Pb;
      const Eigen::Vector3d where_a = p.whereIs(a), where_b = p.whereIs(b);
      const Eigen::Vector2d d = (p.tracks[a]->enu_from_ecef * (where_b - where_a)).head<2>();
      double det;
      if (d.squaredNorm() > gate_ * S.trace() || mahalanobis2(S, d, det) > gate_) continue;
      // One target: the confirmed (else the older) keeps its id, with the fed one's state.
      const bool keep_b = p.tracks[b]->confirmed && !p.tracks[a]->confirmed;
      const std::size_t keep = keep_b ? b : a, lose = keep_b ? a : b;
      Track& k = *p.tracks[keep];
      const Track& l = *p.tracks[lose];
      const std::int64_t from = l.confirmed ? l.id : p.keys[lose];
      if (p.fed[lose]) {
        takeState(k, l, keep_b ? where_a : where_b);
        p.fed[keep] = 1;
        p.track_at[keep] = p.track_at[lose];
      }
      k.detections += l.detections;
      ++counts_.merged;
      counts_.merged_confirmed += l.confirmed;
      gone.push_back(p.keys[lose]);
      p.tracks[lose] = nullptr;
      if (on_merged) on_merged(from, k.confirmed ? k.id : p.keys[keep]);
      refeed(fed, from, p.keys[keep], k);
    }
  }
  for (std::int64_t key : gone) tracks_.erase(key);
}

}  // namespace sea_target_geolocation
