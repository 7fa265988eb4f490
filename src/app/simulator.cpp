#include "sea_target_geolocation/app/simulator.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numeric>
#include <optional>
#include <set>
#include <random>

#include "sea_target_geolocation/geometry/geolocator.h"
#include "sea_target_geolocation/geometry/gimbal.h"
#include "sea_target_geolocation/io/klv_streams.h"
#include "sea_target_geolocation/io/lcm_log.h"
#include "sea_target_geolocation/core/numbers.h"
#include "sea_target_geolocation/io/output_file.h"
#include "sea_target_geolocation/estimation/pose_timeline.h"
#include "sea_target_geolocation/io/stream_csv.h"
#include "sea_target_geolocation/geometry/surface.h"
#include "sea_target_geolocation/io/truth.h"
#include "sea_target_geolocation/io/config_yaml.h"
#include "sea_target_geolocation/io/geoid_files.h"

namespace sea_target_geolocation {

namespace {

/// Platform truth at time t since the start.
InsPose platformAt(const Scenario& s, const TangentPlane& origin, double t) {
  double east = 0, north = 0, heading = s.course_deg;
  if (s.path == "orbit") {
    // Clockwise seen from above, starting due south of the origin... heading east→
    const double omega = s.speed_mps / s.radius_m;
    const double bearing = kPi + omega * t;  // from the origin to the platform
    east = s.radius_m * std::sin(bearing);
    north = s.radius_m * std::cos(bearing);
    heading = rad2deg(bearing) + 90.0;
  } else if (s.path == "line") {
    const double along = (t - s.duration_s / 2) * s.speed_mps;
    east = along * std::sin(deg2rad(s.course_deg));
    north = along * std::cos(deg2rad(s.course_deg));
  }
  const double phase = 2 * kPi * t / s.wobble_period_s;
  InsPose p;
  double h;
  origin.reverse(east, north, 0.0, p.lat_deg, p.lon_deg, h);
  p.height_m = s.height_m;
  p.heading_deg = wrapDeg360(heading + s.wobble_heading_deg * std::sin(phase));
  p.pitch_deg = s.wobble_pitch_deg * std::sin(phase + 1.0);
  p.roll_deg = s.wobble_roll_deg * std::sin(phase + 2.0);
  return p;
}

/// Sample times k/rate + jitter over the run, sorted.
std::vector<double> sampleTimes(double rate, double duration, double jitter, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-jitter, jitter);
  std::vector<double> times;
  const auto n = static_cast<std::size_t>(std::floor(duration * rate));
  for (std::size_t k = 0; k <= n; ++k) times.push_back(k / rate + (jitter > 0 ? u(rng) : 0.0));
  std::sort(times.begin(), times.end());
  return times;
}

/// Bias + random walk + white noise on one angle, sampled at increasing times.
class AngleError {
 public:
  AngleError(const AngleNoise& noise, std::uint64_t seed) : noise_(noise), rng_(seed) {}
  double at(double t) {
    std::normal_distribution<double> n;
    if (noise_.random_walk_deg_per_sqrt_s > 0 && t > last_) walk_ += noise_.random_walk_deg_per_sqrt_s * std::sqrt(t - last_) * n(rng_);
    last_ = t;
    return noise_.bias_deg + walk_ + (noise_.white_deg > 0 ? noise_.white_deg * n(rng_) : 0.0);
  }

 private:
  AngleNoise noise_;
  std::mt19937_64 rng_;
  double walk_ = 0.0, last_ = 0.0;
};

}  // namespace

