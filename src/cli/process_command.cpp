// seageo process: recorded INS, pod and detection streams → located targets, report,
// maps and plots.
#include <unistd.h>

#include <array>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <iostream>
#include <memory>

#include "child_process.h"
#include "commands.h"
#include "sea_target_geolocation/io/landmarks.h"
#include "inputs.h"
#include "sea_target_geolocation/io/klv_streams.h"
#include "sea_target_geolocation/io/observations.h"
#include "sea_target_geolocation/reporting/map_writer.h"
#include "sea_target_geolocation/core/numbers.h"
#include "sea_target_geolocation/io/output_file.h"
#include "sea_target_geolocation/app/pipeline.h"
#include "sea_target_geolocation/reporting/plot_data.h"
#include "sea_target_geolocation/reporting/report.h"
#include "sea_target_geolocation/reporting/results_writer.h"
#include "sea_target_geolocation/io/stream_csv.h"
#include "sea_target_geolocation/geometry/surface.h"
#include "sea_target_geolocation/core/streams.h"
#include "sea_target_geolocation/app/flight_coverage.h"
#include "sea_target_geolocation/reporting/cot.h"
#include "sea_target_geolocation/reporting/track_exports.h"
#include "sea_target_geolocation/reporting/track_log.h"
#include "sea_target_geolocation/io/truth.h"
#include "sea_target_geolocation/estimation/unit_checks.h"
#include "sea_target_geolocation/io/geoid_files.h"

namespace sea_target_geolocation::cli {

namespace {

struct ProcessOptions {
  std::vector<std::string> configs;
  StreamInputs inputs;
  std::string truth, truth_detections, out;
  std::string landmarks;  ///< landmarks.csv for the health check
  std::string model = "iesi";
  std::string on_error = "skip";
  bool no_plots = false;
  bool quiet = false;
  int jobs = 1;
  std::string klv_surface = "sea";
};

/// Every file `process` may write.
const std::vector<std::string> kOutputs{"results.csv",  "results.geojson",  "results.kml", "report.md",
                                        "report.json",  "filter.csv",       "map.png",     "error_histogram.png",
                                        "error_vs_range.png", "filter_angles.png", "tracks.csv", "tracks.gpx",
                                        "tracks.nmea", "tracks.cot.xml", "tracks.opendrift.geojson",
                                        "coverage.geojson", "coverage.kml", "klv_consistency.csv", "klv_consistency.png"};

/// The files a run with these options and this configuration writes, plots included.
std::vector<std::string> outputsOf(const ProcessOptions& o, const Config& config) {
  std::vector<std::string> names{"results.csv", "results.geojson", "results.kml", "report.md", "report.json"};
  const bool klv = !o.inputs.klv.empty();
  if (config.filter.enabled) names.push_back("filter.csv");
  if (config.coverage.enabled) names.insert(names.end(), {"coverage.geojson", "coverage.kml"});
  if (config.tracking.enabled) names.insert(names.end(), {"tracks.csv", "tracks.gpx", "tracks.nmea", "tracks.cot.xml",
                                                                     "tracks.opendrift.geojson"});
  if (klv) names.push_back("klv_consistency.csv");
  if (!o.no_plots) {
    names.push_back("map.png");
    if (!o.truth.empty()) names.insert(names.end(), {"error_histogram.png", "error_vs_range.png"});
    if (config.filter.enabled) names.push_back("filter_angles.png");
    if (klv) names.push_back("klv_consistency.png");
  }
  return names;
}

/// The outputs of one run, staged under temporary names until commit().
class StagedOutputs {
 public:
  explicit StagedOutputs(OutputFolder& folder) : folder_(folder) {}
  OutputFile& file(const std::string& name) {
    files_.push_back(std::make_unique<OutputFile>(folder_.path(name)));
    names_.push_back(name);
    return *files_.back();
  }
  void text(const std::string& name, const std::string& content) { file(name).write(content); }
  /// Renames every file into place, results.csv last, then removes what an earlier run
  /// of ours left that this one does not replace (the manifest says which).
  void commit() {
    folder_.begin();
    for (int results_last = 0; results_last < 2; ++results_last) {
      for (const auto& f : files_) {
        if ((f->path() == folder_.path("results.csv")) == (results_last == 1)) f->commit();
      }
    }
    folder_.finish(names_);
  }

