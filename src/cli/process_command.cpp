// seageo process: recorded INS, pod and detection streams → located targets, report,
// maps and plots.
#include <unistd.h>

#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "commands.h"
#include "inputs.h"
#include "sea_target_geolocation/observations.h"
#include "sea_target_geolocation/pipeline.h"
#include "sea_target_geolocation/streams.h"

#ifndef SEAGEO_SCRIPTS_DIR
#define SEAGEO_SCRIPTS_DIR ""
#endif

namespace sea_target_geolocation::cli {

namespace {

struct ProcessOptions {
  std::vector<std::string> configs;
  StreamInputs inputs;
  std::string truth, out;
  std::string model = "iesi";
  std::string on_error = "skip";
  bool no_plots = false;
  bool quiet = false;
};

void writeText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error(path + ": cannot write");
}

/// The plotting script: $SEAGEO_SCRIPTS_DIR, else the source tree's scripts/.
std::string plotScript() {
  const char* env = std::getenv("SEAGEO_SCRIPTS_DIR");
  return std::string(env && *env ? env : SEAGEO_SCRIPTS_DIR) + "/plot_results.py";
}

int runProcess(const ProcessOptions& o) {
  const auto loaded = loadCommandConfig(o.configs, "process");
  if (!loaded) return kExitUsage;
  const Config& config = *loaded;
  if (const std::string usage = o.inputs.usageError(); !usage.empty()) {
    std::cerr << "seageo process: " << usage << "\n";
    return kExitUsage;
  }
  // CSV detections are streamed past the locator, so memory is that of the pose
  // streams however long the flight; logs and bags are read whole.
  RecordedStreams streams;
  TruthTable truth;
  std::unique_ptr<DetectionSource> detections;
  try {
    streams = o.inputs.read(/*detections=*/!o.inputs.streamsDetections());
    detections = o.inputs.openDetections(streams);
    if (!o.truth.empty()) truth = readTruthCsv(o.truth);
  } catch (const std::exception& e) {
    std::cerr << "seageo process: " << e.what() << "\n";
    return kExitFailure;
  }
  int reported = 0;
  auto report_row = [&](const std::string& where, const std::string& why) {
    if (!o.quiet && reported++ < 20) std::cerr << where << ": " << why << "\n";
  };
  for (const auto* rejected : {&streams.rejected_ins, &streams.rejected_pod}) {
    for (const auto& r : *rejected) {
      if (o.on_error == "fail") {
        std::cerr << r.where << ": " << r.why << " (--on-error fail)\n";
        return kExitFailure;
      }
      report_row(r.where, r.why + " (row skipped)");
    }
  }
  if (o.on_error == "fail") {  // a first pass, so that a malformed detection fails before anything is written
    const auto first_pass = o.inputs.openDetections(streams);
    while (const DetectionRecord* d = first_pass->next()) {
      if (d->parsed()) continue;
      std::cerr << streams.where(*d) << ": " << d->parseError() << " (--on-error fail)\n";
      return kExitFailure;
    }
  }

  try {
    std::filesystem::create_directories(o.out);
    const Pipeline pipeline(config, o.model == "aop" ? Model::Aop : Model::Iesi);
    std::ofstream results_file(o.out + "/results.csv", std::ios::binary);
    if (!results_file) throw std::runtime_error(o.out + "/results.csv: cannot write");
    ResultWriter writer(results_file, OutputFormat::Csv, {"stamp", "frame", "target_id"}, !o.truth.empty());
    ProcessReport report;
    if (!o.truth.empty()) report.addTargets(truth.targets());
    MapWriter map;
    char keys[3][kFixedChars];  // stamp, frame, target_id of a row, formatted in place
    const bool progress_bar = isatty(STDERR_FILENO) && !o.quiet;
    const auto summary = pipeline.run(
        streams, *detections, o.truth.empty() ? nullptr : &truth,
        [&](const DetectionOutcome& outcome) {
          const DetectionRecord& r = *outcome.record;
          std::string_view stamp, frame, target;
          if (r.parsed()) {
            stamp = {keys[0], static_cast<std::size_t>(writeFixed(keys[0], r.detection.stamp, precision::kStamp) - keys[0])};
            frame = {keys[1], static_cast<std::size_t>(std::to_chars(keys[1], keys[1] + 24, r.detection.frame).ptr - keys[1])};
            target = {keys[2], static_cast<std::size_t>(std::to_chars(keys[2], keys[2] + 24, r.detection.target_id).ptr - keys[2])};
          } else {
            report_row(streams.where(r), r.parseError() + " (INVALID_INPUT)");
            stamp = r.failure->raw_keys[0];
            frame = r.failure->raw_keys[1];
            target = r.failure->raw_keys[2];
          }
          writer.write({stamp, frame, target}, r.detection.pixel, outcome.result, outcome.error);
          report.add(outcome);
          map.add(outcome);
        },
        [&](double fraction) {
          if (progress_bar) std::fprintf(stderr, "\rprocess: %3.0f %%", 100 * fraction);
        });
    if (progress_bar) std::fprintf(stderr, "\n");
    writer.flush();
    report.setStreams(streams, summary.ins, summary.pod);
    if (summary.filtered) {
      // Side by side: the same run without the filter, for the report only.
      ProcessReport unfiltered;
      Config raw = config;
      raw.filter.enabled = false;
      const auto again = o.inputs.openDetections(streams);
      Pipeline(raw, o.model == "aop" ? Model::Aop : Model::Iesi)
          .run(streams, *again, o.truth.empty() ? nullptr : &truth, [&](const DetectionOutcome& outcome) { unfiltered.add(outcome); });
      report.setFilter(config.filter, summary.nis, &unfiltered.overall());
      // Raw and filtered line of sight, for the plots (like the seed's Figs. 4.9–4.11).
      std::string csv = "stamp,heading_deg,pitch_deg,roll_deg,filtered_heading_deg,filtered_pitch_deg,filtered_roll_deg\n";
      const FilteredAttitudes& out = summary.filter_output;
      for (std::size_t i = 0; i < out.stamps.size(); ++i) {
        appendStamp(csv, out.stamps[i]);
        for (const LosAttitude* a : {&summary.measured[i], &out.attitudes[i]}) {
          for (double v : {a->heading_deg, a->pitch_deg, a->roll_deg}) {
            csv += ',';
            appendFixed(csv, v, 6);
          }
        }
        csv += '\n';
      }
      writeText(o.out + "/filter.csv", csv);
    }
    map.addPlatformTrack(streams.ins);
    if (!o.truth.empty()) map.addTruth(truth);
    const std::string inputs = "Inputs: " + o.inputs.describe() + (o.truth.empty() ? std::string() : ", truth `" + o.truth + "`") + "; model " +
             o.model + "; surface " + config.surface.model + "; time matching " + config.time_matching.mode + ".";
    writeText(o.out + "/report.md", report.markdown("seageo process report", inputs));
    writeText(o.out + "/report.json", report.json(inputs));
    writeText(o.out + "/results.geojson", map.geojson());
    writeText(o.out + "/results.kml", map.kml());

    const auto& g = report.overall();
    if (!o.quiet) {
      std::cerr << "process: " << report.total() << " detections: OK " << report.count(Status::Ok)
                << ", NO_INTERSECTION " << report.count(Status::NoIntersection) << ", NO_POSE "
                << report.count(Status::NoPose) << ", INVALID_INPUT " << report.count(Status::InvalidInput) << "\n";
      if (!g.errors_m.empty()) {
        std::cerr << "process: error vs truth median " << sortedPercentile(g.errors_m, 50) << " m, p95 "
                  << sortedPercentile(g.errors_m, 95) << " m; relative p95 " << 100 * sortedPercentile(g.rel_errors, 95) << " %\n";
      }
    }
    if (!o.no_plots) {
      const std::string command = "/usr/bin/python3 '" + plotScript() + "' '" + o.out + "'" +
                                  (o.truth.empty() ? "" : " --truth '" + o.truth + "'") +
                                  (o.inputs.ins.empty() ? "" : " --ins '" + o.inputs.ins + "'") +
                                  (o.quiet ? " --quiet" : "");
      if (std::system(command.c_str()) != 0) {
        std::cerr << "process: warning: plots not made (" << command << " failed); results are complete\n";
      }
    }
    if (!o.quiet) std::cerr << "process: wrote " << o.out << "/{results.csv,results.geojson,results.kml,report.md,report.json}\n";
  } catch (const std::exception& e) {
    std::cerr << "seageo process: " << e.what() << "\n";
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace

Runner addProcessCommand(CLI::App& app) {
  auto o = std::make_shared<ProcessOptions>();
  CLI::App* cmd = app.add_subcommand("process", "Time-match, locate and evaluate recorded INS, pod and detection logs");
  cmd->add_option("--config", o->configs, "Configuration YAML; repeat to layer files")->check(CLI::ExistingFile);
  o->inputs.addOptions(cmd);
  cmd->add_option("--truth", o->truth, "truth.csv: target_id,lat_deg,lon_deg,height_m [+ stamp for moving targets]");
  cmd->add_option("--out", o->out, "Output directory (created)")->required();
  cmd->add_option("--model", o->model, "iesi (default) or aop")->check(CLI::IsMember({"iesi", "aop"}));
  cmd->add_option("--on-error", o->on_error, "Malformed rows: skip (reported) or fail")->check(CLI::IsMember({"skip", "fail"}));
  cmd->add_flag("--no-plots", o->no_plots, "Do not run the matplotlib plots");
  cmd->add_flag("--quiet", o->quiet, "No messages on stderr");
  return [o] { return runProcess(*o); };
}

}  // namespace sea_target_geolocation::cli