namespace {

/**
 * @brief One simulated flight, stream by stream. The random streams are independent
 * and seeded in a fixed order, so that changing one rate does not reshuffle the noise
 * of another stream.
 */
/// The ids a simulated detector gives its detections (Scenario::Detector::ids).
class DetectorIds {
 public:
  explicit DetectorIds(std::string mode) : mode_(std::move(mode)) {}
  struct Labelled {
    Pixel pixel;
    std::int64_t id;
    std::optional<std::int64_t> object;  ///< the truth target; nothing for clutter
  };
  /// One image's detections (pixel, truth target) with their ids, in the detector's order.
  std::vector<Labelled> label(const std::vector<std::pair<Pixel, std::optional<std::int64_t>>>& image,
                              std::mt19937_64& rng) {
    std::vector<Labelled> out;
    ++image_;
    if (mode_ == "per_image") {
      // Box numbers of this image only, listed in their order: nothing says which is which.
      std::vector<std::int64_t> ids(image.size());
      std::iota(ids.begin(), ids.end(), std::int64_t{0});
      std::shuffle(ids.begin(), ids.end(), rng);
      for (std::size_t k = 0; k < image.size(); ++k) out.push_back({image[k].first, ids[k], image[k].second});
      std::sort(out.begin(), out.end(), [](const Labelled& a, const Labelled& b) { return a.id < b.id; });
      return out;
    }
    for (const auto& [pixel, object] : image) {
      if (mode_ == "recycled") {
        out.push_back({pixel, object ? held(*object) : freeId(), object});
      } else {
        out.push_back({pixel, object ? *object : kFirstClutterId + clutter_++, object});
      }
    }
    return out;
  }

 private:
  // persistent: each false alarm an id of its own, far from the targets'.
  static constexpr std::int64_t kFirstClutterId = 1000000000;
  // recycled: a target unseen this many images loses its id (an image tracker's coasting).
  static constexpr std::uint64_t kForgetAfterImages = 15;
  /// The id a target keeps while in view; a new (the smallest free) one after it was gone.
  std::int64_t held(std::int64_t object) {
    auto found = ids_.find(object);
    if (found == ids_.end() || image_ - found->second.second > kForgetAfterImages) {
      const std::int64_t id = freeId();
      found = ids_.insert_or_assign(object, std::make_pair(id, image_)).first;
    }
    found->second.second = image_;
    return found->second.first;
  }
  /// The smallest id no target in view holds (nor one already given in this image).
  std::int64_t freeId() {
    std::set<std::int64_t> used;
    for (const auto& [object, held] : ids_) {
      if (image_ - held.second <= kForgetAfterImages) used.insert(held.first);
    }
    std::int64_t id = 1;
    while (used.count(id) || given_.count({image_, id})) ++id;
    given_.insert({image_, id});
    while (!given_.empty() && given_.begin()->first < image_) given_.erase(given_.begin());
    return id;
  }
  std::string mode_;
  std::uint64_t image_ = 0;
  std::int64_t clutter_ = 0;
  std::map<std::int64_t, std::pair<std::int64_t, std::uint64_t>> ids_;  ///< target → (id, last image seen)
  std::set<std::pair<std::uint64_t, std::int64_t>> given_;               ///< ids given in the current image
};

class FlightSimulator {
 public:
  explicit FlightSimulator(const Scenario& s)
      : s_(s),
        drawn_(budgetedErrors(s)),
        origin_(s.origin_lat_deg, s.origin_lon_deg, 0.0),
        surface_(makeGeoidModel(s.config.surface.model), s.config.surface.offset_m + drawn_.surface_m),
        truth_config_(asBuilt(s, drawn_)),
        truth_locator_(truth_config_, loadGeoidGrids(truth_config_)),
        remounted_config_(asBuilt(s, drawn_, true)),
        seeder_(s.seed),
        time_rng_(seeder_()),
        drop_rng_(seeder_()),
        position_rng_(seeder_()),
        pixel_rng_(seeder_()),
        e_heading_(s.heading, seeder_()),
        e_pitch_(s.pitch, seeder_()),
        e_roll_(s.roll, seeder_()),
        e_pan_(s.pan, seeder_()),
        e_tilt_(s.tilt, seeder_()),
        detector_rng_(seeder_()),
        range_rng_(seeder_()) {
    if (std::isfinite(s.change.at_s)) remounted_.emplace(remounted_config_, loadGeoidGrids(remounted_config_));
    tracked_ = &s.targets.front();
    for (const auto& t : s.targets) {
      if (t.id == s.track_target) tracked_ = &t;
    }
    const InsPose p0 = platformAt(s_, origin_, 0.0);
    scan_centre_pan_ = podAnglesToward(truth_config_, p0, directionTo(p0, targetAt(*tracked_, 0.0)), s.focal_mm).pan_deg;
  }