 private:
  OutputFolder& folder_;
  std::vector<std::unique_ptr<OutputFile>> files_;
  std::vector<std::string> names_;
};

/// The results rows of `position` association, held until the track each fed is known
/// (results.csv's track_id: after reorder_s, and a tentative track's fate), then written
/// in input order. Memory: the rows of reorder_s and confirm_window images.
class HeldResults {
 public:
  /// A row's stamp, frame and target_id texts, kept in the row: a parsed detection's fit
  /// in it (no allocation per row); only an unreadable row's raw text goes to the heap.
  class Keys {
   public:
    Keys(std::string_view stamp, std::string_view frame, std::string_view target) {
      const std::size_t total = stamp.size() + frame.size() + target.size();
      if (total > sizeof inline_) spill_.resize(total);
      char* to = base();
      std::size_t k = 0;
      for (std::string_view key : {stamp, frame, target}) {
        if (!key.empty()) std::memcpy(to, key.data(), key.size());
        to += key.size();
        lengths_[k++] = key.size();
      }
    }
    std::string_view operator[](std::size_t k) const {
      const char* from = base();
      for (std::size_t i = 0; i < k; ++i) from += lengths_[i];
      return {from, lengths_[k]};
    }

   private:
    char* base() { return spill_.empty() ? inline_ : spill_.data(); }
    const char* base() const { return spill_.empty() ? inline_ : spill_.data(); }
    char inline_[64];
    std::string spill_;
    std::array<std::size_t, 3> lengths_{};
  };
  struct Row {
    Keys keys;
    Pixel pixel;
    Geolocation result;
    std::optional<TruthError> error;
    std::optional<std::int64_t> track_id;
    bool ready = false;
  };
  explicit HeldResults(ResultWriter& writer) : writer_(writer) {}
  /// Holds a row; returns its seq. A row not waiting for a track is ready at once.
  std::uint64_t hold(Row row) {
    rows_.push_back(std::move(row));
    return first_ + rows_.size() - 1;
  }
  void told(std::uint64_t seq, std::optional<std::int64_t> track_id) {
    Row& row = rows_[seq - first_];
    row.track_id = track_id;
    row.ready = true;
  }
  /// Writes the rows ready at the front.
  void writeReady() {
    char id[24];
    while (!rows_.empty() && rows_.front().ready) {
      const Row& r = rows_.front();
      const std::string_view track =
          r.track_id ? std::string_view(id, static_cast<std::size_t>(std::to_chars(id, id + 24, *r.track_id).ptr - id))
                     : std::string_view();
      writer_.write({r.keys[0], r.keys[1], r.keys[2]}, r.pixel, r.result, r.error, {track});
      rows_.pop_front();
      ++first_;
    }
  }
  std::size_t size() const { return rows_.size(); }

 private:
  ResultWriter& writer_;
  std::deque<Row> rows_;
  std::uint64_t first_ = 0;  ///< the seq of rows_.front()
};

/// The last column of results.csv with `position` tracks: the track each detection fed.
std::vector<std::string> trailingColumns(const TrackingConfig& tracking) {
  if (tracking.enabled && tracking.association == Association::Position) return {"track_id"};
  return {};
}

/// Writes each detection's results row and feeds the report and the maps.
class OutcomeSink {
 public:
  OutcomeSink(OutputFile& results, StagedOutputs& outputs, const TruthTable* truth, const RecordedStreams& streams,
              const TrackingConfig& tracking, bool quiet, bool plots)
      : writer_(results.stream(), OutputFormat::Csv, {"stamp", "frame", "target_id"}, truth != nullptr,
                trailingColumns(tracking)),
        held_(writer_), results_(results), streams_(streams), quiet_(quiet), plots_(plots) {
    if (!tracking.enabled) return;
    OutputFile& csv = outputs.file("tracks.csv");
    OutputFile& nmea = outputs.file("tracks.nmea");
    // The rows go to their files as they are made: memory does not grow with them.
    tracks.emplace(tracking, truth, [this, &csv, &nmea](const TrackLog::Row& row) {
      tracks->appendCsv(track_csv_, row);
      appendNmea(track_nmea_, row);
      if (track_csv_.size() > (1 << 20)) flushTracks(csv, nmea);
    });
    track_files_ = {&csv, &nmea};
    track_csv_ = tracks->csvHeader();
    if (tracking.association == Association::Position) {
      hold_ = true;
      tracks->setTrackIdSink([this](std::uint64_t seq, std::optional<std::int64_t> id) { held_.told(seq, id); });
    }
  }
  ProcessReport report;
  MapWriter map;
  ErrorSamples error_samples;
  std::optional<TrackLog> tracks;

