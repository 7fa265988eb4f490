#include "sea_target_geolocation/estimation/flight_calibration.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "sea_target_geolocation/estimation/pose_timeline.h"
#include "sea_target_geolocation/geometry/geodesy.h"
#include "sea_target_geolocation/geometry/geolocator.h"

namespace sea_target_geolocation {

const char* flightTermName(int term) {
  static const char* names[kFlightTerms] = {"time_matching.ins_offset_s", "time_matching.pod_offset_s",
                                            "install.heading_deg", "install.pitch_deg", "install.roll_deg"};
  return term >= 0 && term < kFlightTerms ? names[term] : "?";
}

bool FlightCalibration::allDetermined() const {
  return std::all_of(determined.begin(), determined.end(), [](bool d) { return d; });
}

namespace {

using Theta = Eigen::Matrix<double, kFlightTerms, 1>;
// Central differences. For the latencies ±0.1 s, five samples of a 50 Hz stream: the
// recorded attitude's white noise has a steep slope from sample to sample (0.01° in
// 20 ms is 0.7°/s, as fast as a wobble), which a difference over one sample would take
// for motion and fit; over 0.2 s it is a tenth of that, and a manoeuvre of seconds is
// still differentiated to a fraction of a percent. For the angles 0.001°: well inside
// the linear range, far above rounding.
const Theta kStep = (Theta() << 0.1, 0.1, 1e-3, 1e-3, 1e-3).finished();
// A wide prior on each term about the configuration's value: it only holds the
// directions the flight does not see (their σ then stays near it: not determined).
// Latencies beyond 0.2 s are a clock's fault, installations beyond 5° a mounting's.
const Theta kPriorSigma = (Theta() << 0.2, 0.2, 5.0, 5.0, 5.0).finished();
// The largest step of one iteration (the linearisation holds over less).
const Theta kMaxStep = (Theta() << 0.05, 0.05, 1.0, 1.0, 1.0).finished();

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

/// One detection in the fit.
struct Sample {
  std::size_t detection = 0, target = 0;
  double dt = 0.0;                         ///< from its target's mean time
  Eigen::Matrix2d weight = Eigen::Matrix2d::Zero();
  double pod_rate_dps = 0.0, azimuth_deg = 0.0;
  bool inlier = true;
};

/// Where every detection is for the terms @p t (east, north on @p plane); NaN where it
/// is not located. With @p located, the results themselves.
std::vector<Eigen::Vector2d> positions(const Config& base, const GeoidGrids& grids, const RecordedStreams& streams,
                                       const std::vector<Detection>& detections, const Theta& t, const TangentPlane& plane,
                                       std::vector<Geolocation>* located = nullptr) {
  const Config config = applied(base, t);
  const Geolocator locator(config, grids);
  const PoseTimeline timeline = PoseTimeline::recorded(config, streams, false);
  LocateOptions options;
  options.uncertainty = located != nullptr;
  options.ground_range = false;
  std::vector<Eigen::Vector2d> out(detections.size(), Eigen::Vector2d::Constant(NAN));
  if (located) located->assign(detections.size(), Geolocation());
  double stamp = NAN;
  PoseGeometry pose;
  for (std::size_t i = 0; i < detections.size(); ++i) {
    const Detection& d = detections[i];
    if (!(d.stamp == stamp)) {
      stamp = d.stamp;
      pose = poseGeometry(locator, timeline.at(d.stamp, true));
    }
    const Geolocation r = locator.locate(pose, d.pixel, std::nullopt, options, d.range_m);
    if (!r.ok()) continue;
    double e, n, u;
    plane.forward(r.lat_deg, r.lon_deg, r.height_m, e, n, u);
    out[i] = {e, n};
    if (located) (*located)[i] = r;
  }
  return out;
}

/// The detections of targets seen often enough, with their weights: the inverse of
/// the part of each detection's covariance that changes from frame to frame.
std::vector<Sample> samplesOf(const std::vector<Detection>& detections, const std::vector<Geolocation>& located,
                              const FlightCalibrationOptions& options, std::vector<std::int64_t>& target_ids) {
  std::map<std::int64_t, std::vector<std::size_t>> by_target;
  for (std::size_t i = 0; i < detections.size(); ++i) {
    if (located[i].ok() && detections[i].target_id != kNoDetectorId) by_target[detections[i].target_id].push_back(i);
  }
  std::vector<Sample> samples;
  for (const auto& [id, members] : by_target) {
    if (members.size() < options.min_detections_per_target) continue;
    double mean_t = 0.0;
    for (std::size_t i : members) mean_t += detections[i].stamp / members.size();
    for (std::size_t i : members) {
      Sample s;
      s.detection = i;
      s.target = target_ids.size();
      s.dt = detections[i].stamp - mean_t;
      // (a floor of 0.1 m: a detection is not known better than its target's size)
      const Eigen::Matrix2d white = located[i].covariance() - located[i].correlated_covariance;
      s.weight = (white + 0.01 * Eigen::Matrix2d::Identity()).inverse();
      s.azimuth_deg = located[i].rayHeadingDeg();
      samples.push_back(s);
    }
    target_ids.push_back(id);
  }
  return samples;
}

/// The pod's angular rate at each sample's time (the latency's lever), °/s.
void addPodRates(const RecordedStreams& streams, const std::vector<Detection>& detections, std::vector<Sample>& samples) {
  const auto& pod = streams.pod;
  for (Sample& s : samples) {
    const double t = detections[s.detection].stamp;
    const auto after = std::lower_bound(pod.begin(), pod.end(), t, [](const PodSample& p, double x) { return p.stamp < x; });
    if (after == pod.begin() || after == pod.end()) continue;
    const PodSample& a = *(after - 1);
    const PodSample& b = *after;
    if (!(b.stamp > a.stamp)) continue;
    s.pod_rate_dps = std::hypot(wrapDeg180(b.pod.pan_deg - a.pod.pan_deg), b.pod.tilt_deg - a.pod.tilt_deg) / (b.stamp - a.stamp);
  }
}

/// The normal equations of one Gauss-Newton step over the terms and the targets'
/// positions and drifts: H·δ = −g, and the weighted sum of squares.
struct Normal {
  Eigen::MatrixXd h;
  Eigen::VectorXd g;
  double sum = 0.0;
  std::size_t count = 0;
};

/// Each sample's residual against its target's position + drift·dt (@p x holds the
/// targets' four after the terms).
Eigen::Vector2d residualOf(const Sample& s, const std::vector<Eigen::Vector2d>& y, const Eigen::VectorXd& x) {
  const Eigen::Index at = kFlightTerms + 4 * static_cast<Eigen::Index>(s.target);
  return y[s.detection] - x.segment<2>(at) - s.dt * x.segment<2>(at + 2);
}

Normal normalEquations(const std::vector<Sample>& samples, const std::vector<Eigen::Vector2d>& y,
                       const std::array<std::vector<Eigen::Vector2d>, kFlightTerms>& dy, const Eigen::VectorXd& x) {
  Normal n;
  const Eigen::Index p = x.size();
  n.h = Eigen::MatrixXd::Zero(p, p);
  n.g = Eigen::VectorXd::Zero(p);
  Eigen::MatrixXd j(2, p);
  for (const Sample& s : samples) {
    if (!s.inlier || !y[s.detection].allFinite()) continue;
    bool finite = true;
    for (int k = 0; k < kFlightTerms; ++k) finite = finite && dy[k][s.detection].allFinite();
    if (!finite) continue;
    j.setZero();
    for (int k = 0; k < kFlightTerms; ++k) j.col(k) = dy[k][s.detection];
    const Eigen::Index at = kFlightTerms + 4 * static_cast<Eigen::Index>(s.target);
    j.block<2, 2>(0, at) = -Eigen::Matrix2d::Identity();
    j.block<2, 2>(0, at + 2) = -s.dt * Eigen::Matrix2d::Identity();
    const Eigen::Vector2d r = residualOf(s, y, x);
    n.h.noalias() += j.transpose() * s.weight * j;
    n.g.noalias() += j.transpose() * s.weight * r;
    n.sum += r.dot(s.weight * r);
    ++n.count;
  }
  return n;
}

}  // namespace

namespace {

/// The fit: Gauss-Newton from the configuration, the targets' terms solved with it.
struct Fit {
  Eigen::VectorXd x;
  Normal normal;
};

Fit gaussNewton(const Config& config, const GeoidGrids& grids, const RecordedStreams& streams,
                const std::vector<Detection>& detections, const TangentPlane& plane, const std::vector<Sample>& samples,
                Eigen::VectorXd x) {
  Fit fit;
  const Theta prior = thetaOf(config);
  for (int iteration = 0; iteration < 12; ++iteration) {
    const Theta theta = x.head<kFlightTerms>();
    const auto y = positions(config, grids, streams, detections, theta, plane);
    std::array<std::vector<Eigen::Vector2d>, kFlightTerms> dy;
    for (int k = 0; k < kFlightTerms; ++k) {
      Theta plus = theta, minus = theta;
      plus[k] += kStep[k];
      minus[k] -= kStep[k];
      const auto yp = positions(config, grids, streams, detections, plus, plane);
      const auto ym = positions(config, grids, streams, detections, minus, plane);
      dy[k].resize(y.size());
      for (std::size_t i = 0; i < y.size(); ++i) dy[k][i] = (yp[i] - ym[i]) / (2.0 * kStep[k]);
    }
    fit.normal = normalEquations(samples, y, dy, x);
    for (int k = 0; k < kFlightTerms; ++k) {
      const double w = 1.0 / (kPriorSigma[k] * kPriorSigma[k]);
      fit.normal.h(k, k) += w;
      fit.normal.g[k] += w * (x[k] - prior[k]);
    }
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

/// Marks the samples whose normalised residual is beyond the options' robust bound.
std::size_t markOutliers(std::vector<Sample>& samples, const std::vector<Eigen::Vector2d>& y, const Eigen::VectorXd& x,
                         double bound_sigmas) {
  std::vector<double> chi;
  for (const Sample& s : samples) {
    if (y[s.detection].allFinite()) {
      const Eigen::Vector2d r = residualOf(s, y, x);
      chi.push_back(std::sqrt(r.dot(s.weight * r) / 2.0));
    }
  }
  if (chi.empty()) return 0;
  std::vector<double> sorted = chi;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  // The median of √(χ²₂/2) is √(ln 2) ≈ 0.83 for residuals that are as weighted.
  const double scale = std::max(sorted[sorted.size() / 2] / std::sqrt(std::log(2.0)), 1e-9);
  std::size_t outliers = 0, k = 0;
  for (Sample& s : samples) {
    if (!y[s.detection].allFinite()) continue;
    s.inlier = chi[k++] <= bound_sigmas * scale;
    outliers += !s.inlier;
  }
  return outliers;
}

/// Why a term is not determined, and what would determine it.
std::string undetermined(int term, double sigma, const Eigen::Matrix<double, kFlightTerms, kFlightTerms>& corr,
                         double max_correlation) {
  int partner = -1;
  for (int l = 0; l < kFlightTerms; ++l) {
    if (l != term && std::abs(corr(term, l)) > max_correlation && (partner < 0 || std::abs(corr(term, l)) > std::abs(corr(term, partner)))) {
      partner = l;
    }
  }
  std::string why = std::string(flightTermName(term)) + ": σ " + std::to_string(sigma) +
                    (partner >= 0 ? std::string(", correlated ") + std::to_string(corr(term, partner)) + " with " +
                                        flightTermName(partner)
                                  : std::string());
  switch (term) {
    case kTermInsOffset:
      return why + ": the platform's attitude changed too little or too steadily (a hover, a constant-rate turn); "
                   "fly a wobble or S-turns";
    case kTermPodOffset:
      return why + ": the pod hardly turned; slew it across the targets (10°/s or more)";
    case kTermInstallHeading:
      return why + ": the targets were seen from too few directions (or a steady turn mimics a latency); "
                   "fly an orbit around them";
    default:
      return why + ": the targets were seen from too few directions; fly an orbit around them";
  }
}

}  // namespace

namespace {

/// Residual RMS per bin of @p value (before and after), in @p edges.
std::vector<FlightResidualBin> residualBins(const std::vector<Sample>& samples, const std::vector<Eigen::Vector2d>& before,
                                            const Eigen::VectorXd& x_before, const std::vector<Eigen::Vector2d>& after,
                                            const Eigen::VectorXd& x_after, const std::vector<double>& edges,
                                            double Sample::*value) {
  std::vector<FlightResidualBin> bins;
  for (std::size_t b = 0; b + 1 < edges.size(); ++b) bins.push_back({edges[b], edges[b + 1], 0, 0.0, 0.0});
  for (const Sample& s : samples) {
    if (!s.inlier || !before[s.detection].allFinite() || !after[s.detection].allFinite()) continue;
    for (FlightResidualBin& bin : bins) {
      if (s.*value >= bin.from && s.*value < bin.to) {
        ++bin.count;
        bin.rms_before_m += residualOf(s, before, x_before).squaredNorm();
        bin.rms_after_m += residualOf(s, after, x_after).squaredNorm();
      }
    }
  }
  for (FlightResidualBin& bin : bins) {
    if (bin.count == 0) continue;
    bin.rms_before_m = std::sqrt(bin.rms_before_m / bin.count);
    bin.rms_after_m = std::sqrt(bin.rms_after_m / bin.count);
  }
  return bins;
}

/// The targets' positions and drifts for fixed terms (one linear solve): the "before".
Eigen::VectorXd targetsOnly(const std::vector<Sample>& samples, const std::vector<Eigen::Vector2d>& y, Eigen::VectorXd x) {
  std::array<std::vector<Eigen::Vector2d>, kFlightTerms> zero;
  for (auto& column : zero) column.assign(y.size(), Eigen::Vector2d::Zero());
  const Normal n = normalEquations(samples, y, zero, x);
  const Eigen::Index k = kFlightTerms;
  const Eigen::Index m = x.size() - k;
  const Eigen::VectorXd delta = n.h.bottomRightCorner(m, m).ldlt().solve(-n.g.tail(m));
  if (delta.allFinite()) x.tail(m) += delta;
  return x;
}

}  // namespace

FlightCalibration calibrateFromFlight(const Config& config, const GeoidGrids& grids, const RecordedStreams& streams,
                                      const std::vector<Detection>& detections, const FlightCalibrationOptions& options) {
  if (detections.size() < 2) throw std::invalid_argument("a flight calibration needs detections: " + std::to_string(detections.size()) + " given");
  FlightCalibration out;
  const Theta start = thetaOf(config);
  for (int k = 0; k < kFlightTerms; ++k) out.start[k] = start[k];
  std::vector<Geolocation> located;
  // The common plane: at the first located detection (targets within tens of km).
  TangentPlane plane;
  {
    const Config c = applied(config, start);
    const Geolocator locator(c, grids);
    const PoseTimeline timeline = PoseTimeline::recorded(c, streams, false);
    for (const Detection& d : detections) {
      const Geolocation r = locator.locate(poseGeometry(locator, timeline.at(d.stamp, true)), d.pixel);
      if (r.ok()) {
        plane = TangentPlane(r.lat_deg, r.lon_deg, r.height_m);
        break;
      }
    }
  }
  const auto y0 = positions(config, grids, streams, detections, start, plane, &located);
  for (std::size_t i = 0; i < detections.size(); ++i) {
    out.without_pose += located[i].status == Status::NoPose;
    out.without_id += detections[i].target_id == kNoDetectorId;
  }
  if (out.without_id == detections.size()) {
    throw std::invalid_argument("the detections have no ids: a flight calibration needs each target's detections "
                                "(give the detector's ids, or the tracker's track_id as target_id)");
  }
  std::vector<std::int64_t> ids;
  std::vector<Sample> samples = samplesOf(detections, located, options, ids);
  if (ids.empty()) {
    throw std::invalid_argument("no target was located in " + std::to_string(options.min_detections_per_target) +
                                " images or more (" + std::to_string(out.without_pose) + " detections without a pose)");
  }
  addPodRates(streams, detections, samples);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(kFlightTerms + 4 * static_cast<Eigen::Index>(ids.size()));
  x.head<kFlightTerms>() = start;
  const Eigen::VectorXd x_before = targetsOnly(samples, y0, x);
  Fit fit = gaussNewton(config, grids, streams, detections, plane, samples, x_before);
  for (int round = 0; round < 2; ++round) {
    out.outliers = markOutliers(samples, positions(config, grids, streams, detections, fit.x.head<kFlightTerms>(), plane),
                                fit.x, options.outlier_sigmas);
    fit = gaussNewton(config, grids, streams, detections, plane, samples, fit.x);
  }
  const auto y1 = positions(config, grids, streams, detections, fit.x.head<kFlightTerms>(), plane);
  out.detections_used = fit.normal.count;
  const double dof = std::max(1.0, 2.0 * fit.normal.count - static_cast<double>(fit.x.size()));
  const double scatter = fit.normal.sum / dof;  // 1 when the weights are right
  out.normalised_rms = std::sqrt(scatter);
  const Eigen::MatrixXd covariance = fit.normal.h.inverse() * std::max(1.0, scatter);
  for (int k = 0; k < kFlightTerms; ++k) {
    out.value[k] = fit.x[k];
    out.sigma[k] = std::sqrt(std::max(0.0, covariance(k, k)));
  }
  for (int k = 0; k < kFlightTerms; ++k) {
    for (int l = 0; l < kFlightTerms; ++l) out.correlation(k, l) = covariance(k, l) / (out.sigma[k] * out.sigma[l]);
  }
  for (int k = 0; k < kFlightTerms; ++k) {
    const double limit = k <= kTermPodOffset ? options.max_sigma_offset_s : options.max_sigma_angle_deg;
    bool correlated = false;
    for (int l = 0; l < kFlightTerms; ++l) correlated = correlated || (l != k && std::abs(out.correlation(k, l)) > options.max_correlation);
    out.determined[k] = std::isfinite(out.sigma[k]) && out.sigma[k] <= limit && !correlated;
    if (!out.determined[k]) out.why_not[k] = undetermined(k, out.sigma[k], out.correlation, options.max_correlation);
  }
  for (std::size_t t = 0; t < ids.size(); ++t) {
    FlightTargetFit f{ids[t], 0, 0.0, 0.0};
    for (const Sample& s : samples) {
      if (s.target != t || !s.inlier || !y0[s.detection].allFinite() || !y1[s.detection].allFinite()) continue;
      ++f.detections;
      f.rms_before_m += residualOf(s, y0, x_before).squaredNorm();
      f.rms_after_m += residualOf(s, y1, fit.x).squaredNorm();
    }
    if (f.detections) f.rms_before_m = std::sqrt(f.rms_before_m / f.detections), f.rms_after_m = std::sqrt(f.rms_after_m / f.detections);
    out.targets.push_back(f);
  }
  out.by_pod_rate_dps = residualBins(samples, y0, x_before, y1, fit.x, {0, 1, 2, 5, 10, 20, 1e9}, &Sample::pod_rate_dps);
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
  return config;
}

}  // namespace sea_target_geolocation