  void ins(std::vector<InsSample>& out);
  void pod(std::vector<PodSample>& out);
  void detections(std::vector<Detection>& out, std::vector<DetectionObject>& objects);
  void truth(TruthTable& out) const;

 private:
  /// False alarms: Poisson in number, uniform over the image (located like any pixel).
  void addClutter(std::vector<std::pair<Pixel, std::optional<std::int64_t>>>& image);
  /// The installation as built: the nominal one off by the misalignment (the
  /// processing is told only the nominal one); @p remounted: after the change.
  static Config asBuilt(const Scenario& s, const BudgetedErrors& drawn, bool remounted = false) {
    Config c = s.config;
    for (int k = 0; k < 3; ++k) {
      const double off = s.install_misalignment_deg[k] + drawn.install_deg[k] + (remounted ? s.change.install_deg[k] : 0.0);
      (k == 0 ? c.install.heading_deg : k == 1 ? c.install.pitch_deg : c.install.roll_deg) += off;
    }
    c.atmosphere.refraction_k = s.refraction_k + drawn.refraction_k;
    return c;
  }
  bool changed(double t) const { return t >= s_.change.at_s; }
  /// The true geometry at time t: before or after the change.
  const Geolocator& truthAt(double t) const { return changed(t) && remounted_ ? *remounted_ : truth_locator_; }
  const Config& asBuiltAt(double t) const { return changed(t) ? remounted_config_ : truth_config_; }
  double insLatency(double t) const {
    return changed(t) ? s_.change.ins_latency_s.value_or(s_.ins_latency_s) : s_.ins_latency_s;
  }
  double podLatency(double t) const {
    return changed(t) ? s_.change.pod_latency_s.value_or(s_.pod_latency_s) : s_.pod_latency_s;
  }
  GeodeticPoint targetAt(const SimTarget& target, double t) const {
    GeodeticPoint p;
    double h;
    origin_.reverse(target.east_m + target.velocity_east_mps * t, target.north_m + target.velocity_north_mps * t, 0.0,
                    p.lat_deg, p.lon_deg, h);
    p.height_m = surface_.height(p.lat_deg, p.lon_deg);
    return p;
  }
  /// Where the line of sight leaves @p from to reach @p to (bent by the scenario's air).
  Eigen::Vector3d directionTo(const InsPose& from, const GeodeticPoint& to) const {
    const TangentPlane local(from.lat_deg, from.lon_deg, from.height_m);
    Eigen::Vector3d enu;
    local.forward(to.lat_deg, to.lon_deg, to.height_m, enu.x(), enu.y(), enu.z());
    return truth_locator_.departureEnu(enu);
  }
  /// The pod's true angles at time t: toward the tracked target, or a scan (a triangle
  /// wave in pan at the scan rate, tilt toward the tracked target).
  PodAngles podAt(const InsPose& platform, double t) const {
    // (a remounted pod still holds its target: its tracker looks at the image)
    PodAngles pod = podAnglesToward(asBuiltAt(t), platform, directionTo(platform, targetAt(*tracked_, t)), s_.focal_mm);
    // The roll turns the image about the optical axis: the pointing is unchanged.
    pod.roll_deg = s_.gimbal_roll_deg * std::sin(2 * kPi * t / s_.gimbal_roll_period_s);
    if (s_.pod_mode == "track") return pod;
    const double period = 4.0 * s_.scan_half_width_deg / s_.scan_rate_dps;
    const double phase = std::fmod(t, period) / period;
    const double triangle = phase < 0.5 ? 4 * phase - 1 : 3 - 4 * phase;
    pod.pan_deg = wrapDeg180(scan_centre_pan_ + s_.scan_half_width_deg * triangle);
    return pod;
  }