  void operator()(const DetectionOutcome& outcome) {
    const DetectionRecord& r = *outcome.record;
    std::string_view stamp, frame, target;
    if (r.parsed()) {
      stamp = {keys_[0], static_cast<std::size_t>(writeFixed(keys_[0], r.detection.stamp, precision::kStamp) - keys_[0])};
      frame = {keys_[1], static_cast<std::size_t>(std::to_chars(keys_[1], keys_[1] + 24, r.detection.frame).ptr - keys_[1])};
      target = r.detection.target_id == kNoDetectorId
                   ? std::string_view()
                   : std::string_view(keys_[2], static_cast<std::size_t>(
                                                    std::to_chars(keys_[2], keys_[2] + 24, r.detection.target_id).ptr - keys_[2]));
    } else {
      if (!quiet_ && reported_++ < 20) std::cerr << streams_.where(r) << ": " << r.parseError() << " (INVALID_INPUT)\n";
      stamp = r.failure->raw_keys[0];
      frame = r.failure->raw_keys[1];
      target = r.failure->raw_keys[2];
    }
    if (hold_) {
      HeldResults::Row row{{stamp, frame, target},
                           r.detection.pixel, outcome.result, outcome.error, std::nullopt, !outcome.result.ok()};
      row.result.detail = "";  // (may point into the record, gone by the time the row is written; CSV has no reason)
      const std::uint64_t seq = held_.hold(std::move(row));
      tracks->add(outcome, seq);
      held_.writeReady();
    } else {
      writer_.write({stamp, frame, target}, r.detection.pixel, outcome.result, outcome.error);
      if (tracks) tracks->add(outcome);
    }
    report.add(outcome);
    map.add(outcome);
    if (plots_) error_samples.add(outcome);  // (only the error-vs-range plot draws them)
  }
  void finish() {
    if (tracks) tracks->finish();
    held_.writeReady();
    writer_.flush();
    if (!results_.stream()) results_.write("");  // surfaces a write error with the file's name
    if (tracks) flushTracks(*track_files_[0], *track_files_[1]);
  }

