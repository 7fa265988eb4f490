#include "sea_target_geolocation/io/klv_streams.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "sea_target_geolocation/core/distribution.h"
#include "sea_target_geolocation/core/numbers.h"
#include "sea_target_geolocation/core/timeline.h"
#include "sea_target_geolocation/geometry/chain.h"
#include "sea_target_geolocation/geometry/rotations.h"
#include "sea_target_geolocation/io/stream_csv.h"
#include "sea_target_geolocation/geometry/surface.h"
#include "sea_target_geolocation/io/geoid_files.h"

namespace sea_target_geolocation {

void applyKlvConventions(Config& config) {
  // The standard's installation is the identity; a producer's boresight error (klv.*,
  // from a flight calibration) goes on top.
  config.install.heading_deg = config.klv.heading_deg;
  config.install.pitch_deg = config.klv.pitch_deg;
  config.install.roll_deg = config.klv.roll_deg;
  config.pod.pan = -1.0;  // relative azimuth: clockwise
  config.pod.tilt = +1.0;
  config.pod.roll = +1.0;
  config.ins_height_reference = HeightReference::Ellipsoid;
  // A packet's pose belongs to its own time stamp, the video's clock: no stream
  // offsets (those of a configuration describe separate INS and pod logs).
  // (klv.*: a producer's latencies, from a flight calibration; 0 by default)
  config.time_matching.ins_offset_s = config.klv.ins_offset_s;
  config.time_matching.pod_offset_s = config.klv.pod_offset_s;
}

namespace {

/// The detections of the CSV beside the KLV's samples.
/// The detections CSV with, under --klv-range, each packet's slant range (tag 21) given
/// to the detections its laser beam holds (within kLaserBeam_rad of the image centre).
class KlvRangedDetections : public DetectionSource {
 public:
  KlvRangedDetections(const std::string& path, const KlvInput& input, const CameraConfig& camera)
      : csv_(path), input_(input), camera_(camera) {}
  const DetectionRecord* next() override {
    const DetectionRecord* r = csv_.next();
    if (!r || !r->parsed() || r->detection.range_m) return r;
    const KlvProducerView* view = timeline::lastAtOrBefore(input_.producer, r->detection.stamp);
    if (!view || !view->slant_range_m || !view->pod) return r;
    const double du = (r->detection.pixel.u - camera_.principalU()) * camera_.pixel_pitch_mm[0];
    const double dv = (r->detection.pixel.v - camera_.principalV()) * camera_.pixel_pitch_mm[1];
    if (!(std::hypot(du, dv) <= kLaserBeam_rad * view->pod->focal_mm)) return r;
    record_ = *r;
    record_.detection.range_m = *view->slant_range_m;
    return &record_;
  }
  double progress() const override { return csv_.progress(); }

 private:
  DetectionCsvReader csv_;
  const KlvInput& input_;
  CameraConfig camera_;
  DetectionRecord record_;
};

class KlvCsvInput : public KlvInput {
 public:
  KlvCsvInput(std::string detections, bool ranges, const CameraConfig& camera)
      : path_(std::move(detections)), ranges_(ranges), camera_(camera) {}
  std::unique_ptr<DetectionSource> detections() const override {
    if (path_.empty()) return std::make_unique<DetectionList>(none_);
    if (ranges_) return std::make_unique<KlvRangedDetections>(path_, *this, camera_);
    return std::make_unique<DetectionCsvReader>(path_);
  }