  const Scenario& s_;
  const BudgetedErrors drawn_;
  const TangentPlane origin_;
  const SurfaceModel surface_;
  const Config truth_config_;
  const Geolocator truth_locator_;
  const Config remounted_config_;            ///< after the scenario's change
  std::optional<Geolocator> remounted_;      ///< (only when there is one)
  std::mt19937_64 seeder_;
  std::mt19937_64 time_rng_, drop_rng_, position_rng_, pixel_rng_;
  AngleError e_heading_, e_pitch_, e_roll_, e_pan_, e_tilt_;
  std::mt19937_64 detector_rng_;  ///< (seeded after the others: the streams above are those of flights before the detector block)
  std::mt19937_64 range_rng_;     ///< the rangefinder's noise (seeded last, for the same reason)
  std::normal_distribution<double> range_normal_;  ///< its own: normal_ keeps a spare draw of the pixel stream
  std::uniform_real_distribution<double> u01_{0, 1};
  std::normal_distribution<double> normal_;  ///< one for positions and pixels (it keeps a spare draw)
  const SimTarget* tracked_ = nullptr;
  double scan_centre_pan_ = 0.0;
};

void FlightSimulator::ins(std::vector<InsSample>& out) {
  for (double t : sampleTimes(s_.ins_hz, s_.duration_s, s_.jitter_s, time_rng_)) {
    InsPose p = platformAt(s_, origin_, t);
    const double de = s_.position_sigma_m * normal_(position_rng_), dn = s_.position_sigma_m * normal_(position_rng_);
    const double dh = s_.height_sigma_m * normal_(position_rng_);
    const double noise_heading = e_heading_.at(t), noise_pitch = e_pitch_.at(t), noise_roll = e_roll_.at(t);
    if (u01_(drop_rng_) < s_.ins_dropout) continue;
    const TangentPlane here(p.lat_deg, p.lon_deg, p.height_m);
    here.reverse(de, dn, dh, p.lat_deg, p.lon_deg, p.height_m);
    p.heading_deg = wrapDeg360(p.heading_deg + noise_heading);
    p.pitch_deg += noise_pitch;
    p.roll_deg += noise_roll;
    out.push_back({s_.start_stamp + t + insLatency(t), p});
  }
}

void FlightSimulator::pod(std::vector<PodSample>& out) {
  for (double t : sampleTimes(s_.pod_hz, s_.duration_s, s_.jitter_s, time_rng_)) {
    PodAngles pod = podAt(platformAt(s_, origin_, t), t);
    const double noise_pan = e_pan_.at(t), noise_tilt = e_tilt_.at(t);
    if (u01_(drop_rng_) < s_.pod_dropout) continue;
    pod.pan_deg = wrapDeg180(pod.pan_deg + noise_pan);
    pod.tilt_deg += noise_tilt;
    out.push_back({s_.start_stamp + t + podLatency(t), pod});
  }
}

void FlightSimulator::detections(std::vector<Detection>& out, std::vector<DetectionObject>& objects) {
  std::int64_t frame = 0;
  LocateOptions position_only;
  position_only.uncertainty = false;
  position_only.ground_range = false;
  DetectorIds ids(s_.detector.ids);
  std::vector<std::pair<Pixel, std::optional<std::int64_t>>> image;  // pixel, target (nothing: clutter)
  std::map<std::int64_t, double> ranges;                               // target → its laser range in this image
  for (double t : sampleTimes(s_.image_hz, s_.duration_s, s_.jitter_s, time_rng_)) {
    const InsPose platform = platformAt(s_, origin_, t);
    const Geolocator& truth = truthAt(t);
    const PoseGeometry pose = truth.prepare(platform, podAt(platform, t));
    ++frame;
    image.clear();
    ranges.clear();
    for (const auto& target : s_.targets) {
      const GeodeticPoint where = targetAt(target, t);
      Eigen::Vector3d ecef;
      ecefFromGeodetic(where.lat_deg, where.lon_deg, where.height_m, ecef);
      const auto pixel = truth.project(pose, ecef);
      const double du = s_.pixel_sigma_px * normal_(pixel_rng_), dv = s_.pixel_sigma_px * normal_(pixel_rng_);
      const bool dropped = u01_(drop_rng_) < s_.detection_dropout;
      if (!pixel || !truth.camera().contains(*pixel)) continue;
      // Seen only if the line of sight reaches this target first (not beyond the horizon).
      const Geolocation seen = truth.locate(pose, *pixel, where.height_m, position_only);
      if (!seen.ok() || (seen.ecef - ecef).norm() > 1.0) continue;
      const Pixel noisy{pixel->u + du, pixel->v + dv};
      if (dropped || !truth.camera().contains(noisy)) continue;
      if (s_.detector.p_detect < 1.0 && u01_(detector_rng_) >= s_.detector.p_detect) continue;
      image.push_back({noisy, target.id});
      if (s_.rangefinder.enabled && (s_.rangefinder.targets == "all" || &target == tracked_)) {
        // Along the line of sight: the arc's length, longer than the chord by s³κ²/24
        // (0.1 mm at 20 km), as a pod's rangefinder measures it.
        ranges[target.id] = (ecef - pose.ecef).norm() + s_.rangefinder.sigma_m * range_normal_(range_rng_);
      }
    }
    addClutter(image);
    for (const DetectorIds::Labelled& d : ids.label(image, detector_rng_)) {
      const auto range = d.object ? ranges.find(*d.object) : ranges.end();
      out.push_back({s_.start_stamp + t, frame, d.id, d.pixel,
                     range != ranges.end() ? std::optional<double>(range->second) : std::nullopt});
      objects.push_back({frame, d.id, d.object});
    }
  }
}

void FlightSimulator::addClutter(std::vector<std::pair<Pixel, std::optional<std::int64_t>>>& image) {
  if (!(s_.detector.clutter_per_image > 0.0)) return;
  std::poisson_distribution<int> count(s_.detector.clutter_per_image);
  const CameraConfig& camera = truth_locator_.camera().config();
  std::uniform_real_distribution<double> u(0.0, camera.width_px), v(0.0, camera.height_px);
  for (int k = count(detector_rng_); k > 0; --k) {
    const double pu = u(detector_rng_), pv = v(detector_rng_);
    image.push_back({Pixel{pu, pv}, std::nullopt});
  }
}

void FlightSimulator::truth(TruthTable& out) const {
  for (const auto& target : s_.targets) {
    const bool moving = target.velocity_east_mps != 0.0 || target.velocity_north_mps != 0.0;
    if (!moving) {
      out.add(target.id, std::nullopt, targetAt(target, 0.0));
      continue;
    }
    // Past the end by a second so the last images (with jitter) have truth too.
    for (double t = 0.0; t <= s_.duration_s + 1.0; t += 0.5) out.add(target.id, s_.start_stamp + t, targetAt(target, t));
  }
  out.finish();
}

/// Rounds every sample to what the files keep, so every output format carries the
/// same numbers.
void quantizeToFiles(Simulation& sim) {
  namespace q = precision;
  for (auto& x : sim.ins) {
    x.stamp = quantize(x.stamp, q::kStamp);
    InsPose& p = x.pose;
    p.lat_deg = quantize(p.lat_deg, q::kLatLon);
    p.lon_deg = quantize(p.lon_deg, q::kLatLon);
    p.height_m = quantize(p.height_m, q::kHeight);
    p.heading_deg = quantize(p.heading_deg, q::kAngle);
    p.pitch_deg = quantize(p.pitch_deg, q::kAngle);
    p.roll_deg = quantize(p.roll_deg, q::kAngle);
  }
  for (auto& x : sim.pod) {
    x.stamp = quantize(x.stamp, q::kStamp);
    x.pod.pan_deg = quantize(x.pod.pan_deg, q::kAngle);
    x.pod.tilt_deg = quantize(x.pod.tilt_deg, q::kAngle);
    x.pod.focal_mm = quantize(x.pod.focal_mm, q::kFocal);
    x.pod.roll_deg = quantize(x.pod.roll_deg, q::kAngle);
  }
  for (auto& d : sim.detections) {
    d.stamp = quantize(d.stamp, q::kStamp);
    d.pixel.u = quantize(d.pixel.u, q::kPixel);
    d.pixel.v = quantize(d.pixel.v, q::kPixel);
    if (d.range_m) d.range_m = quantize(*d.range_m, q::kHeight);
  }
}

}  // namespace