 private:
  void flushTracks(OutputFile& csv, OutputFile& nmea) {
    csv.write(track_csv_);
    nmea.write(track_nmea_);
    track_csv_.clear();
    track_nmea_.clear();
  }
  std::string track_csv_, track_nmea_;
  std::array<OutputFile*, 2> track_files_{};
  ResultWriter writer_;
  HeldResults held_;
  bool hold_ = false;
  OutputFile& results_;
  const RecordedStreams& streams_;
  bool quiet_;
  bool plots_;
  int reported_ = 0;
  char keys_[3][kFixedChars];  // stamp, frame, target_id of a row, formatted in place
};

/// --on-error fail: any refused sample, damage or unreadable detection stops the run
/// before anything is written. True when the run may go on.
bool strictInputCheck(const RecordedInput& input) {
  const RecordedStreams& s = input.streams;
  for (const auto* rejected : {&s.rejected_ins, &s.rejected_pod}) {
    if (!rejected->empty()) {
      const RejectedRow& first = rejected->examples.front();
      std::cerr << first.where << ": " << first.why << " (--on-error fail)\n";
      return false;
    }
  }
  if (s.damage.any()) {
    std::cerr << (s.damage.notes.empty() ? s.detections_source + ": damaged" : s.damage.notes.front())
              << " (--on-error fail)\n";
    return false;
  }
  const auto pass = input.detections();
  while (const DetectionRecord* d = pass->next()) {
    if (d->parsed()) continue;
    std::cerr << s.where(*d) << ": " << d->parseError() << " (--on-error fail)\n";
    return false;
  }
  return true;
}

/// filter.csv: raw and filtered line of sight (like the seed's Figs. 4.9–4.11).
std::string filterCsv(const Pipeline::RunSummary& summary) {
  std::string csv = "stamp,heading_deg,pitch_deg,roll_deg,filtered_heading_deg,filtered_pitch_deg,filtered_roll_deg\n";
  const FilteredAttitudes& out = summary.filter_output;
  for (std::size_t i = 0; i < out.stamps.size(); ++i) {
    appendStamp(csv, out.stamps[i]);
    for (const LosAttitude* a : {&out.measured[i], &out.attitudes[i]}) {
      for (double v : {a->heading_deg, a->pitch_deg, a->roll_deg}) {
        csv += ',';
        appendFixed(csv, v, 6);
      }
    }
    csv += '\n';
  }
  return csv;
}

/// The plotting script, started before the run so that its start-up (Python,
/// matplotlib, numpy) overlaps the locating; it draws when given the plot data
/// (plotDataJson) on its standard input, and does nothing when given none.
class PlotScript {
 public:
  explicit PlotScript(const ProcessOptions& o) : script_(plotArguments(o), true) {}
  /// Hands over the data and waits for the plots; a warning when they were not made.
  void draw(const std::string& plot_data) {
    bool ok = script_.started() && script_.write(plot_data);
    ok = script_.finish() && ok;
    if (!ok) std::cerr << "process: warning: plots not made (" << script_.describe() << " failed); results are complete\n";
  }

 private:
  static std::vector<std::string> plotArguments(const ProcessOptions& o) {
    std::vector<std::string> argv{"/usr/bin/python3", scriptPath("plot_results.py")};
    if (o.quiet) argv.push_back("--quiet");
    argv.push_back("--");  // whatever the folder is called, it is not an option
    argv.push_back(o.out);
    return argv;
  }
  ChildProcess script_;
};

void printSummary(ProcessReport& report, const std::string& out) {
  const auto& g = report.overall();
  std::cerr << "process: " << report.total() << " detections: " << statusCountsText(g.counts) << "\n";
  if (!g.errors_m.empty()) {
    std::cerr << "process: error vs truth median " << g.errors_m.percentile(50) << " m, p95 "
              << g.errors_m.percentile(95) << " m; relative p95 " << 100 * g.rel_errors.percentile(95) << " %\n";
  }
  std::cerr << "process: wrote " << out << "/{results.csv,tracks.{csv,gpx,nmea,cot.xml,opendrift.geojson},coverage.{geojson,kml},results.geojson,results.kml,report.md,report.json}\n";
}

/// --klv-surface frame-centre: each image's surface is the height of the frame centre
/// its KLV packet gives; the detections whose packet has none are located on the
/// configured surface instead, and counted (the report and stderr say how many).
class KlvSurface {
 public:
  KlvSurface(const KlvInput* klv, const std::string& mode) {
    if (klv && mode == "frame-centre") at = [klv](double stamp) { return klv->frameCentreHeightAt(stamp); };
  }
  std::function<std::optional<double>(double)> at;  ///< empty: the configured surface throughout

  void count(const DetectionOutcome& outcome) {
    // Only those a surface was met for: not NO_POSE or INVALID_INPUT.
    const Status status = outcome.result.status;
    if (at && (status == Status::Ok || status == Status::NoIntersection) && !at(outcome.record->detection.stamp)) {
      ++fell_back_;
    }
  }
  /// The report's words for the surface (and the warning, unless quiet).
  std::string describe(const Config& config, bool quiet) const {
    if (!at) return config.surface.model;
    if (fell_back_ > 0 && !quiet) {
      std::cerr << "process: " << fell_back_ << " detections' KLV packets have no frame-centre height: "
                << "located on the configured surface (" << config.surface.model << ")\n";
    }
    return "each KLV packet's frame-centre height (" + config.surface.model + " for the " +
           std::to_string(fell_back_) + " detections whose packet has none)";
  }

