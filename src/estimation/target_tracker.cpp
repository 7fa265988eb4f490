#include "sea_target_geolocation/estimation/target_tracker.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "sea_target_geolocation/core/numbers.h"
#include "sea_target_geolocation/geometry/rotations.h"
#include "sea_target_geolocation/geometry/uncertainty.h"

namespace sea_target_geolocation {

namespace {

constexpr double kMinIndependentVariance_m2 = 1e-4;  // (independentCovariance)
// `position`: a tentative track is confirmed only once its detections are this much
// likelier a target's than clutter's (log-likelihood ratio ln 10⁷): by Wald's bound, at
// most one clutter track in 10⁷ tentative ones reaches it (docs/tracking.md).
constexpr double kConfirmScore = 16.118095650958319;

Eigen::Matrix4d transition(double dt) {
  Eigen::Matrix4d F = Eigen::Matrix4d::Identity();
  F(0, 2) = F(1, 3) = dt;
  return F;
}

/// White-noise acceleration of spectral density q = walk² over dt (per axis).
Eigen::Matrix4d processNoise(double walk, double dt) {
  const double q = walk * walk;
  Eigen::Matrix4d Q = Eigen::Matrix4d::Zero();
  for (int a = 0; a < 2; ++a) {
    Q(a, a) = q * dt * dt * dt / 3.0;
    Q(a, a + 2) = Q(a + 2, a) = q * dt * dt / 2.0;
    Q(a + 2, a + 2) = q * dt;
  }
  return Q;
}

}  // namespace

double TrackState::speed() const { return std::hypot(vel_east_mps, vel_north_mps); }

double TrackState::courseDeg() const {
  double c = rad2deg(std::atan2(vel_east_mps, vel_north_mps));
  if (c < 0.0) c += 360.0;
  return c >= 360.0 ? 0.0 : c;
}

double TrackState::sigmaEast() const { return std::sqrt(position_covariance(0, 0)); }
double TrackState::sigmaNorth() const { return std::sqrt(position_covariance(1, 1)); }
double TrackState::correlationEastNorth() const {
  const double product = sigmaEast() * sigmaNorth();
  return product > 0.0 ? position_covariance(0, 1) / product : 0.0;
}

TargetTracker::TargetTracker(const TrackingConfig& config)
    : config_(config), gate_(-2.0 * std::log(1.0 - config.gate_probability)), clutter_(config.clutter_per_image) {}

Eigen::Matrix2d TargetTracker::independentCovariance(const TrackMeasurement& m) {
  Eigen::Matrix2d independent = m.covariance - m.correlated_covariance;
  independent.diagonal() = independent.diagonal().cwiseMax(kMinIndependentVariance_m2);
  return independent;
}

void TargetTracker::start(Track& t, const TrackMeasurement& m, const Eigen::Vector2d& en, double up) {
  t.x << en, 0.0, 0.0;
  t.P.setZero();
  t.P.topLeftCorner<2, 2>() = independentCovariance(m);
  const double v0 = config_.initial_speed_sigma_mps;
  t.P(2, 2) = t.P(3, 3) = v0 * v0;
  t.stamp = m.stamp;
  t.up_m = up;
  t.correlated = m.correlated_covariance;
  t.outliers_in_row = 0;
  t.first_fix = m.stamp;
  t.detections = 1;
  t.detector_id = m.target_id;
}

void TargetTracker::nextImage(double stamp) {
  if (!(stamp > image_stamp_)) return;
  image_stamp_ = stamp;
  ++image_;
  const auto window = static_cast<std::uint64_t>(config_.confirm_window);
  for (auto it = tracks_.begin(); it != tracks_.end();) {
    Track& t = it->second;
    if (!t.confirmed && image_ - t.first_image >= window) {
      ++unconfirmed_tracks_;
      unconfirmed_detections_ += t.detections;
      // Its detections after the first were clutter too (the first was counted as it began the track).
      if (t.ours && t.detections > 1) clutter_.count(t.detections - 1);
      const std::int64_t id = it->first;
      it = tracks_.erase(it);
      if (on_unconfirmed) on_unconfirmed(id);
    } else {
      ++it;
    }
  }
}

void TargetTracker::hit(Track& t, std::int64_t key) {
  if (t.confirmed) return;  // (the hits only serve to confirm)
  const auto needed = static_cast<std::size_t>(config_.confirm_hits);
  if (t.hits.empty()) t.hits.reserve(needed);  // (one allocation per track)
  if (t.hits.size() == needed) t.hits.erase(t.hits.begin());
  t.hits.push_back(image_);
  if (!t.confirmed && t.hits.size() == needed && (!t.ours || t.score >= kConfirmScore) &&
      image_ - t.hits.front() < static_cast<std::uint64_t>(config_.confirm_window)) {
    t.confirmed = true;
    if (t.ours) {
      t.id = next_id_++;
      if (on_confirmed) on_confirmed(key, t.id);
    }
  }
}

std::uint64_t TargetTracker::unconfirmedTracks() const {
  std::uint64_t n = unconfirmed_tracks_;
  for (const auto& [id, t] : tracks_) n += !t.confirmed;
  return n;
}

std::uint64_t TargetTracker::unconfirmedDetections() const {
  std::uint64_t n = unconfirmed_detections_;
  for (const auto& [id, t] : tracks_) n += t.confirmed ? 0 : t.detections;
  return n;
}

bool TargetTracker::confirmed(std::int64_t target_id) const {
  const auto found = tracks_.find(target_id);
  return found != tracks_.end() && found->second.confirmed;
}

TrackUpdate TargetTracker::add(const TrackMeasurement& m) {
  last_updated_.reset();
  nextImage(m.stamp);
  auto found = tracks_.find(m.target_id);
  last_was_confirmed_ = found != tracks_.end() && found->second.confirmed;
  if (found != tracks_.end() && m.stamp - found->second.stamp > config_.delete_after_s) {
    drop(found);  // silent too long: this detection begins a new track
    found = tracks_.end();
  }
  if (found == tracks_.end()) {
    Track& t = tracks_.try_emplace(m.target_id, m.position).first->second;
    t.id = t.detector_id = m.target_id;
    start(t, m, Eigen::Vector2d::Zero(), 0.0);
    t.first_image = image_;
    hit(t, m.target_id);
    last_updated_ = m.target_id;
    last_confirmed_ = t.confirmed;
    return TrackUpdate::Started;
  }
  Track& t = found->second;
  const TrackUpdate update = updateTrack(t, m);
  if (update == TrackUpdate::Updated || update == TrackUpdate::Restarted) hit(t, m.target_id);
  last_confirmed_ = t.confirmed;
  if (update != TrackUpdate::Late && update != TrackUpdate::Outlier) last_updated_ = m.target_id;
  return update;
}

TrackUpdate TargetTracker::updateTrack(Track& t, const TrackMeasurement& m) {
  if (m.stamp < t.stamp - kLateTolerance_s) {
    ++late_;
    return TrackUpdate::Late;
  }
  double e, n, u;
  t.plane().forward(m.position.lat_deg, m.position.lon_deg, m.position.height_m, e, n, u);
  const auto [x, P] = predicted(t, m.stamp);
  const Eigen::Matrix2d R = independentCovariance(m);
  const Eigen::Vector2d innovation = Eigen::Vector2d(e, n) - x.head<2>();
  const Eigen::Matrix2d S = P.topLeftCorner<2, 2>() + R;
  // The gate also allows for the correlated errors, which differ from frame to frame
  // as the geometry changes: an outlier is a detection no error budget explains.
  const Eigen::Matrix2d gate_S = S + m.correlated_covariance + t.correlated;
  if (innovation.dot(gate_S.inverse() * innovation) > gate_) {
    if (++t.outliers_in_row < config_.restart_after_outliers) {
      ++t.rejected;
      return TrackUpdate::Outlier;
    }
    // The last of the outliers in a row begins the track again (it is used, not rejected).
    const std::uint64_t used = t.detections, rejected = t.rejected;
    start(t, m, Eigen::Vector2d(e, n), u);
    t.detections += used;
    t.rejected = rejected;
    ++t.restarts;
    return TrackUpdate::Restarted;
  }
  applyUpdate(t, x, P, innovation, R, m, u);
  return TrackUpdate::Updated;
}

void TargetTracker::applyUpdate(Track& t, const Eigen::Vector4d& x, const Eigen::Matrix4d& P,
                                const Eigen::Vector2d& innovation, const Eigen::Matrix2d& R, const TrackMeasurement& m,
                                double up) {
  const Eigen::Matrix2d S = P.topLeftCorner<2, 2>() + R;
  const Eigen::Matrix<double, 4, 2> K = P.leftCols<2>() * S.inverse();
  t.whitened = S.llt().matrixL().solve(innovation);
  t.x = x + K * innovation;
  // P − K S Kᵀ with the optimal gain, kept exactly symmetric.
  t.P = P - K * S * K.transpose();
  t.P = 0.5 * (t.P + t.P.transpose()).eval();
  t.stamp = m.stamp;
  t.up_m = up;
  t.correlated = m.correlated_covariance;
  t.detector_id = m.target_id;
  t.outliers_in_row = 0;
  ++t.detections;
}

std::pair<Eigen::Vector4d, Eigen::Matrix4d> TargetTracker::predicted(const Track& t, double stamp) const {
  const double dt = std::max(0.0, stamp - t.stamp);
  const Eigen::Matrix4d F = transition(dt);
  return {F * t.x, F * t.P * F.transpose() + processNoise(config_.velocity_walk_mps_per_sqrt_s, dt)};
}

TrackState TargetTracker::stateOf(const Track& t, double stamp) const {
  const auto [x, P] = predicted(t, stamp);
  TrackState s;
  s.stamp = std::max(stamp, t.stamp);
  t.plane().reverse(x(0), x(1), t.up_m, s.position.lat_deg, s.position.lon_deg, s.position.height_m);
  s.vel_east_mps = x(2);
  s.vel_north_mps = x(3);
  s.position_covariance = P.topLeftCorner<2, 2>() + t.correlated;
  s.velocity_covariance = P.bottomRightCorner<2, 2>();
  s.cep95_m = cep95FromCovariance(s.position_covariance(0, 0), s.position_covariance(1, 1), s.position_covariance(0, 1));
  s.detections = t.detections;
  s.rejected = t.rejected;
  s.restarts = t.restarts;
  s.first_fix = t.first_fix;
  s.last_fix = t.stamp;
  s.target_id = t.id;
  s.detector_id = t.detector_id;
  return s;
}

std::map<std::int64_t, TargetTracker::Track>::iterator TargetTracker::drop(std::map<std::int64_t, Track>::iterator it) {
  const std::int64_t id = it->first;
  if (!it->second.confirmed) {
    ++unconfirmed_tracks_;
    unconfirmed_detections_ += it->second.detections;
    it = tracks_.erase(it);
    if (on_unconfirmed) on_unconfirmed(id);
    return it;
  }
  if (on_dropped) on_dropped(stateOf(it->second, it->second.stamp));
  return tracks_.erase(it);
}

void TargetTracker::dropSilent(double stamp) {
  for (auto it = tracks_.begin(); it != tracks_.end();) {
    it = stamp - it->second.stamp > config_.delete_after_s ? drop(it) : std::next(it);
  }
}

void TargetTracker::advanceTo(double stamp, const std::function<void(const TrackState&)>& row) {
  const double step = config_.output_interval_s;
  if (step <= 0.0) {
    dropSilent(stamp);
    return;
  }
  if (!next_output_) next_output_ = std::ceil(stamp / step) * step;
  while (*next_output_ <= stamp) {
    const double tick = *next_output_;
    dropSilent(tick);
    if (tracks_.empty()) {
      // Nothing to write until the next detection: skip the ticks of a long silence at once.
      next_output_ = std::max(tick + step, std::ceil(stamp / step) * step);
      if (*next_output_ > stamp) break;
      continue;
    }
    for (const auto& entry : tracks_) {
      const Track& track = entry.second;
      if (!track.confirmed) continue;
      row(stateOf(track, tick));
    }
    next_output_ = tick + step;
  }
}

std::optional<TrackState> TargetTracker::lastUpdated() const {
  if (!last_updated_) return std::nullopt;
  const auto found = tracks_.find(*last_updated_);
  if (found == tracks_.end() || !found->second.confirmed) return std::nullopt;
  return stateOf(found->second, found->second.stamp);
}

std::vector<TrackState> TargetTracker::tracksAt(double stamp) const { return states(stamp); }

std::vector<TrackState> TargetTracker::latest() const { return states(std::nullopt); }

std::vector<TrackState> TargetTracker::states(std::optional<double> stamp) const {
  std::vector<TrackState> out;
  for (const auto& entry : tracks_) {
    const Track& track = entry.second;
    if (!track.confirmed) continue;
    out.push_back(stateOf(track, stamp.value_or(track.stamp)));
  }
  return out;
}

}  // namespace sea_target_geolocation