BudgetedErrors budgetedErrors(const Scenario& s) {
  BudgetedErrors e;
  if (!s.draw_budgeted_errors) return e;
  std::mt19937_64 rng(s.seed ^ 0x6275646765747321ULL);
  std::normal_distribution<double> n01;
  const SigmaConfig& sigmas = s.config.sigmas;
  for (int k = 0; k < 3; ++k) {
    e.install_deg[k] = (s.config.install.sigma_deg ? (*s.config.install.sigma_deg)[k] : sigmas.install_deg) * n01(rng);
  }
  e.surface_m = sigmas.surface_m * n01(rng);
  e.refraction_k = sigmas.refraction_k * n01(rng);
  return e;
}

Simulation simulate(const Scenario& s) {
  Simulation out;
  if (s.draw_budgeted_errors) out.drawn = budgetedErrors(s);
  FlightSimulator flight(s);
  flight.ins(out.ins);
  flight.pod(out.pod);
  flight.detections(out.detections, out.objects);
  flight.truth(out.truth);
  quantizeToFiles(out);
  out.config = s.config;
  out.video = s.video;
  // Latency is known to whoever processes the flight (unless the scenario says it is
  // not: a flight to calibrate from): compensate it.
  if (s.latency_known) {
    out.config.time_matching.ins_offset_s = 0.0 - s.ins_latency_s + 0.0;
    out.config.time_matching.pod_offset_s = 0.0 - s.pod_latency_s + 0.0;
  }
  return out;
}

