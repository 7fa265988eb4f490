#include "sea_target_geolocation/estimation/flight_calibration.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "sea_target_geolocation/core/numbers.h"
#include "sea_target_geolocation/estimation/pose_timeline.h"
#include "sea_target_geolocation/geometry/geodesy.h"
#include "sea_target_geolocation/geometry/geolocator.h"
#include "sea_target_geolocation/geometry/rotations.h"

namespace sea_target_geolocation {

const char* flightTermName(int term) {
  static const char* names[kFlightTerms] = {"time_matching.ins_offset_s", "time_matching.pod_offset_s",
                                            "install.heading_deg", "install.pitch_deg", "install.roll_deg"};
  return term >= 0 && term < kFlightTerms ? names[term] : "?";
}

const char* flightTermUnit(int term) { return term <= kTermPodOffset ? "s" : "°"; }

GeodeticPoint landmarkPosition(const FlightLandmark& l, double stamp) {
  auto point = [](const FlightLandmark::Fix& f) { return GeodeticPoint{f.lat_deg, f.lon_deg, f.height_m}; };
  if (l.fixes.empty()) return {};
  if (l.fixes.size() == 1 || !l.fixes.front().stamp || !(stamp > *l.fixes.front().stamp)) return point(l.fixes.front());
  for (std::size_t k = 1; k < l.fixes.size(); ++k) {
    const FlightLandmark::Fix &a = l.fixes[k - 1], &b = l.fixes[k];
    if (stamp > *b.stamp) continue;
    const double w = *b.stamp > *a.stamp ? (stamp - *a.stamp) / (*b.stamp - *a.stamp) : 1.0;
    return {a.lat_deg + w * (b.lat_deg - a.lat_deg), a.lon_deg + w * wrapDeg180(b.lon_deg - a.lon_deg),
            a.height_m + w * (b.height_m - a.height_m)};
  }
  return point(l.fixes.back());
}

bool FlightCalibration::allDetermined() const {
  return std::all_of(determined.begin(), determined.end(), [](bool d) { return d; });
}

bool FlightCalibration::anyDetermined() const {
  return std::any_of(determined.begin(), determined.end(), [](bool d) { return d; });
}

namespace {

using Theta = Eigen::Matrix<double, kFlightTerms, 1>;
using TermMatrix = Eigen::Matrix<double, kFlightTerms, kFlightTerms>;

// Central differences of the installation angles: 0.001°, well inside the linear range
// and far above rounding. The latencies' Jacobian is not a difference in time through
// the recorded samples (their white noise has a slope as steep as a wobble, and would
// be taken for motion): each stream is moved along its own smoothed motion instead
// (movedStreams), so the same noise is on both sides of the difference and cancels.
constexpr double kAngleStep_deg = 1e-3;
// The time step along the smoothed motion (s): the motion is linear over it to 1e-6.
constexpr double kMotionStep_s = 0.01;
// The half-width of the local quadratic fitted to each stream for its rate (s). The
// rate's noise must be far below the motion's: the INS and pod rates nearly cancel when
// the pod holds a target (their sum is what a common latency moves), and independent
// noise on each would pass for information on that sum. 25 samples each side of a
// 50 Hz stream bring a 0.01° white noise to 0.005°/s, while the slope of a 9 s wobble
// is biased by 0.1·(ωh)² = 1.2 %.
constexpr double kRateHalfWidth_s = 0.5;
// A sample whose local fit leaves more than this many times the stream's median
// residual is where the motion changes abruptly (a slew starts or stops): the smoothed
// rate is not the motion there, and its detections are left out of the fit.
constexpr double kRoughFactor = 4.0;
// A wide prior on each term about the configuration's value: it only holds the
// directions the flight does not see (their σ then stays near it: not determined).
// Latencies beyond 0.2 s are a clock's fault, installations beyond 5° a mounting's.
const Theta kPriorSigma = (Theta() << 0.2, 0.2, 5.0, 5.0, 5.0).finished();
// The information added to each target's position and drift (1/m², s²/m²): σ 10 km,
// nothing beside a target's detections, but it keeps a target whose detections were
// all left out (excludeMixedTargets) from making the normal equations singular.
constexpr double kTargetDamping = 1e-8;
// The largest step of one iteration (the linearisation holds over less).
const Theta kMaxStep = (Theta() << 0.05, 0.05, 1.0, 1.0, 1.0).finished();
// A detection is not known better than its target's size: a floor on its white σ (m).
constexpr double kSizeFloor_m = 0.1;

Theta thetaOf(const Config& c) {
  Theta t;
  t << c.time_matching.ins_offset_s, c.time_matching.pod_offset_s, c.install.heading_deg, c.install.pitch_deg,
      c.install.roll_deg;
  return t;
}

Config applied(Config c, const Theta& t) {
  c.time_matching.ins_offset_s = t[kTermInsOffset];
  c.time_matching.pod_offset_s = t[kTermPodOffset];
  c.install.heading_deg = t[kTermInstallHeading];
  c.install.pitch_deg = t[kTermInstallPitch];
  c.install.roll_deg = t[kTermInstallRoll];
  c.filter.enabled = false;  // the raw chain: the filter's lag would be a latency
  return c;
}

/// A stream's local motion: each sample's rates (the slope of a quadratic fitted to the
/// samples within kRateHalfWidth_s of it; values with @p wrap unwrapped about it), and
/// whether the motion is smooth there (the fit's residual within kRoughFactor of its
/// median over the stream on every value with @p check: a slew's start or stop is not).
template <std::size_t N>
struct LocalMotion {
  std::vector<std::array<double, N>> rates;
  std::vector<bool> rough;
};

template <std::size_t N, class S, class Get>
LocalMotion<N> localMotion(const std::vector<S>& samples, Get get, const std::array<bool, N>& wrap,
                           const std::array<bool, N>& check) {
  LocalMotion<N> m;
  m.rates.resize(samples.size());
  std::vector<std::array<double, N>> rms(samples.size());
  std::size_t from = 0, to = 0;
  for (std::size_t j = 0; j < samples.size(); ++j) {
    const double t0 = samples[j].stamp;
    while (samples[from].stamp < t0 - kRateHalfWidth_s) ++from;
    while (to < samples.size() && samples[to].stamp <= t0 + kRateHalfWidth_s) ++to;
    const std::array<double, N> x0 = get(samples[j]);
    Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
    Eigen::Matrix<double, 3, N> b = Eigen::Matrix<double, 3, N>::Zero();
    std::vector<std::pair<Eigen::Vector3d, Eigen::Matrix<double, 1, N>>> rows;
    for (std::size_t i = from; i < to; ++i) {
      const double dt = samples[i].stamp - t0;
      const Eigen::Vector3d basis(1.0, dt, dt * dt);
      const std::array<double, N> x = get(samples[i]);
      Eigen::Matrix<double, 1, N> d;
      for (std::size_t k = 0; k < N; ++k) d[k] = wrap[k] ? wrapDeg180(x[k] - x0[k]) : x[k] - x0[k];
      a += basis * basis.transpose();
      b += basis * d;
      rows.emplace_back(basis, d);
    }
    if (rows.size() < 5 || std::abs(a.determinant()) < 1e-18) continue;
    const Eigen::Matrix<double, 3, N> coefficients = a.ldlt().solve(b);
    for (std::size_t k = 0; k < N; ++k) m.rates[j][k] = coefficients(1, k);
    Eigen::Matrix<double, 1, N> sum = Eigen::Matrix<double, 1, N>::Zero();
    for (const auto& [basis, d] : rows) sum += (d - basis.transpose() * coefficients).array().square().matrix();
    for (std::size_t k = 0; k < N; ++k) rms[j][k] = std::sqrt(sum[k] / static_cast<double>(rows.size()));
  }
  m.rough.assign(samples.size(), false);
  for (std::size_t k = 0; k < N; ++k) {
    if (!check[k]) continue;
    std::vector<double> column;
    for (const auto& r : rms) column.push_back(r[k]);
    std::nth_element(column.begin(), column.begin() + column.size() / 2, column.end());
    const double median = column.empty() ? 0.0 : column[column.size() / 2];
    for (std::size_t j = 0; j < rms.size(); ++j) m.rough[j] = m.rough[j] || rms[j][k] > kRoughFactor * median + 1e-9;
  }
  return m;
}

std::array<double, 6> insValues(const InsSample& s) {
  return {s.pose.lat_deg, s.pose.lon_deg, s.pose.height_m, s.pose.heading_deg, s.pose.pitch_deg, s.pose.roll_deg};
}
std::array<double, 4> podValues(const PodSample& s) {
  return {s.pod.pan_deg, s.pod.tilt_deg, s.pod.roll_deg, s.pod.focal_mm};
}

/// Each stream's smoothed motion, sample by sample.
struct StreamMotion {
  LocalMotion<6> ins;
  LocalMotion<4> pod;
};

StreamMotion motionOf(const RecordedStreams& s) {
  // (longitude and the headings unwrapped; the angles checked for smoothness, positions
  // and the zoom not)
  return {localMotion<6>(s.ins, insValues, {false, true, false, true, false, false}, {false, false, false, true, true, true}),
          localMotion<4>(s.pod, podValues, {true, false, true, false}, {true, true, false, false})};
}

/// The pose streams of @p s moved along their smoothed motion, the INS by @p ins_dt and
/// the pod by @p pod_dt: each sample what its stream says that much later.
RecordedStreams movedStreams(const RecordedStreams& s, const StreamMotion& m, double ins_dt, double pod_dt) {
  RecordedStreams out;
  out.ins = s.ins;
  out.pod = s.pod;
  out.rejected_ins.refused = s.rejected_ins.refused;
  out.rejected_pod.refused = s.rejected_pod.refused;
  for (std::size_t j = 0; j < out.ins.size() && ins_dt != 0.0; ++j) {
    InsPose& p = out.ins[j].pose;
    const auto& r = m.ins.rates[j];
    p.lat_deg += ins_dt * r[0], p.lon_deg = wrapDeg180(p.lon_deg + ins_dt * r[1]), p.height_m += ins_dt * r[2];
    p.heading_deg = wrapDeg360(p.heading_deg + ins_dt * r[3]), p.pitch_deg += ins_dt * r[4], p.roll_deg += ins_dt * r[5];
  }
  for (std::size_t j = 0; j < out.pod.size() && pod_dt != 0.0; ++j) {
    PodAngles& p = out.pod[j].pod;
    const auto& r = m.pod.rates[j];
    p.pan_deg = wrapDeg180(p.pan_deg + pod_dt * r[0]), p.tilt_deg += pod_dt * r[1], p.roll_deg += pod_dt * r[2];
    p.focal_mm += pod_dt * r[3];
  }
  return out;
}

/// What the fit works on.
struct Problem {
  const Config& config;
  const GeoidGrids& grids;
  const RecordedStreams& streams;
  const std::vector<Detection>& detections;
  TangentPlane plane;  ///< east, north of every position: at the first located detection
  StreamMotion motion;
};

/// Whether the pose at image time @p stamp comes from a stretch of either stream where
/// its motion changed abruptly (its smoothed rate is not its motion).
bool abrupt(const Problem& p, double stamp) {
  auto near = [stamp](const auto& samples, const std::vector<bool>& rough, double offset) {
    const double t = stamp - offset;
    const auto after = std::lower_bound(samples.begin(), samples.end(), t,
                                        [](const auto& s, double x) { return s.stamp < x; });
    const std::size_t j = static_cast<std::size_t>(after - samples.begin());
    return (j < rough.size() && rough[j]) || (j > 0 && rough[j - 1]);
  };
  return near(p.streams.ins, p.motion.ins.rough, p.config.time_matching.ins_offset_s) ||
         near(p.streams.pod, p.motion.pod.rough, p.config.time_matching.pod_offset_s);
}

/// Where every detection is for the terms @p t (east, north on the plane), NaN where it
/// is not located; the poses from @p streams. With @p located, the results themselves.
std::vector<Eigen::Vector2d> positions(const Problem& p, const Theta& t, const RecordedStreams& streams,
                                       std::vector<Geolocation>* located = nullptr) {
  const Config config = applied(p.config, t);
  const Geolocator locator(config, p.grids);
  const PoseTimeline timeline = PoseTimeline::recorded(config, streams, false);
  LocateOptions options;
  options.uncertainty = located != nullptr;
  options.ground_range = false;
  std::vector<Eigen::Vector2d> out(p.detections.size(), Eigen::Vector2d::Constant(NAN));
  if (located) located->assign(p.detections.size(), Geolocation());
  double stamp = NAN;
  PoseGeometry pose;
  for (std::size_t i = 0; i < p.detections.size(); ++i) {
    const Detection& d = p.detections[i];
    if (!(d.stamp == stamp)) {
      stamp = d.stamp;
      pose = poseGeometry(locator, timeline.at(d.stamp, true));
    }
    const Geolocation r = locator.locate(pose, d.pixel, std::nullopt, options, d.range_m);
    if (located) (*located)[i] = r;
    if (!r.ok()) continue;
    double e, n, u;
    p.plane.forward(r.lat_deg, r.lon_deg, r.height_m, e, n, u);
    out[i] = {e, n};
  }
  return out;
}

std::vector<Eigen::Vector2d> positions(const Problem& p, const Theta& t, std::vector<Geolocation>* located = nullptr) {
  return positions(p, t, p.streams, located);
}

/// One detection in the fit.
struct Sample {
  std::size_t detection = 0;
  int target = -1;                 ///< its target's index among the free ones; −1: a landmark's
  std::size_t group = 0;           ///< index into the targets reported
  double dt = 0.0;                 ///< from its target's mean time
  double stamp = 0.0;              ///< its image's
  Eigen::Vector2d known = Eigen::Vector2d::Zero();  ///< a landmark's position at its time
  Eigen::Matrix2d weight = Eigen::Matrix2d::Zero();
  double angular_rate_dps = 0.0, azimuth_deg = 0.0;
  bool inlier = true;
  bool mixed = false;  ///< its target is not one target (excludeMixedTargets)
};

}  // namespace

namespace {

/// A landmark's position on the plane at @p stamp (landmarkPosition).
Eigen::Vector2d landmarkAt(const FlightLandmark& l, const TangentPlane& plane, double stamp) {
  const GeodeticPoint g = landmarkPosition(l, stamp);
  double e, n, u;
  plane.forward(g.lat_deg, g.lon_deg, g.height_m, e, n, u);
  return {e, n};
}

/// A target's detections: which, and their mean position and time before the fit.
struct Group {
  std::int64_t id = 0;
  std::vector<std::size_t> members;
  double mean_t = 0.0;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero(), drift = Eigen::Vector2d::Zero();
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();  ///< of one detection, the mean over them
  int landmark = -1;
};

}  // namespace

namespace {

/// The target a landmark is: the one of its target_id, else the nearest within
/// options.landmark_gate_m when no other is within twice its distance; −1: none.
int landmarkTarget(const Problem& p, const std::vector<Group>& groups, const FlightLandmark& landmark,
                   const FlightCalibrationOptions& options) {
  int best = -1;
  double nearest = INFINITY, second = INFINITY;
  for (std::size_t k = 0; k < groups.size(); ++k) {
    const Group& g = groups[k];
    if (g.landmark >= 0) continue;
    if (landmark.target_id) {
      if (g.id == *landmark.target_id) return static_cast<int>(k);
      continue;
    }
    const double d = (g.mean - landmarkAt(landmark, p.plane, g.mean_t)).norm();
    if (d < nearest) {
      second = nearest, nearest = d, best = static_cast<int>(k);
    } else {
      second = std::min(second, d);
    }
  }
  return nearest <= options.landmark_gate_m && second > 2.0 * nearest ? best : -1;
}

/// The targets (one per detector id) located in enough images, each with its line;
/// landmarks attached to theirs. Counts what is left out in @p out.
std::vector<Group> groupsOf(const Problem& p, const std::vector<Eigen::Vector2d>& y, const std::vector<Geolocation>& located,
                            const std::vector<FlightLandmark>& landmarks, const FlightCalibrationOptions& options,
                            FlightCalibration& out) {
  std::map<std::int64_t, Group> by_id;
  for (std::size_t i = 0; i < p.detections.size(); ++i) {
    if (located[i].ok() && p.detections[i].target_id != kNoDetectorId) by_id[p.detections[i].target_id].members.push_back(i);
  }
  std::vector<Group> groups;
  for (auto& [id, g] : by_id) {
    g.id = id;
    if (g.members.size() < options.min_detections_per_target) {
      ++out.targets_too_short;
      continue;
    }
    const double n = static_cast<double>(g.members.size());
    for (std::size_t i : g.members) g.mean_t += p.detections[i].stamp / n;
    Eigen::Vector2d sy = Eigen::Vector2d::Zero(), sty = Eigen::Vector2d::Zero();
    double stt = 0.0;
    for (std::size_t i : g.members) {
      const double dt = p.detections[i].stamp - g.mean_t;
      sy += y[i], sty += dt * y[i], stt += dt * dt;
      g.covariance += located[i].covariance() / n;
    }
    g.mean = sy / n;
    g.drift = stt > 0.0 ? Eigen::Vector2d(sty / stt) : Eigen::Vector2d::Zero();
    groups.push_back(g);
  }
  for (std::size_t l = 0; l < landmarks.size(); ++l) {
    const int at = landmarkTarget(p, groups, landmarks[l], options);
    if (at >= 0) {
      groups[static_cast<std::size_t>(at)].landmark = static_cast<int>(l);
    } else {
      out.landmarks_unseen.push_back(landmarks[l].id);
    }
  }
  return groups;
}

}  // namespace

namespace {

/// The detections of the targets used, with their weights: the inverse of the part of
/// each detection's covariance that changes from image to image. Targets drifting
/// faster than options.max_drift_mps are left out (counted).
std::vector<Sample> samplesOf(const Problem& p, const std::vector<Group>& groups, const std::vector<Geolocation>& located,
                              const std::vector<FlightLandmark>& landmarks, const FlightCalibrationOptions& options,
                              FlightCalibration& out, int& free_targets) {
  std::vector<Sample> samples;
  free_targets = 0;
  for (const Group& g : groups) {
    if (g.landmark < 0 && g.drift.norm() > options.max_drift_mps) {
      ++out.targets_too_fast;
      continue;
    }
    FlightTargetFit fit;
    fit.id = g.id;
    if (g.landmark >= 0) fit.landmark = landmarks[static_cast<std::size_t>(g.landmark)].id;
    const std::size_t group = out.targets.size();
    out.targets.push_back(fit);
    const int target = g.landmark >= 0 ? -1 : free_targets++;
    for (std::size_t i : g.members) {
      if (abrupt(p, p.detections[i].stamp)) {
        ++out.during_abrupt_motion;
        continue;
      }
      Sample s;
      s.detection = i;
      s.target = target;
      s.group = group;
      s.dt = p.detections[i].stamp - g.mean_t;
      s.stamp = p.detections[i].stamp;
      if (g.landmark >= 0) s.known = landmarkAt(landmarks[static_cast<std::size_t>(g.landmark)], p.plane, p.detections[i].stamp);
      const Eigen::Matrix2d white = located[i].covariance() - located[i].correlated_covariance;
      s.weight = (white + kSizeFloor_m * kSizeFloor_m * Eigen::Matrix2d::Identity()).inverse();
      s.azimuth_deg = located[i].rayHeadingDeg();
      samples.push_back(s);
    }
  }
  return samples;
}

/// How fast each sample's line of sight turns with the poses' motion (°/s): the lever
/// of a latency, for the report's bins.
void addAngularRates(const Problem& p, const Theta& t, std::vector<Sample>& samples) {
  std::vector<Geolocation> plus, minus;
  positions(p, t, movedStreams(p.streams, p.motion, kMotionStep_s, kMotionStep_s), &plus);
  positions(p, t, movedStreams(p.streams, p.motion, -kMotionStep_s, -kMotionStep_s), &minus);
  for (Sample& s : samples) {
    const Eigen::Vector3d a = plus[s.detection].ray_enu, b = minus[s.detection].ray_enu;
    if (a.squaredNorm() == 0.0 || b.squaredNorm() == 0.0) continue;
    s.angular_rate_dps = std::atan2(a.cross(b).norm(), a.dot(b)) * kRadToDeg / (2.0 * kMotionStep_s);
  }
}

/// Each sample's residual: its position against its target's position + drift·dt (the
/// targets' four parameters in @p x after the terms), or against its landmark.
Eigen::Vector2d residualOf(const Sample& s, const std::vector<Eigen::Vector2d>& y, const Eigen::VectorXd& x) {
  if (s.target < 0) return y[s.detection] - s.known;
  const Eigen::Index at = kFlightTerms + 4 * static_cast<Eigen::Index>(s.target);
  return y[s.detection] - x.segment<2>(at) - s.dt * x.segment<2>(at + 2);
}

using Jacobian = std::array<std::vector<Eigen::Vector2d>, kFlightTerms>;

/// d(position)/d(term) of every detection at @p t: the angles by central differences,
/// the latencies along the streams' smoothed motion. A latency correction o moves a
/// stream's samples o later, so the pose at an image is what the stream said o earlier:
/// d/do = −d/d(motion).
Jacobian jacobianAt(const Problem& p, const Theta& t) {
  Jacobian dy;
  for (int k = 0; k < kFlightTerms; ++k) {
    std::vector<Eigen::Vector2d> yp, ym;
    double scale;
    if (k <= kTermPodOffset) {
      const double ins = k == kTermInsOffset ? kMotionStep_s : 0.0, pod = k == kTermPodOffset ? kMotionStep_s : 0.0;
      yp = positions(p, t, movedStreams(p.streams, p.motion, ins, pod));
      ym = positions(p, t, movedStreams(p.streams, p.motion, -ins, -pod));
      scale = -1.0 / (2.0 * kMotionStep_s);
    } else {
      Theta plus = t, minus = t;
      plus[k] += kAngleStep_deg;
      minus[k] -= kAngleStep_deg;
      yp = positions(p, plus);
      ym = positions(p, minus);
      scale = 1.0 / (2.0 * kAngleStep_deg);
    }
    dy[k].resize(yp.size());
    for (std::size_t i = 0; i < yp.size(); ++i) dy[k][i] = (yp[i] - ym[i]) * scale;
  }
  return dy;
}

/// The normal equations of one Gauss-Newton step over the terms and the targets'
/// positions and drifts: H·δ = −g, and the weighted sum of squares. And the gradient's
/// scatter over stretches of kClusterLength_s, Σ g_c g_cᵀ, for the σ (robustCovariance).
struct Normal {
  Eigen::MatrixXd h;
  Eigen::VectorXd g;
  Eigen::MatrixXd scatter;
  double sum = 0.0;
  std::size_t count = 0;
};

// The detections of one image share its pose's white noise, and neighbouring images
// share samples (the interpolation, the rates' ±0.5 s fits): their residuals are
// correlated over about a second. The σ come from the gradient's scatter over 2 s
// stretches (the cluster-robust "sandwich" covariance), which counts what they share
// once, whatever its model.
constexpr double kClusterLength_s = 2.0;

Normal normalEquations(const std::vector<Sample>& samples, const std::vector<Eigen::Vector2d>& y, const Jacobian& dy,
                       const Eigen::VectorXd& x) {
  Normal n;
  const Eigen::Index size = x.size();
  n.h = Eigen::MatrixXd::Zero(size, size);
  n.g = Eigen::VectorXd::Zero(size);
  n.scatter = Eigen::MatrixXd::Zero(size, size);
  Eigen::VectorXd cluster = Eigen::VectorXd::Zero(size);
  double cluster_of = NAN;
  Eigen::MatrixXd j(2, size);
  for (const Sample& s : samples) {
    if (!s.inlier || s.mixed || !y[s.detection].allFinite()) continue;
    bool finite = true;
    for (int k = 0; k < kFlightTerms; ++k) finite = finite && dy[k][s.detection].allFinite();
    if (!finite) continue;
    j.setZero();
    for (int k = 0; k < kFlightTerms; ++k) j.col(k) = dy[k][s.detection];
    if (s.target >= 0) {
      const Eigen::Index at = kFlightTerms + 4 * static_cast<Eigen::Index>(s.target);
      j.block<2, 2>(0, at) = -Eigen::Matrix2d::Identity();
      j.block<2, 2>(0, at + 2) = -s.dt * Eigen::Matrix2d::Identity();
    }
    const Eigen::Vector2d r = residualOf(s, y, x);
    n.h.noalias() += j.transpose() * s.weight * j;
    const Eigen::VectorXd g = j.transpose() * s.weight * r;
    n.g += g;
    n.sum += r.dot(s.weight * r);
    ++n.count;
    const double stretch = std::floor(s.stamp / kClusterLength_s);
    if (!(stretch == cluster_of)) {
      n.scatter.noalias() += cluster * cluster.transpose();
      cluster.setZero();
      cluster_of = stretch;
    }
    cluster += g;
  }
  n.scatter.noalias() += cluster * cluster.transpose();
  return n;
}

/// The fit: Gauss-Newton from @p x, the targets' parameters solved with the terms.
struct Fit {
  Eigen::VectorXd x;
  Normal normal;
};

Fit gaussNewton(const Problem& p, const std::vector<Sample>& samples, Eigen::VectorXd x) {
  Fit fit;
  const Theta prior = thetaOf(p.config);
  for (int iteration = 0; iteration < 12; ++iteration) {
    const Theta theta = x.head<kFlightTerms>();
    fit.normal = normalEquations(samples, positions(p, theta), jacobianAt(p, theta), x);
    for (int k = 0; k < kFlightTerms; ++k) {
      const double w = 1.0 / (kPriorSigma[k] * kPriorSigma[k]);
      fit.normal.h(k, k) += w;
      fit.normal.g[k] += w * (x[k] - prior[k]);
    }
    for (Eigen::Index k = kFlightTerms; k < x.size(); ++k) fit.normal.h(k, k) += kTargetDamping;
    Eigen::VectorXd delta = fit.normal.h.ldlt().solve(-fit.normal.g);
    if (!delta.allFinite()) break;
    const double over = (delta.head<kFlightTerms>().cwiseAbs().array() / kMaxStep.array()).maxCoeff();
    if (over > 1.0) delta /= over;
    x += delta;
    // Converged: under 0.01 ms and 1e-5°.
    if (delta.head<kFlightTerms>().cwiseAbs().maxCoeff() < 1e-5 && iteration > 0) break;
  }
  fit.x = x;
  return fit;
}

/// The targets' positions and drifts for fixed terms (one linear solve): the "before".
Eigen::VectorXd targetsOnly(const std::vector<Sample>& samples, const std::vector<Eigen::Vector2d>& y, Eigen::VectorXd x) {
  Jacobian zero;
  for (auto& column : zero) column.assign(y.size(), Eigen::Vector2d::Zero());
  const Normal n = normalEquations(samples, y, zero, x);
  const Eigen::Index m = x.size() - kFlightTerms;
  if (m == 0) return x;
  const Eigen::MatrixXd h = n.h.bottomRightCorner(m, m) + kTargetDamping * Eigen::MatrixXd::Identity(m, m);
  const Eigen::VectorXd delta = h.ldlt().solve(-n.g.tail(m));
  if (delta.allFinite()) x.tail(m) += delta;
  return x;
}

/// Marks the samples whose normalised residual is beyond @p bound_sigmas of the robust
/// scale (the median's); returns how many.
std::size_t markOutliers(std::vector<Sample>& samples, const std::vector<Eigen::Vector2d>& y, const Eigen::VectorXd& x,
                         double bound_sigmas) {
  std::vector<double> chi;
  for (const Sample& s : samples) {
    if (s.mixed || !y[s.detection].allFinite()) continue;
    const Eigen::Vector2d r = residualOf(s, y, x);
    chi.push_back(std::sqrt(r.dot(s.weight * r) / 2.0));
  }
  if (chi.empty()) return 0;
  std::vector<double> sorted = chi;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  // The median of √(χ²₂/2) is √(ln 2) ≈ 0.83 for residuals that are as weighted.
  const double scale = std::max(sorted[sorted.size() / 2] / std::sqrt(std::log(2.0)), 1e-9);
  std::size_t outliers = 0, k = 0;
  for (Sample& s : samples) {
    if (s.mixed || !y[s.detection].allFinite()) continue;
    s.inlier = chi[k++] <= bound_sigmas * scale;
    outliers += !s.inlier;
  }
  return outliers;
}

// A target whose detections scatter about its drift this many times more than their σ
// say (and than the flight's median target) is not one target: a track that took two,
// or a boat that turned. Where the σ hold, a real target's value is 1 ± 0.03.
constexpr double kMixedTarget = 1.5;

/// Excludes the samples of free targets that are not one target (kMixedTarget); returns
/// how many targets.
std::size_t excludeMixedTargets(std::vector<Sample>& samples, const std::vector<Eigen::Vector2d>& y,
                                const Eigen::VectorXd& x, std::size_t groups) {
  std::vector<double> sum(groups, 0.0), n(groups, 0.0);
  for (const Sample& s : samples) {
    if (s.target < 0 || !s.inlier || s.mixed || !y[s.detection].allFinite()) continue;
    const Eigen::Vector2d r = residualOf(s, y, x);
    sum[s.group] += r.dot(s.weight * r), n[s.group] += 2.0;
  }
  std::vector<double> rms;
  for (std::size_t g = 0; g < groups; ++g) rms.push_back(n[g] > 0.0 ? std::sqrt(sum[g] / n[g]) : 0.0);
  std::vector<double> sorted = rms;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double bound = kMixedTarget * std::max(1.0, sorted.empty() ? 1.0 : sorted[sorted.size() / 2]);
  std::size_t mixed = 0;
  for (std::size_t g = 0; g < groups; ++g) mixed += rms[g] > bound;
  for (Sample& s : samples) s.mixed = s.mixed || (s.target >= 0 && rms[s.group] > bound);
  return mixed;
}

}  // namespace

namespace {

/// Why a term is not determined, and what would determine it.
std::string undetermined(int term, double sigma, const TermMatrix& corr, double max_correlation) {
  int partner = -1;
  for (int l = 0; l < kFlightTerms; ++l) {
    if (l == term || std::abs(corr(term, l)) <= max_correlation) continue;
    if (partner < 0 || std::abs(corr(term, l)) > std::abs(corr(term, partner))) partner = l;
  }
  const bool seconds = term <= kTermPodOffset;
  std::string why = std::string(flightTermName(term)) + ": 1σ " + fixed(seconds ? sigma * 1e3 : sigma, seconds ? 1 : 4) +
                    (seconds ? " ms" : "°");
  if (partner >= 0) why += ", correlated " + fixed(corr(term, partner), 3) + " with " + flightTermName(partner);
  switch (term) {
    case kTermInsOffset:
      return why + ": the platform's attitude changed too little or too steadily (a hover, a constant-rate turn); "
                   "fly a wobble or S-turns with the targets in view";
    case kTermPodOffset:
      return why + ": the line of sight hardly turned against the targets; slew the pod across them (10°/s or more)";
    case kTermInstallHeading:
      return why + ": the targets were seen from too few directions (or a steady turn mimics a latency); "
                   "fly an orbit around them, or give a landmark";
    default:
      return why + ": the targets were seen from too few directions; fly an orbit around them, or give a landmark";
  }
}

/// The covariance of the terms and targets: the cluster-robust sandwich H⁻¹(S + P)H⁻¹
/// (S the gradient's scatter over stretches, P the prior's information, counted as
/// the pseudo-observation it is), each σ at least the model's (H⁻¹, scaled by the
/// residuals' scatter when that is above 1), the sandwich's correlations kept.
Eigen::MatrixXd termCovariance(const Normal& n, double scatter) {
  const Eigen::MatrixXd h_inverse = n.h.inverse();
  Eigen::MatrixXd meat = n.scatter;
  for (int k = 0; k < kFlightTerms; ++k) meat(k, k) += 1.0 / (kPriorSigma[k] * kPriorSigma[k]);
  for (Eigen::Index k = kFlightTerms; k < meat.rows(); ++k) meat(k, k) += kTargetDamping;
  Eigen::MatrixXd c = h_inverse * meat * h_inverse;
  const Eigen::VectorXd model = (h_inverse.diagonal() * std::max(1.0, scatter)).cwiseMax(0.0).cwiseSqrt();
  const Eigen::VectorXd robust = c.diagonal().cwiseMax(0.0).cwiseSqrt();
  Eigen::VectorXd scale = Eigen::VectorXd::Ones(c.rows());
  for (Eigen::Index k = 0; k < c.rows(); ++k) {
    if (robust[k] > 0.0 && model[k] > robust[k]) scale[k] = model[k] / robust[k];
  }
  return scale.asDiagonal() * c * scale.asDiagonal();
}

/// σ, correlations, the information's spread and which terms are determined.
void judge(const Eigen::MatrixXd& covariance, const FlightCalibrationOptions& options, FlightCalibration& out) {
  const TermMatrix c = covariance.topLeftCorner<kFlightTerms, kFlightTerms>();
  Theta limit;
  for (int k = 0; k < kFlightTerms; ++k) {
    out.sigma[k] = std::sqrt(std::max(0.0, c(k, k)));
    limit[k] = k <= kTermPodOffset ? options.max_sigma_offset_s : options.max_sigma_angle_deg;
  }
  for (int k = 0; k < kFlightTerms; ++k) {
    for (int l = 0; l < kFlightTerms; ++l) out.correlation(k, l) = c(k, l) / (out.sigma[k] * out.sigma[l]);
  }
  // The information in units of each term's limit: 1 means a term known to its limit.
  const TermMatrix scaled = limit.asDiagonal() * c.inverse() * limit.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<TermMatrix> eigen(scaled);
  out.information_min = eigen.eigenvalues().minCoeff();
  out.information_max = eigen.eigenvalues().maxCoeff();
  for (int k = 0; k < kFlightTerms; ++k) {
    bool correlated = false;
    for (int l = 0; l < kFlightTerms; ++l) correlated = correlated || (l != k && std::abs(out.correlation(k, l)) > options.max_correlation);
    out.determined[k] = std::isfinite(out.sigma[k]) && out.sigma[k] <= limit[k] && !correlated;
    if (!out.determined[k]) out.why_not[k] = undetermined(k, out.sigma[k], out.correlation, options.max_correlation);
  }
}

/// Residual RMS per bin of @p value (before and after), in @p edges.
std::vector<FlightResidualBin> residualBins(const std::vector<Sample>& samples, const std::vector<Eigen::Vector2d>& before,
                                            const Eigen::VectorXd& x_before, const std::vector<Eigen::Vector2d>& after,
                                            const Eigen::VectorXd& x_after, const std::vector<double>& edges,
                                            double Sample::*value) {
  std::vector<FlightResidualBin> bins;
  for (std::size_t b = 0; b + 1 < edges.size(); ++b) bins.push_back({edges[b], edges[b + 1], 0, 0.0, 0.0});
  for (const Sample& s : samples) {
    if (!s.inlier || s.mixed || !before[s.detection].allFinite() || !after[s.detection].allFinite()) continue;
    for (FlightResidualBin& bin : bins) {
      if (!(s.*value >= bin.from && s.*value < bin.to)) continue;
      ++bin.count;
      bin.rms_before_m += residualOf(s, before, x_before).squaredNorm();
      bin.rms_after_m += residualOf(s, after, x_after).squaredNorm();
    }
  }
  for (FlightResidualBin& bin : bins) {
    if (bin.count == 0) continue;
    bin.rms_before_m = std::sqrt(bin.rms_before_m / bin.count);
    bin.rms_after_m = std::sqrt(bin.rms_after_m / bin.count);
  }
  return bins;
}

/// Each target's scatter before and after, and its fitted drift.
void describeTargets(const std::vector<Sample>& samples, const std::vector<Eigen::Vector2d>& y0, const Eigen::VectorXd& x0,
                     const std::vector<Eigen::Vector2d>& y1, const Eigen::VectorXd& x1, FlightCalibration& out) {
  for (const Sample& s : samples) {
    FlightTargetFit& f = out.targets[s.group];
    if (s.target >= 0) {
      const Eigen::Index at = kFlightTerms + 4 * static_cast<Eigen::Index>(s.target) + 2;
      f.drift_east_mps = x1[at], f.drift_north_mps = x1[at + 1];
    }
    if (!s.inlier || s.mixed || !y0[s.detection].allFinite() || !y1[s.detection].allFinite()) continue;
    ++f.detections;
    f.rms_before_m += residualOf(s, y0, x0).squaredNorm();
    const Eigen::Vector2d r = residualOf(s, y1, x1);
    f.rms_after_m += r.squaredNorm();
    f.normalised_rms += r.dot(s.weight * r);
  }
  for (FlightTargetFit& f : out.targets) {
    if (f.detections == 0) continue;
    f.rms_before_m = std::sqrt(f.rms_before_m / f.detections);
    f.rms_after_m = std::sqrt(f.rms_after_m / f.detections);
    f.normalised_rms = std::sqrt(f.normalised_rms / (2.0 * f.detections));
  }
}

}  // namespace

namespace {

/// The plane's origin: the first detection located with the configuration as it is.
TangentPlane planeOf(const Config& config, const GeoidGrids& grids, const RecordedStreams& streams,
                     const std::vector<Detection>& detections) {
  const Config c = applied(config, thetaOf(config));
  const Geolocator locator(c, grids);
  const PoseTimeline timeline = PoseTimeline::recorded(c, streams, false);
  for (const Detection& d : detections) {
    const Geolocation r = locator.locate(poseGeometry(locator, timeline.at(d.stamp, true)), d.pixel);
    if (r.ok()) return TangentPlane(r.lat_deg, r.lon_deg, r.height_m);
  }
  return TangentPlane();
}

/// Refusals of input that cannot calibrate anything, naming what is missing.
void refuseUnusable(const FlightCalibration& out, std::size_t free_or_landmark, const FlightCalibrationOptions& options) {
  if (out.without_id == out.detections) {
    throw std::invalid_argument("the detections have no ids: a flight calibration needs each target's detections "
                                "(give the detector's ids, or the tracker's track ids as target_id)");
  }
  if (out.without_pose == out.detections) {
    throw std::invalid_argument("none of the " + std::to_string(out.detections) +
                                " detections has a pose: the INS and pod streams do not cover their times");
  }
  if (free_or_landmark > 0) return;
  if (out.targets_too_fast > 0) {
    throw std::invalid_argument(std::to_string(out.targets_too_fast) + " target(s) seen long enough, each moving faster "
                                "than " + fixed(options.max_drift_mps, 1) + " m/s: a flight calibration needs targets "
                                "that are still or drift slowly");
  }
  throw std::invalid_argument("no target was located in " + std::to_string(options.min_detections_per_target) +
                              " images or more (" + std::to_string(out.without_pose) + " of " +
                              std::to_string(out.detections) + " detections without a pose)");
}

}  // namespace

FlightCalibration calibrateFromFlight(const Config& config, const GeoidGrids& grids, const RecordedStreams& streams,
                                      const std::vector<Detection>& detections,
                                      const std::vector<FlightLandmark>& landmarks,
                                      const FlightCalibrationOptions& options) {
  if (detections.size() < 2) {
    throw std::invalid_argument("a flight calibration needs a target's detections over many images: " +
                                std::to_string(detections.size()) + " detection(s) given");
  }
  FlightCalibration out;
  out.detections = detections.size();
  const Theta start = thetaOf(config);
  for (int k = 0; k < kFlightTerms; ++k) out.start[k] = start[k];
  const Problem p{config, grids, streams, detections, planeOf(config, grids, streams, detections), motionOf(streams)};
  std::vector<Geolocation> located;
  const auto y0 = positions(p, start, &located);
  for (std::size_t i = 0; i < detections.size(); ++i) {
    out.without_pose += located[i].status == Status::NoPose;
    out.without_id += detections[i].target_id == kNoDetectorId;
  }
  const std::vector<Group> groups = groupsOf(p, y0, located, landmarks, options, out);
  int free_targets = 0;
  std::vector<Sample> samples = samplesOf(p, groups, located, landmarks, options, out, free_targets);
  // (in time order: the σ's stretches are runs of it)
  std::stable_sort(samples.begin(), samples.end(), [](const Sample& a, const Sample& b) { return a.stamp < b.stamp; });
  refuseUnusable(out, out.targets.size(), options);
  addAngularRates(p, start, samples);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(kFlightTerms + 4 * free_targets);
  x.head<kFlightTerms>() = start;
  const Eigen::VectorXd x_before = targetsOnly(samples, y0, x);
  Fit fit = gaussNewton(p, samples, x_before);
  for (int round = 0; round < 3; ++round) {
    const auto y = positions(p, fit.x.head<kFlightTerms>());
    if (round == 2) {
      out.targets_mixed = excludeMixedTargets(samples, y, fit.x, out.targets.size());
      if (out.targets_mixed == 0) break;
    }
    out.outliers = markOutliers(samples, y, fit.x, options.outlier_sigmas);
    fit = gaussNewton(p, samples, fit.x);
  }
  const auto y1 = positions(p, fit.x.head<kFlightTerms>());
  out.detections_used = fit.normal.count;
  const double dof = std::max(1.0, 2.0 * fit.normal.count - static_cast<double>(fit.x.size()));
  const double scatter = fit.normal.sum / dof;  // 1 when the weights are right
  out.normalised_rms = std::sqrt(scatter);
  for (int k = 0; k < kFlightTerms; ++k) out.value[k] = fit.x[k];
  judge(termCovariance(fit.normal, scatter), options, out);
  describeTargets(samples, y0, x_before, y1, fit.x, out);
  out.by_angular_rate_dps = residualBins(samples, y0, x_before, y1, fit.x, {0, 0.5, 1, 2, 5, 10, 20, 1e9},
                                         &Sample::angular_rate_dps);
  out.by_azimuth_deg = residualBins(samples, y0, x_before, y1, fit.x, {0, 45, 90, 135, 180, 225, 270, 315, 360},
                                    &Sample::azimuth_deg);
  return out;
}

Config withFlightCalibration(Config config, const FlightCalibration& c) {
  Theta t = thetaOf(config);
  for (int k = 0; k < kFlightTerms; ++k) {
    if (c.determined[k]) t[k] = c.value[k];
  }
  const bool filter = config.filter.enabled;
  config = applied(config, t);
  config.filter.enabled = filter;
  if (c.determined[kTermInstallHeading] && c.determined[kTermInstallPitch] && c.determined[kTermInstallRoll]) {
    config.install.sigma_deg = std::array<double, 3>{c.sigma[kTermInstallHeading], c.sigma[kTermInstallPitch],
                                                     c.sigma[kTermInstallRoll]};
  }
  return config;
}

}  // namespace sea_target_geolocation