 private:
  std::string path_;
  bool ranges_;
  CameraConfig camera_;
  std::vector<DetectionRecord> none_;
};

double focalFromFieldOfView(const CameraConfig& camera, double hfov_deg) {
  return 0.5 * camera.width_px * camera.pixel_pitch_mm[0] / std::tan(0.5 * deg2rad(hfov_deg));
}

/// (−180, 180] from the standard's [0, 360].
double signedAngle(double deg) { return wrapDeg180(deg); }

}  // namespace

namespace {

/// The packet's platform pose as an INS sample, or refused naming the missing tag.
void addInsSample(const KlvSamples& k, const std::string& where, double stamp, RecordedStreams& streams,
                  KlvProducerView& view) {
  if (!k.ins) {
    streams.rejected_ins.add(where, k.ins_missing, k.ins_missing, stamp);
    view.problem = k.ins_missing;
    return;
  }
  const std::size_t before = streams.ins.size();
  streams.addIns(*k.ins, [&] { return where; });
  if (streams.ins.size() > before) view.ins = k.ins->pose;
  if (const char* problem = view.ins ? nullptr : sampleProblem(*k.ins)) view.problem = problem;
}

/// The packet's sensor angles and field of view as a pod sample, or refused naming the
/// missing tag.
void addPodSample(const KlvSamples& k, const std::string& where, double stamp, RecordedStreams& streams,
                  KlvProducerView& view) {
  if (!k.pod) {
    streams.rejected_pod.add(where, k.pod_missing, k.pod_missing, stamp);
    if (view.problem.empty()) view.problem = k.pod_missing;
    return;
  }
  const std::size_t before = streams.pod.size();
  streams.addPod(*k.pod, [&] { return where; });
  if (streams.pod.size() > before) view.pod = k.pod->pod;
  if (const char* problem = view.pod ? nullptr : sampleProblem(*k.pod); problem && view.problem.empty()) {
    view.problem = problem;
  }
}

/// One packet's samples into @p streams (or refused with the reason), and what the
/// producer said, for the consistency report.
KlvProducerView samplesOf(const klv::ReadPacket& read, const std::string& klv_path, const CameraConfig& camera,
                          const GeoidModel& geoid, double previous_stamp, RecordedStreams& streams) {
  const klv::UasPacket& k = read.packet;
  const std::string where = klv_path + ": packet at byte " + std::to_string(read.offset);
  KlvProducerView view;
  view.offset = read.offset;
  if (!k.time_us) {
    streams.rejected_ins.add(where, "no precision time stamp (tag 2)", "no precision time stamp (tag 2)");
    streams.rejected_pod.add(where, "no precision time stamp (tag 2)", "no precision time stamp (tag 2)");
    view.stamp = previous_stamp;  // keeps the views in time order
    view.problem = "no precision time stamp (tag 2)";
    return view;
  }
  const double stamp = static_cast<double>(*k.time_us) * 1e-6;
  view.stamp = stamp;
  if (k.slant_range_m) view.slant_range_m = *k.slant_range_m;
  if (k.frame_lat_deg && k.frame_lon_deg && (k.frame_hae_m || k.frame_msl_m)) {
    const double height =
        k.frame_hae_m ? *k.frame_hae_m : *k.frame_msl_m + geoid.undulation(*k.frame_lat_deg, *k.frame_lon_deg);
    view.frame_centre = GeodeticPoint{*k.frame_lat_deg, *k.frame_lon_deg, height};
  }

  const KlvSamples samples = klvSamples(k, stamp, camera, geoid);
  addInsSample(samples, where, stamp, streams, view);
  addPodSample(samples, where, stamp, streams, view);
  return view;
}

}  // namespace

KlvSamples klvSamples(const klv::UasPacket& k, double stamp, const CameraConfig& camera, const GeoidModel& geoid) {
  KlvSamples out;
  out.ins_missing = !k.sensor_lat_deg || !k.sensor_lon_deg ? "no sensor latitude/longitude (tags 13, 14)"
                    : !k.sensor_hae_m && !k.sensor_msl_m  ? "no sensor height (tag 104, 75 or 15)"
                    : !k.platform_heading_deg             ? "no platform heading (tag 5)"
                    : !k.platform_pitch_deg               ? "no platform pitch (tag 90 or 6)"
                    : !k.platform_roll_deg                ? "no platform roll (tag 91 or 7)"
                                                          : nullptr;
  if (!out.ins_missing) {
    InsSample s;
    s.stamp = stamp;
    s.pose.lat_deg = *k.sensor_lat_deg;
    s.pose.lon_deg = *k.sensor_lon_deg;
    s.pose.height_m = k.sensor_hae_m ? *k.sensor_hae_m
                                     : *k.sensor_msl_m + geoid.undulation(*k.sensor_lat_deg, *k.sensor_lon_deg);
    s.pose.heading_deg = *k.platform_heading_deg;
    s.pose.pitch_deg = *k.platform_pitch_deg;
    s.pose.roll_deg = *k.platform_roll_deg;
    out.ins = s;
  }
  out.pod_missing = !k.relative_azimuth_deg                   ? "no sensor relative azimuth (tag 18)"
                    : !k.relative_elevation_deg               ? "no sensor relative elevation (tag 19)"
                    : !k.hfov_deg || !(*k.hfov_deg > 0.0)     ? "no horizontal field of view (tag 16)"
                                                              : nullptr;
  if (!out.pod_missing) {
    PodSample s;
    s.stamp = stamp;
    s.pod.pan_deg = signedAngle(*k.relative_azimuth_deg);
    s.pod.tilt_deg = *k.relative_elevation_deg;
    s.pod.roll_deg = k.relative_roll_deg ? signedAngle(*k.relative_roll_deg) : 0.0;
    s.pod.focal_mm = focalFromFieldOfView(camera, *k.hfov_deg);
    out.pod = s;
  }
  return out;
}

std::optional<double> KlvInput::frameCentreHeightAt(double stamp) const {
  // Packets come in time order (a recording): the last one at or before the stamp.
  const KlvProducerView* view = timeline::lastAtOrBefore(producer, stamp);
  if (!view || !view->frame_centre) return std::nullopt;
  return view->frame_centre->height_m;
}

std::unique_ptr<KlvInput> openKlvInput(const std::string& klv_path, const Config& config) {
  return openKlvInput(klv_path, "", config);
}

std::unique_ptr<KlvInput> openKlvInput(const std::string& klv_path, const std::string& detections_path,
                                       const Config& config, bool slant_range_measured) {
  if (!detections_path.empty()) DetectionCsvReader check(detections_path);  // a missing column fails now
  auto input = std::make_unique<KlvCsvInput>(detections_path, slant_range_measured, config.camera);
  const auto packets = klv::readFile(klv_path, input->stats);
  if (packets.empty()) {
    throw InputError(klv_path + ": no MISB ST 0601 packet in it (" + std::to_string(input->stats.bad_checksum) +
                     " failed their checksum, " + std::to_string(input->stats.skipped_bytes) +
                     " bytes began no KLV set)");
  }
  const auto geoid = makeGeoidModel(config.ins_geoid);
  RecordedStreams& streams = input->streams;
  streams.detections_source = detections_path;
  streams.ins_source = streams.pod_source = klv_path;
  streams.selection = "KLV: " + std::to_string(input->stats.packets) + " ST 0601 packets";
  InputDamage& damage = streams.damage;
  damage.skipped_bytes = input->stats.skipped_bytes;
  damage.truncated_bytes = input->stats.truncated_bytes;
  for (const auto& note : input->stats.notes) damage.note(klv_path + ": " + note);
  if (input->stats.continuity_gaps > 0) {
    damage.resyncs += input->stats.continuity_gaps;
    damage.note(klv_path + ": " + std::to_string(input->stats.continuity_gaps) +
                " gaps in the KLV stream's continuity counters (transport packets lost): KLV packets are missing there");
  }
  if (input->stats.bad_checksum + input->stats.malformed > 0) {
    damage.note(klv_path + ": " + std::to_string(input->stats.bad_checksum) + " packets failed their checksum and " +
                std::to_string(input->stats.malformed) + " were malformed: not used");
  }
  for (const auto& read : packets) {
    const double previous = input->producer.empty() ? -INFINITY : input->producer.back().stamp;
    input->producer.push_back(samplesOf(read, klv_path, config.camera, *geoid, previous, streams));
  }
  return input;
}

std::vector<KlvConsistency> klvConsistency(const Config& config, const KlvInput& input) {
  const Geolocator locator(config, loadGeoidGrids(config));
  const Pixel centre{config.camera.principalU(), config.camera.principalV()};
  std::vector<KlvConsistency> rows;
  for (const auto& view : input.producer) {
    if (!view.ins || !view.pod) continue;
    KlvConsistency row;
    row.stamp = view.stamp;
    row.theirs = view;
    row.ours = locator.locate(locator.prepare(*view.ins, *view.pod), centre);
    if (row.ours.ok() && view.frame_centre) {
      row.distance_m = geodesicDistance(row.ours.lat_deg, row.ours.lon_deg, view.frame_centre->lat_deg,
                                        view.frame_centre->lon_deg);
    }
    if (row.ours.ok() && view.slant_range_m) row.slant_difference_m = row.ours.slant_range_m - *view.slant_range_m;
    rows.push_back(row);
  }
  return rows;
}

std::string klvConsistencyCsv(const std::vector<KlvConsistency>& rows) {
  std::string csv =
      "stamp,status,lat_deg,lon_deg,slant_range_m,producer_lat_deg,producer_lon_deg,producer_height_m,"
      "producer_slant_range_m,distance_m,slant_difference_m\n";
  auto number = [&csv](std::optional<double> v, int decimals) {
    csv += ',';
    if (v && std::isfinite(*v)) appendFixed(csv, *v, decimals);
  };
  for (const auto& r : rows) {
    appendStamp(csv, r.stamp);
    csv += ',';
    csv += statusName(r.ours.status);
    const bool ok = r.ours.ok();
    number(ok ? std::optional<double>(r.ours.lat_deg) : std::nullopt, 9);
    number(ok ? std::optional<double>(r.ours.lon_deg) : std::nullopt, 9);
    number(ok ? std::optional<double>(r.ours.slant_range_m) : std::nullopt, 3);
    const auto& fc = r.theirs.frame_centre;
    number(fc ? std::optional<double>(fc->lat_deg) : std::nullopt, 9);
    number(fc ? std::optional<double>(fc->lon_deg) : std::nullopt, 9);
    number(fc ? std::optional<double>(fc->height_m) : std::nullopt, 3);
    number(r.theirs.slant_range_m, 3);
    number(r.distance_m, 3);
    number(r.slant_difference_m, 3);
    csv += '\n';
  }
  return csv;
}

std::string klvConsistencyMarkdown(const std::vector<KlvConsistency>& rows, const klv::ReadStats& stats) {
  Distribution distance, slant;
  std::size_t located = 0;
  for (const auto& r : rows) {
    located += r.ours.ok();
    if (r.distance_m) distance.add(*r.distance_m);
    if (r.slant_difference_m) slant.add(std::abs(*r.slant_difference_m));
  }
  std::ostringstream md;
  md << "\n## MISB ST 0601: the producer's frame centre beside ours\n\n";
  md << stats.packets << " packets read; " << stats.bad_checksum << " failed their checksum and " << stats.malformed
     << " were malformed (not used); " << stats.other_sets << " other KLV sets skipped.\n\n";
  md << "For each packet, the image centre located with the packet's pose against the producer's frame centre "
        "(tags 23–25/78) and slant range (tag 21), in `klv_consistency.csv`. Large distances mean the pod's own "
        "metadata disagrees with its pose (a terrain model, a stale frame centre, another surface).\n\n";
  md << "| | packets | median | p95 | max |\n|---|---:|---:|---:|---:|\n";
  auto line = [&md](const char* name, const Distribution& d) {
    md << "| " << name << " | " << d.size();
    if (d.empty()) {
      md << " | – | – | – |\n";
      return;
    }
    md << " | " << fixed(d.percentile(50), 2) << " m | " << fixed(d.percentile(95), 2) << " m | "
       << fixed(d.percentile(100), 2) << " m |\n";
  };
  line("frame centre: ours → producer's", distance);
  line("slant range: ours − producer's, absolute", slant);
  md << "\n" << located << " of " << rows.size() << " packets' image centres reach the sea.\n";
  return md.str();
}

klv::UasPacket klvPacketOf(const Config& config, const Geolocator& locator, double stamp, const InsPose& ins,
                           const PodAngles& pod) {
  klv::UasPacket k;
  k.time_us = static_cast<std::uint64_t>(std::llround(stamp * 1e6));
  k.version = 17;
  k.platform_heading_deg = wrapDeg360(ins.heading_deg);
  k.platform_pitch_deg = ins.pitch_deg;
  k.platform_roll_deg = ins.roll_deg;
  k.sensor_lat_deg = ins.lat_deg;
  k.sensor_lon_deg = ins.lon_deg;
  const InsHeightModel& heights = locator.insHeights();  // (the same configuration)
  const double hae = heights.ellipsoidal(ins.lat_deg, ins.lon_deg, ins.height_m);
  const auto geoid = makeGeoidModel(config.ins_geoid);
  k.sensor_hae_m = hae;
  k.sensor_msl_m = hae - geoid->undulation(ins.lat_deg, ins.lon_deg);
  // The gimbal as ST 0601 has it: the camera's attitude in the platform frame, in the
  // same Euler form (identity installation, azimuth clockwise).
  const Chain chain = rayChain(config, ins, pod);
  const Eigen::Matrix3d body_from_camera =
      stageRotation(chain, kInstallationStage) * stageRotation(chain, kGimbalStage);
  const auto hpr = headingPitchRollFromRotation(body_from_camera);
  k.relative_azimuth_deg = wrapDeg360(rad2deg(hpr.heading_rad));
  k.relative_elevation_deg = rad2deg(hpr.pitch_rad);
  k.relative_roll_deg = wrapDeg360(rad2deg(hpr.roll_rad));
  const CameraConfig& camera = config.camera;
  k.hfov_deg = rad2deg(2.0 * std::atan(0.5 * camera.width_px * camera.pixel_pitch_mm[0] / pod.focal_mm));
  k.vfov_deg = rad2deg(2.0 * std::atan(0.5 * camera.height_px * camera.pixel_pitch_mm[1] / pod.focal_mm));
  const Geolocation centre =
      locator.locate(locator.prepare(ins, pod), Pixel{camera.principalU(), camera.principalV()});
  if (centre.ok()) {
    k.frame_lat_deg = centre.lat_deg;
    k.frame_lon_deg = centre.lon_deg;
    k.frame_hae_m = centre.height_m;
    k.frame_msl_m = centre.height_m - geoid->undulation(centre.lat_deg, centre.lon_deg);
    k.slant_range_m = centre.slant_range_m;
  }
  return k;
}

}  // namespace sea_target_geolocation