void writeKlvFiles(const Simulation& sim, const std::string& dir) {
  // One packet per image, with the pose the CSV run matches to it (the files' own
  // samples, interpolated), so that KLV → process differs from CSV → process only by
  // the standard's quantisation.
  RecordedStreams streams;
  streams.ins = sim.ins;
  streams.pod = sim.pod;
  const PoseTimeline timeline = PoseTimeline::recorded(sim.config, streams, false);
  const Geolocator locator(sim.config, loadGeoidGrids(sim.config));
  std::vector<std::vector<std::uint8_t>> packets;
  std::vector<double> stamps;
  std::vector<std::size_t> first_detection;  ///< per packet: its image's first detection
  std::string raw;
  const CameraConfig& camera = sim.config.camera;
  for (std::size_t i = 0; i < sim.detections.size(); ++i) {
    const Detection& d = sim.detections[i];
    if (!stamps.empty() && d.stamp == stamps.back()) continue;
    const ImagePose pose = timeline.at(d.stamp, true);
    if (!pose.ok() || !pose.platform) continue;
    klv::UasPacket packet = klvPacketOf(sim.config, locator, d.stamp, *pose.platform, pose.pod);
    // A pod with a rangefinder reports what its beam hit as the slant range (tag 21):
    // the range of this image's detection at the image centre, if one was ranged.
    for (std::size_t j = i; j < sim.detections.size() && sim.detections[j].stamp == d.stamp; ++j) {
      const Detection& c = sim.detections[j];
      const double off_mm = std::hypot((c.pixel.u - camera.principalU()) * camera.pixel_pitch_mm[0],
                                       (c.pixel.v - camera.principalV()) * camera.pixel_pitch_mm[1]);
      if (c.range_m && off_mm <= kLaserBeam_rad * pose.pod.focal_mm) packet.slant_range_m = *c.range_m;
    }
    packets.push_back(klv::encode(packet));
    stamps.push_back(d.stamp);
    first_detection.push_back(i);
    raw.append(reinterpret_cast<const char*>(packets.back().data()), packets.back().size());
  }
  writeFileAtomically(dir + "/flight.klv", raw);
  if (!sim.video) {
    klv::writeTransportStream(dir + "/flight.ts", packets, stamps);
    return;
  }
  klv::VideoTrack video;
  video.width = camera.width_px;
  video.height = camera.height_px;
  video.nominal_hz = stamps.size() > 1 ? (stamps.size() - 1) / (stamps.back() - stamps.front()) : 30.0;
  std::vector<Detection> seen;
  video.draw = [&](std::size_t k, std::vector<std::uint8_t>& luma) {
    seen.clear();
    for (std::size_t j = first_detection[k]; j < sim.detections.size() && sim.detections[j].stamp == stamps[k]; ++j) {
      seen.push_back(sim.detections[j]);
    }
    syntheticPicture(camera, seen, luma);
  };
  klv::writeTransportStream(dir + "/flight.ts", packets, stamps, &video);
}

