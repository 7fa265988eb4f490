// seageo calibrate --from-flight: stream latencies and installation from a recorded
// flight's own detections (the estimator is estimation/flight_calibration.h).
#include "calibrate_flight.h"

#include <algorithm>
#include <iostream>
#include <sstream>

#include "sea_target_geolocation/app/calibration_points.h"
#include "sea_target_geolocation/core/numbers.h"
#include "sea_target_geolocation/estimation/flight_calibration.h"
#include "sea_target_geolocation/estimation/unit_checks.h"
#include "sea_target_geolocation/io/config_yaml.h"
#include "sea_target_geolocation/io/geoid_files.h"
#include "sea_target_geolocation/io/landmarks.h"
#include "sea_target_geolocation/io/output_file.h"

namespace sea_target_geolocation::cli {

namespace {

/// `--ids track`: how many times the flight is tracked again with what the previous
/// round determined.
constexpr int kTrackRounds = 3;

/// A term's value in its unit for people: latencies in ms, angles in °.
std::string shown(int term, double v, bool sigma = false) {
  return term <= kTermPodOffset ? fixed(v * 1e3, sigma ? 2 : 1) + " ms" : fixed(v, 4) + "°";
}

void reportTerms(std::ostream& r, const FlightCalibration& c) {
  r << "| term | configured | estimated | 1σ | written |\n|---|---:|---:|---:|---|\n";
  for (int k = 0; k < kFlightTerms; ++k) {
    r << "| `" << flightTermName(k) << "` | " << shown(k, c.start[k]) << " | " << shown(k, c.value[k]) << " | "
      << shown(k, c.sigma[k], true) << " | " << (c.determined[k] ? "yes" : "**no**") << " |\n";
  }
  r << "\nCorrelations:\n\n| |";
  for (int k = 0; k < kFlightTerms; ++k) r << " " << k + 1 << " |";
  r << "\n|---|";
  for (int k = 0; k < kFlightTerms; ++k) r << "---:|";
  r << "\n";
  for (int k = 0; k < kFlightTerms; ++k) {
    r << "| " << k + 1 << " `" << flightTermName(k) << "` |";
    for (int l = 0; l < kFlightTerms; ++l) r << " " << fixed(c.correlation(k, l), 3) << " |";
    r << "\n";
  }
  r << "\nInformation on the terms, each in units of its limit (1 = known to its limit): smallest "
    << fixed(c.information_min, 2) << ", largest " << fixed(c.information_max, 1) << ".\n";
  bool any = false;
  for (int k = 0; k < kFlightTerms; ++k) {
    if (c.determined[k]) continue;
    if (!any) r << "\nNot determined by this flight (not written):\n\n";
    any = true;
    r << "- " << c.why_not[k] << "\n";
  }
}

void reportTargets(std::ostream& r, const FlightCalibration& c) {
  r << "\n## Targets: scatter about each target's drift, before and after\n\n"
    << "| target | landmark | detections | RMS before m | RMS after m | normalised RMS | drift east m/s | drift north m/s |\n"
    << "|---:|---|---:|---:|---:|---:|---:|---:|\n";
  for (const FlightTargetFit& t : c.targets) {
    r << "| " << t.id << " | " << t.landmark << " | " << t.detections << " | " << fixed(t.rms_before_m, 2) << " | "
      << fixed(t.rms_after_m, 2) << " | " << fixed(t.normalised_rms, 2) << " | " << (t.landmark.empty() ? fixed(t.drift_east_mps, 3) : "") << " | "
      << (t.landmark.empty() ? fixed(t.drift_north_mps, 3) : "") << " |\n";
  }
  auto bins = [&r](const char* title, const char* unit, const std::vector<FlightResidualBin>& bins) {
    r << "\n## Residuals against " << title << "\n\n| " << unit << " | detections | RMS before m | RMS after m |\n"
      << "|---|---:|---:|---:|\n";
    for (const FlightResidualBin& b : bins) {
      if (b.count == 0) continue;
      r << "| " << fixed(b.from, 1) << " – " << (b.to > 1e8 ? std::string("") : fixed(b.to, 1)) << " | " << b.count
        << " | " << fixed(b.rms_before_m, 2) << " | " << fixed(b.rms_after_m, 2) << " |\n";
    }
  };
  bins("the line of sight's angular rate (a latency grows with it)", "°/s", c.by_angular_rate_dps);
  bins("the viewing azimuth (an installation error turns with it)", "azimuth °", c.by_azimuth_deg);
}

/// The inputs' unit warnings (unit_checks.h), as `process` gives them; on stderr.
std::vector<std::string> unitWarnings(const RecordedStreams& streams, const Config& config) {
  PixelExtent pixels;
  StampExtent stamps;
  for (const DetectionRecord& d : streams.detections) {
    if (!d.parsed()) continue;
    pixels.add(d.detection.pixel);
    stamps.add(d.detection.stamp);
  }
  std::vector<std::string> warnings = recordingUnitWarnings(streams, pixels, stamps, config.camera);
  for (const std::string& w : warnings) std::cerr << "calibrate: warning: " << w << "\n";
  return warnings;
}

std::string reportOf(const FlightOptions& o, const FlightCalibration& c, std::size_t unparsed,
                     const std::vector<std::string>& warnings) {
  std::ostringstream r;
  r << "# Calibration from the flight\n\nInput: " << o.inputs.describe() << "; ids from "
    << (o.ids == "track" ? "the tracker's confirmed tracks" : "the detector") << ".\n\n";
  if (!warnings.empty()) {
    // (first: a stream in a wrong unit or convention makes every term below wrong)
    r << "## Warnings\n\n";
    for (const std::string& w : warnings) r << "- **" << w << "**\n";
    r << "\nWhat follows was estimated from these inputs as they are.\n\n";
  }
  r << c.detections << " detections (" << unparsed << " rows that did not parse), " << c.detections_used
    << " used; " << c.outliers << " outliers, " << c.during_abrupt_motion
    << " during an abrupt change of motion (a slew's start or stop), " << c.without_pose << " without a pose, "
    << c.without_id << " without an id; " << c.targets.size() - c.targets_mixed << " targets used, " << c.targets_too_short
    << " seen in too few images, " << c.targets_too_fast << " moving too fast, " << c.targets_mixed
    << " not one target (their scatter: two targets in one track, or a boat that turned). Normalised residual RMS "
    << fixed(c.normalised_rms, 2) << " (1 when the configured sigmas hold).\n";
  if (!c.landmarks_unseen.empty()) {
    r << "\nLandmarks no target matched:";
    for (const std::string& l : c.landmarks_unseen) r << " " << l;
    r << "\n";
  }
  r << "\n## Terms\n\n";
  reportTerms(r, c);
  reportTargets(r, c);
  return r.str();
}

std::vector<FlightLandmark> landmarksOf(const FlightOptions& o) {
  std::vector<FlightLandmark> landmarks;
  if (!o.landmarks.empty()) landmarks = readLandmarksCsv(o.landmarks);
  if (!o.truth.empty()) {
    for (FlightLandmark& l : landmarksFromTruthCsv(o.truth)) landmarks.push_back(std::move(l));
  }
  return landmarks;
}

/// Reads, calibrates, writes; the exit code.
int calibrateAndWrite(const FlightOptions& o, const Config& config) {
  FlightCalibration c;
  std::size_t unparsed = 0;
  std::vector<std::string> warnings;
  try {
    const auto input = o.inputs.open(config);
    reportInputProblems(input->streams, false, "calibrate");
    RecordedStreams& streams = input->streams;
    if (streams.detections.empty()) {
      const auto source = input->detections();
      while (const DetectionRecord* d = source->next()) streams.detections.push_back(*d);
    }
    warnings = unitWarnings(streams, config);
    const GeoidGrids grids = loadGeoidGrids(config);
    const std::vector<FlightLandmark> landmarks = landmarksOf(o);
    c = calibrateFromFlight(config, grids, streams, flightDetections(config, streams, o.ids == "track", unparsed),
                            landmarks);
    // Tracks made with the terms as configured break and mix where those are far off (a
    // 30 ms latency in a 10°/s slew is 0.3°, and an installation error moves a target
    // as the pod turns): tracked again with what was determined, while that grows.
    for (int round = 0; o.ids == "track" && round < kTrackRounds; ++round) {
      const auto determined = std::count(c.determined.begin(), c.determined.end(), true);
      if (determined == 0 || c.allDetermined()) break;
      const Config better = withFlightCalibration(config, c);
      FlightCalibration next = calibrateFromFlight(config, grids, streams, flightDetections(better, streams, true, unparsed),
                                                   landmarks);
      if (std::count(next.determined.begin(), next.determined.end(), true) < determined) break;
      c = std::move(next);
    }
  } catch (const std::exception& e) {
    std::cerr << "seageo calibrate: " << e.what() << "\n";
    return kExitFailure;
  }
  const std::string report = reportOf(o, c, unparsed, warnings);
  std::cout << report;
  try {
    writeFileAtomically(o.out, flightCalibrationYaml(c, !o.inputs.klv.empty()));
    if (!o.report.empty()) writeFileAtomically(o.report, report);
  } catch (const OutputError& e) {
    std::cerr << "seageo calibrate: " << e.what() << "\n";
    return kExitFailure;
  }
  std::cerr << "calibrate: wrote " << o.out << " (apply with --config <base> --config " << o.out << ")\n";
  if (c.allDetermined()) return kExitOk;
  for (int k = 0; k < kFlightTerms; ++k) {
    if (!c.determined[k]) std::cerr << "calibrate: not written: " << c.why_not[k] << "\n";
  }
  return kExitUndetermined;
}

}  // namespace

int runCalibrateFromFlight(const FlightOptions& o) {
  const auto loaded = loadCommandConfig(o.configs, "calibrate");
  if (!loaded) return kExitUsage;
  if (const std::string usage = o.inputs.usageError(); !usage.empty()) {
    std::cerr << "seageo calibrate --from-flight: " << usage << "\n";
    return kExitUsage;
  }
  RunPaths paths;
  for (const std::string& c : o.configs) paths.input("--config", c);
  o.inputs.addTo(paths);
  paths.input("--truth", o.truth).input("--landmarks", o.landmarks);
  paths.output("--out", o.out).output("--report", o.report);
  if (!pathsAreSafe(paths, "calibrate")) return kExitUsage;
  return calibrateAndWrite(o, o.inputs.klvConfig(*loaded));
}

}  // namespace sea_target_geolocation::cli
