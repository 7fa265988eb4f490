// seageo calibrate: installation angles from surveyed points.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "calibrate_flight.h"
#include "commands.h"
#include "inputs.h"
#include "sea_target_geolocation/app/calibration_points.h"
#include "sea_target_geolocation/estimation/calibration.h"
#include "sea_target_geolocation/io/config_yaml.h"
#include "sea_target_geolocation/io/geoid_files.h"
#include "sea_target_geolocation/core/numbers.h"
#include "sea_target_geolocation/io/output_file.h"
#include "sea_target_geolocation/app/pipeline.h"
#include "sea_target_geolocation/reporting/report.h"
#include "sea_target_geolocation/io/truth.h"
#include "sea_target_geolocation/io/observations.h"

namespace sea_target_geolocation::cli {

namespace {

struct CalibrateOptions {
  std::vector<std::string> configs;
  std::string points;
  StreamInputs inputs;
  std::string truth;
  std::string out;
  std::string write_points;
  std::string on_error = "skip";
  double outlier_threshold = 3.0;
  bool curve = false;
  bool from_flight = false;
  FlightOptions flight;  ///< --from-flight's own: --landmarks, --ids, --report
};

std::vector<CalibrationPoint> readPoints(const CalibrateOptions& o, const Config& config, std::size_t& skipped) {
  if (!o.points.empty()) {
    CsvReader reader = CsvReader::open(o.points);
    std::vector<CalibrationPoint> points;
    skipped = 0;
    for (const ObservationRecord& r : readObservations(reader, true)) {
      if (!r.parsed()) {
        if (o.on_error == "fail") throw std::runtime_error(o.points + ":" + std::to_string(r.line) + ": " + r.parse_error);
        std::cerr << o.points << ":" << r.line << ": " << r.parse_error << " (point skipped)\n";
        ++skipped;
        continue;
      }
      Observation obs = r.observation;
      // A surveyed point's height is known: it is where the ray must end.
      if (!obs.surface_height_m) obs.surface_height_m = r.truth->height_m;
      points.push_back({r.id, obs, *r.truth});
    }
    return points;
  }
  const auto input = o.inputs.open();
  reportInputProblems(input->streams, false, "calibrate");
  RecordedStreams& streams = input->streams;
  if (streams.detections.empty()) {
    const auto source = input->detections();
    while (const DetectionRecord* d = source->next()) streams.detections.push_back(*d);
  }
  return pointsFromStreams(config, streams, readTruthCsv(o.truth), skipped);
}

/// The points used, as an observations CSV (`--write-points`).
void writePoints(const std::string& path, const std::vector<CalibrationPoint>& points) {
  OutputFile points_file(path);
  std::ostream& csv = points_file.stream();
  // pod_roll_deg only for a gimbal that rolls: a two-axis pod's file stays as it was.
  const bool roll = std::any_of(points.begin(), points.end(),
                                [](const CalibrationPoint& p) { return p.observation.pod.roll_deg != 0.0; });
  using namespace csv_schema;
  // (no laser range: a calibration point is a direction)
  static_assert(kObsId == 0 && kObsPodRoll + 1 == kObsRange && kObsRange == kObservations.size() - 1,
                "the id first, the optional roll and range last");
  csv << (roll ? csvHeader(kObservations, {kObsRange}) : csvHeader(kObservations, {kObsPodRoll, kObsRange}));
  for (const auto& p : points) {
    const Observation& ob = p.observation;
    std::string line = p.id;
    const std::array<double, kObservations.size()> fields{
        0.0,  // the id, written above
        ob.ins.lat_deg, ob.ins.lon_deg, ob.ins.height_m, ob.ins.heading_deg, ob.ins.pitch_deg, ob.ins.roll_deg,
        ob.pod.pan_deg, ob.pod.tilt_deg, ob.pod.focal_mm, ob.pixel.u, ob.pixel.v,
        ob.surface_height_m.value_or(p.truth.height_m), p.truth.lat_deg, p.truth.lon_deg, p.truth.height_m,
        ob.pod.roll_deg, 0.0};
    for (std::size_t k = kObsId + 1; k < (roll ? kObsRange : kObsPodRoll); ++k) {
      line += ',';
      appendFixed(line, fields[k], kObservations[k].decimals);
    }
    csv << line << "\n";
  }
  points_file.commit();
}

/// The angles found, their uncertainty and the residuals.
void reportSolution(std::ostream& report, const Config& config, const CalibrationResult& r, std::size_t points,
                    std::size_t skipped) {
  report << "# Installation calibration\n\n"
         << points << " points (" << skipped << " skipped), " << r.used << " used\n\n"
         << "| | heading ° | pitch ° | roll ° |\n|---|---:|---:|---:|\n"
         << "| configured | " << fixed(config.install.heading_deg, 4) << " | " << fixed(config.install.pitch_deg, 4)
         << " | " << fixed(config.install.roll_deg, 4) << " |\n"
         << "| closed form (Wahba) | " << fixed(r.wahba_heading_deg, 4) << " | " << fixed(r.wahba_pitch_deg, 4) << " | "
         << fixed(r.wahba_roll_deg, 4) << " |\n"
         << "| **calibrated** | " << fixed(r.heading_deg, 4) << " | " << fixed(r.pitch_deg, 4) << " | "
         << fixed(r.roll_deg, 4) << " |\n"
         << "| 1σ | " << fixed(r.sigma_deg[0], 4) << " | " << fixed(r.sigma_deg[1], 4) << " | "
         << fixed(r.sigma_deg[2], 4) << " |\n\n"
         << "Quaternion C_B←P (w, x, y, z): " << fixed(r.body_from_pod.w(), 9) << ", " << fixed(r.body_from_pod.x(), 9)
         << ", " << fixed(r.body_from_pod.y(), 9) << ", " << fixed(r.body_from_pod.z(), 9) << "\n\n"
         << "Residual RMS " << fixed(r.rms_deg, 4) << "° (" << fixed(r.rms_m, 2) << " m at the points' ranges); "
         << "leave-one-out RMS " << fixed(r.leave_one_out_rms_deg, 4) << "° (" << fixed(r.leave_one_out_rms_m, 2)
         << " m); residual scatter " << fixed(r.sigma_horizontal_deg, 4) << "° across, "
         << fixed(r.sigma_vertical_deg, 4) << "° vertical.\n\n";
}

/// Location errors on the points before and after, and each point's line.
void reportAccuracy(std::ostream& report, const Config& config, const CalibrationResult& r,
                    const std::vector<CalibrationPoint>& points) {
  Config calibrated = config;
  calibrated.install = {r.heading_deg, r.pitch_deg, r.roll_deg, r.sigma_deg};
  const auto before = locationErrors(config, loadGeoidGrids(config), points);
  const auto after = locationErrors(calibrated, loadGeoidGrids(calibrated), points);
  auto finite = [](const std::vector<double>& x) {
    std::vector<double> y;
    for (double v : x) {
      if (std::isfinite(v)) y.push_back(v);
    }
    return y;
  };
  report << "Accuracy on the calibration points (located at their surveyed heights):\n\n"
         << "| | located | median error m | p95 error m | max error m |\n|---|---:|---:|---:|---:|\n";
  for (const auto& [name, errors] : {std::pair{"before", finite(before)}, std::pair{"after", finite(after)}}) {
    report << "| " << name << " | " << errors.size() << " | " << fixed(percentile(errors, 50), 2) << " | "
           << fixed(percentile(errors, 95), 2) << " | " << fixed(percentile(errors, 100), 2) << " |\n";
  }
  if (points.size() > 60) return;
  report << "\n| point | range m | residual ° | residual m | leave-one-out ° | error before m | error after m | |\n"
            "|---|---:|---:|---:|---:|---:|---:|---|\n";
  for (std::size_t i = 0; i < r.points.size(); ++i) {
    const auto& p = r.points[i];
    report << "| " << p.id << " | " << fixed(p.range_m, 0) << " | " << fixed(p.residual_deg, 4) << " | "
           << fixed(p.residual_m, 2) << " | " << fixed(p.leave_one_out_deg, 4) << " | " << fixed(before[i], 2) << " | "
           << fixed(after[i], 2) << " | " << (p.outlier ? "**outlier**" : "") << " |\n";
  }
}

/// `--curve`: held-out error against the number of points used.
void reportCurve(std::ostream& report, const Config& config, const std::vector<CalibrationPoint>& points) {
  const std::vector<std::size_t> sizes{2, 3, 4, 5, 7, 10, 15, 20, 30, 50, 100};
  report << "\nMore points calibrate better: prediction error on the points left out, median of 50 random "
            "subsets per size:\n\n| points used | fit RMS ° | held-out RMS ° | held-out RMS m |\n|---:|---:|---:|---:|\n";
  for (const auto& c : residualVersusPoints(config, loadGeoidGrids(config), points, sizes, 50, 1)) {
    report << "| " << c.n << " | " << fixed(c.fit_rms_deg, 4) << " | " << fixed(c.held_out_rms_deg, 4) << " | "
           << fixed(c.held_out_rms_m, 2) << " |\n";
  }
}

int runCalibrate(const CalibrateOptions& o) {
  const auto loaded = loadCommandConfig(o.configs, "calibrate");
  if (!loaded) return kExitUsage;
  const Config& config = *loaded;
  if (o.points.empty() == o.truth.empty() || (!o.points.empty() && o.inputs.usageError().empty()) ||
      (o.points.empty() && !o.inputs.usageError().empty())) {
    std::cerr << "seageo calibrate: give --points obs.csv, or logs (--ins/--pod/--detections, --lcm-log or --bag) "
                 "with --truth truth.csv\n";
    return kExitUsage;
  }
  RunPaths paths;
  for (const std::string& c : o.configs) paths.input("--config", c);
  o.inputs.addTo(paths);
  paths.input("--points", o.points).input("--truth", o.truth);
  paths.output("--out", o.out).output("--write-points", o.write_points);
  if (!pathsAreSafe(paths, "calibrate")) return kExitUsage;
  std::vector<CalibrationPoint> points;
  std::size_t skipped = 0;
  try {
    points = readPoints(o, config, skipped);
  } catch (const std::exception& e) {
    std::cerr << "seageo calibrate: " << e.what() << "\n";
    return kExitFailure;
  }
  if (points.size() < 2) {
    std::cerr << "seageo calibrate: " << points.size() << " usable points (" << skipped
              << " skipped); at least 2 surveyed points are needed\n";
    return kExitFailure;
  }
  try {
    if (!o.write_points.empty()) writePoints(o.write_points, points);
  } catch (const OutputError& e) {
    std::cerr << "seageo calibrate: " << e.what() << "\n";
    return kExitFailure;
  }
  CalibrationOptions options;
  options.outlier_threshold = o.outlier_threshold;
  const CalibrationResult r = calibrateInstallation(config, loadGeoidGrids(config), points, options);

  std::ostringstream report;
  reportSolution(report, config, r, points.size(), skipped);
  reportAccuracy(report, config, r, points);
  if (o.curve) reportCurve(report, config, points);
  if (!r.warnings.empty()) {
    report << "\nWarnings:\n\n";
    for (const auto& w : r.warnings) report << "- " << w << "\n";
  }
  std::cout << report.str();
  try {
    writeFileAtomically(o.out, calibrationYaml(r, points.size()));
  } catch (const OutputError& e) {
    std::cerr << "seageo calibrate: " << e.what() << "\n";
    return kExitFailure;
  }
  std::cerr << "calibrate: wrote " << o.out << " (apply with --config <base> --config " << o.out << ")\n";
  return kExitOk;
}

}  // namespace

Runner addCalibrateCommand(CLI::App& app) {
  auto o = std::make_shared<CalibrateOptions>();
  CLI::App* cmd = app.add_subcommand("calibrate", "Estimate the pod/INS installation angles from surveyed points");
  addConfigOption(cmd, o->configs);
  cmd->add_option("--points", o->points, "Observations CSV with truth_lat_deg,truth_lon_deg,truth_height_m");
  o->inputs.addOptions(cmd);
  cmd->add_option("--truth", o->truth, "truth.csv of the surveyed targets, with logs: every detection is a point");
  cmd->add_option("--out", o->out,
                  "install.yaml to write (install: + calibration: blocks; --from-flight: install:, time_matching: or klv:, "
                  "and flight_calibration:)")
      ->required();
  cmd->add_option("--outlier-threshold", o->outlier_threshold, "Reject residuals above this many robust sigmas")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--write-points", o->write_points,
                  "Also write the points used as an observations CSV (inspect, edit, re-run with --points)");
  cmd->add_flag("--curve", o->curve, "Also show the prediction error vs the number of points");
  cmd->add_option("--on-error", o->on_error, "Malformed rows: skip (reported) or fail")->check(CLI::IsMember({"skip", "fail"}));
  CLI::Option* flight =
      cmd->add_flag("--from-flight", o->from_flight,
                    "Estimate the stream latencies and the installation from the flight's own detections of still or "
                    "slowly drifting targets (no surveyed points needed; --truth and --landmarks add known positions)");
  cmd->add_option("--landmarks", o->flight.landmarks,
                  "--from-flight: landmarks.csv (" + csvColumnsHelp(csv_schema::kLandmarks) + "): known positions in view")
      ->needs(flight);
  cmd->add_option("--ids", o->flight.ids,
                  "--from-flight: each target's detections by the detector's ids (detector) or by the tracks they fed (track)")
      ->check(CLI::IsMember({"detector", "track"}))
      ->needs(flight);
  cmd->add_option("--report", o->flight.report, "--from-flight: also write the report (markdown) here")->needs(flight);
  return [o] {
    if (!o->from_flight) return runCalibrate(*o);
    if (!o->points.empty() || !o->write_points.empty() || o->curve) {
      std::cerr << "seageo calibrate: --from-flight takes logs, not --points, --write-points or --curve\n";
      return kExitUsage;
    }
    FlightOptions f = o->flight;
    f.configs = o->configs;
    f.inputs = o->inputs;
    f.truth = o->truth;
    f.out = o->out;
    return runCalibrateFromFlight(f);
  };
}

}  // namespace sea_target_geolocation::cli