void syntheticPicture(const CameraConfig& camera, const std::vector<Detection>& detections, std::vector<std::uint8_t>& luma) {
  const int w = camera.width_px, h = camera.height_px;
  luma.assign(static_cast<std::size_t>(w) * h, kSeaLuma);
  for (const Detection& d : detections) {
    // A spot of Gaussian profile (σ = radius/2) centred on (u, v); picture column x spans
    // u ∈ [x, x + 1), so that the principal point W/2 is the picture's centre.
    const double cu = d.pixel.u, cv = d.pixel.v, sigma = kSpotRadius_px / 2.0;
    for (int y = static_cast<int>(std::floor(cv)) - kSpotRadius_px; y <= static_cast<int>(std::floor(cv)) + kSpotRadius_px; ++y) {
      for (int x = static_cast<int>(std::floor(cu)) - kSpotRadius_px; x <= static_cast<int>(std::floor(cu)) + kSpotRadius_px; ++x) {
        if (x < 0 || y < 0 || x >= w || y >= h) continue;
        const double r2 = (x + 0.5 - cu) * (x + 0.5 - cu) + (y + 0.5 - cv) * (y + 0.5 - cv);
        const double level = kSeaLuma + (kSpotLuma - kSeaLuma) * std::exp(-r2 / (2 * sigma * sigma));
        std::uint8_t& at = luma[static_cast<std::size_t>(y) * w + x];
        at = std::max(at, static_cast<std::uint8_t>(std::lround(level)));
      }
    }
  }
}

const std::vector<std::string>& simulationFileNames() {
  static const std::vector<std::string> names{"ins.csv",     "pod.csv",    "detections.csv", "truth.csv",  "flight.lcmlog",
                                              "flight.klv",  "flight.ts",  "config.yaml",    "flight.bag",
                                              "truth_detections.csv"};
  return names;
}

void writeSimulationFiles(const Simulation& sim, const std::string& dir) {
  writeInsCsv(dir + "/ins.csv", sim.ins);
  writePodCsv(dir + "/pod.csv", sim.pod);
  writeDetectionsCsv(dir + "/detections.csv", sim.detections);
  writeTruthCsv(dir + "/truth.csv", sim.truth);
  writeTruthDetectionsCsv(dir + "/truth_detections.csv", sim.objects);
  writeLcmLog(dir + "/flight.lcmlog", sim.ins, sim.pod, sim.detections);
  writeKlvFiles(sim, dir);
  writeFileAtomically(dir + "/config.yaml",
                      "# Written by seageo simulate: the nominal configuration to process this flight with.\n" +
                          configToYaml(sim.config));
}

}  // namespace sea_target_geolocation