 private:
  std::uint64_t fell_back_ = 0;
};

/// The tracks into the report, GPX and maps; the platform's path and the truth into the maps.
void addTracksAndPlatform(OutcomeSink& sink, StagedOutputs& outputs, const Config& config,
                          const RecordedStreams& streams, const TruthTable* truth) {
  if (sink.tracks) {
    sink.report.setTracks(&*sink.tracks);
    outputs.text("tracks.gpx", tracksGpx(*sink.tracks));
    outputs.text("tracks.cot.xml", cotEventsDocument(*sink.tracks, config.cot, config.sigmas.surface_m));
    outputs.text("tracks.opendrift.geojson", tracksOpenDriftGeojson(*sink.tracks));
    sink.map.addTracks(*sink.tracks);
  }
  sink.map.addPlatformTrack(streams.ins, InsHeightModel(config, loadGeoidGrids(config).ins), *makeGeoidModel("egm96"));
  if (truth) sink.map.addTruth(*truth);
}

/// The streams' unit warnings (stderr unless --quiet), for the report.
std::vector<std::string> unitWarnings(const ProcessOptions& o, const Config& config, const RecordedStreams& streams,
                                      const RunSummary& summary) {
  std::vector<std::string> warnings =
      recordingUnitWarnings(streams, summary.image_times.pixels, summary.image_times.stamps, config.camera);
  if (config.atmosphere.refraction_k >= 1.0 && o.model != "aop") {
    warnings.push_back("atmosphere.refraction_k " + fixed(config.atmosphere.refraction_k, 2) +
                       " >= 1 is a duct: the line of sight curves as fast as the sea or faster, and far positions hang on k");
  }
  if (!o.quiet) {
    for (const std::string& w : warnings) std::cerr << "process: warning: " << w << "\n";
    if (summary.image_times.any()) std::cerr << "process: " << summary.image_times.describe(streams.detections_source) << "\n";
  }
  return warnings;
}

/// The report's line on what was run: inputs, truth, model, surface, time matching.
std::string describeRun(const ProcessOptions& o, const Config& config, const KlvSurface& surface) {
  return "Inputs: " + o.inputs.describe() + (o.truth.empty() ? std::string() : ", truth `" + o.truth + "`") +
         "; model " + o.model + "; surface " + surface.describe(config, o.quiet) + "; time matching " +
         matchModeName(config.time_matching.mode) + ".";
}

/// The area searched over the flight: coverage.geojson and .kml, the report's section,
/// the map's overview; null when coverage is off.
std::unique_ptr<CoverageAccumulator> addCoverage(const Config& config, const RecordedStreams& streams,
                                                 StagedOutputs& outputs, OutcomeSink& sink) {
  if (!config.coverage.enabled) return nullptr;
  auto coverage = std::make_unique<CoverageAccumulator>(config.coverage);
  sweepFlightCoverage(config, streams, Geolocator(config, loadGeoidGrids(config)), *coverage);
  outputs.text("coverage.geojson", coverageGeojson(*coverage));
  outputs.text("coverage.kml", coverageKml(*coverage));
  sink.report.setCoverage(coverage.get());
  sink.map.addCoverage(coverage->total());
  return coverage;
}

/// --landmarks for the health check (a bad row: an error before anything is written).
void giveLandmarks(const ProcessOptions& o, OutcomeSink& sink) {
  if (o.landmarks.empty()) return;
  const auto landmarks = readLandmarksCsv(o.landmarks);
  if (sink.tracks) sink.tracks->setLandmarks(landmarks);
  if (!sink.tracks && !o.quiet) std::cerr << "process: --landmarks: tracking is off, so no health check uses them\n";
}

/// Side by side with a filtered run: the same run without the filter, for the report
/// only; and filter.csv.
void addUnfiltered(const ProcessOptions& o, const Config& config, const RecordedInput& input, const TruthTable* with_truth,
                   const KlvSurface& surface, const RunSummary& summary, OutcomeSink& sink, StagedOutputs& outputs) {
  ProcessReport unfiltered;
  Config raw = config;
  raw.filter.enabled = false;
  Pipeline(raw, o.model == "aop" ? Model::Aop : Model::Iesi)
      .jobs(o.jobs)
      .surfaceHeights(surface.at)
      .run(input.streams, *input.detections(), with_truth,
           [&](const DetectionOutcome& outcome) { unfiltered.add(outcome); });
  sink.report.setFilter(config.filter, summary.nis, &unfiltered.overall());
  outputs.text("filter.csv", filterCsv(summary));
}

/// Locates every detection into staged outputs and commits them.
/// Returns the plot data of the run (plotDataJson).
std::string locateAndWrite(const ProcessOptions& o, const Config& config, const RecordedInput& input,
                           const TruthTable& truth, OutputFolder& folder) {
  const RecordedStreams& streams = input.streams;
  const Model model = o.model == "aop" ? Model::Aop : Model::Iesi;
  const TruthTable* with_truth = o.truth.empty() ? nullptr : &truth;
  StagedOutputs outputs(folder);
  OutcomeSink sink(outputs.file("results.csv"), outputs, with_truth, streams, config.tracking, o.quiet, !o.no_plots);
  giveLandmarks(o, sink);
  if (with_truth) sink.report.addTargets(truth.targets());
  const bool progress_bar = isatty(STDERR_FILENO) && !o.quiet;
  const auto* klv_input = dynamic_cast<const KlvInput*>(&input);
  KlvSurface surface(klv_input, o.klv_surface);
  const auto detections = input.detections();
  const auto summary = Pipeline(config, model).jobs(o.jobs).surfaceHeights(surface.at).run(
      streams, *detections, with_truth,
      [&](const DetectionOutcome& outcome) {
        sink(outcome);
        surface.count(outcome);
      },
      [&](double fraction) {
        if (progress_bar) std::fprintf(stderr, "\rprocess: %3.0f %%", 100 * fraction);
      });
  if (progress_bar) std::fputc('\n', stderr);
  sink.finish();
  sink.report.setStreams(streams, summary);
  std::vector<std::string> warnings = unitWarnings(o, config, streams, summary);
  if (const auto seen = sink.tracks ? clutterSeenWarning(*sink.tracks) : std::nullopt) {
    if (!o.quiet) std::cerr << "process: warning: the detections showed " << *seen << "\n";
    warnings.push_back("the detections showed " + *seen);
  }
  sink.report.setWarnings(warnings);
  // The flat-earth baseline casts a straight ray whatever the configuration says.
  if (model == Model::Iesi) sink.report.setAtmosphere(config.atmosphere.refraction_k, config.sigmas.refraction_k);
  if (summary.filtered) addUnfiltered(o, config, input, with_truth, surface, summary, sink, outputs);
  addTracksAndPlatform(sink, outputs, config, streams, with_truth);
  const auto coverage = addCoverage(config, streams, outputs, sink);
  const std::string described = describeRun(o, config, surface);
  std::string markdown = sink.report.markdown("seageo process report", described);
  std::vector<KlvConsistency> consistency;
  if (klv_input) {
    // The producer's own frame centre and slant range beside ours, packet by packet.
    consistency = klvConsistency(config, *klv_input);
    outputs.text("klv_consistency.csv", klvConsistencyCsv(consistency));
    markdown += klvConsistencyMarkdown(consistency, klv_input->stats);
  }
  outputs.text("report.md", markdown);
  outputs.text("report.json", sink.report.json(described));
  outputs.text("results.geojson", sink.map.geojson());
  outputs.text("results.kml", sink.map.kml());
  outputs.commit();
  if (!o.quiet) {
    printSummary(sink.report, o.out);
    sayRemovedAndKept(folder, "process");
  }
  return o.no_plots ? std::string() : plotDataJson(sink.report, sink.map, sink.error_samples,
                                                   summary.filtered ? &summary.filter_output : nullptr,
                                                   klv_input ? &consistency : nullptr);
}

int runProcess(const ProcessOptions& o) {
  const auto config = loadCommandConfig(o.configs, "process");
  if (!config) return kExitUsage;
  if (const std::string usage = o.inputs.usageError(); !usage.empty()) {
    std::cerr << "seageo process: " << usage << "\n";
    return kExitUsage;
  }
  const Config run_config = o.inputs.klvConfig(*config);
  RunPaths paths;
  o.inputs.addTo(paths);
  paths.input("--truth", o.truth).input("--truth-detections", o.truth_detections).input("--landmarks", o.landmarks);
  for (const std::string& c : o.configs) paths.input("--config", c);
  auto folder = openOutputFolder(o.out, kOutputs, outputsOf(o, run_config), paths, "process");
  if (!folder) return kExitUsage;
  std::unique_ptr<RecordedInput> input;
  TruthTable truth;
  try {
    input = o.inputs.open(run_config);
    if (!o.truth.empty()) truth = readTruthCsv(o.truth);
    if (!o.truth_detections.empty()) readTruthDetectionsCsv(o.truth_detections, truth);
  } catch (const std::exception& e) {
    std::cerr << "seageo process: " << e.what() << "\n";
    return kExitFailure;
  }
  reportInputProblems(input->streams, o.quiet, "process");
  if (o.on_error == "fail" && !strictInputCheck(*input)) return kExitFailure;
  std::optional<PlotScript> plots;
  if (!o.no_plots) plots.emplace(o);
  try {
    const std::string plot_data = locateAndWrite(o, run_config, *input, truth, *folder);
    if (plots) {
      plots->draw(plot_data);
      folder->record(outputsOf(o, run_config));  // (the PNGs the script wrote join the list)
    }
  } catch (const std::exception& e) {
    std::cerr << "seageo process: " << e.what() << "\n";
    return kExitFailure;  // the script, given no data, draws nothing
  }
  return kExitOk;
}

}  // namespace

Runner addProcessCommand(CLI::App& app) {
  auto o = std::make_shared<ProcessOptions>();
  CLI::App* cmd = app.add_subcommand("process", "Time-match, locate and evaluate recorded INS, pod and detection logs");
  addConfigOption(cmd, o->configs);
  o->inputs.addOptions(cmd);
  cmd->add_option("--truth", o->truth, "truth.csv: " + csvColumnsHelp(csv_schema::kTruth) + " (stamp for moving targets)");
  cmd->add_option("--truth-detections", o->truth_detections,
                  "truth_detections.csv (" + csvColumnsHelp(csv_schema::kTruthDetections) +
                      "): which truth target each detection is, for detectors whose ids are not the targets'")
      ->needs("--truth");
  cmd->add_option("--landmarks", o->landmarks,
                  "landmarks.csv (" + csvColumnsHelp(csv_schema::kLandmarks) +
                      "): known positions in view, for the calibration's health check");
  cmd->add_option("--out", o->out, "Output directory (created)")->required();
  cmd->add_option("--model", o->model, "iesi (default) or aop")->check(CLI::IsMember({"iesi", "aop"}));
  cmd->add_option("--on-error", o->on_error, "Malformed rows: skip (reported) or fail")->check(CLI::IsMember({"skip", "fail"}));
  cmd->add_flag("--no-plots", o->no_plots, "Do not run the matplotlib plots");
  cmd->add_option("--jobs", o->jobs, "Threads that locate (the outputs are byte-identical to one)")
      ->check(CLI::Range(1, 64));
  cmd->add_flag("--quiet", o->quiet, "No messages on stderr");
  cmd->add_option("--klv-surface", o->klv_surface,
                  "--klv: sea (the configured surface, default) or frame-centre (each packet's frame-centre height)")
      ->check(CLI::IsMember({"sea", "frame-centre"}));
  return [o] { return runProcess(*o); };
}

}  // namespace sea_target_geolocation::cli
