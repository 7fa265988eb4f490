// seageo locate: one observation from options, or a batch from an observations CSV.
#include <unistd.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "commands.h"
#include "sea_target_geolocation/core/config.h"
#include "sea_target_geolocation/io/csv.h"
#include "sea_target_geolocation/geometry/geolocator.h"
#include "sea_target_geolocation/io/klv_streams.h"
#include "sea_target_geolocation/io/observations.h"
#include "sea_target_geolocation/io/output_file.h"
#include "sea_target_geolocation/reporting/results_writer.h"
#include "sea_target_geolocation/io/truth.h"
#include "sea_target_geolocation/io/geoid_files.h"

namespace sea_target_geolocation::cli {

namespace {

struct LocateOptions {
  std::vector<std::string> configs;
  std::string input;
  std::string out;
  std::string model = "iesi";
  std::string on_error = "skip";
  bool json = false;
  bool quiet = false;
  std::string klv, klv_surface = "sea";
  // One observation given as options, named like the observations CSV columns.
  std::string id = "1";
  std::map<std::string, double> values;
};

/// The observation columns but the id (--id), as options --ins-lat-deg etc.
std::vector<CsvColumn> observationFields() {
  using namespace csv_schema;
  return {kObservations.begin() + kObsId + 1, kObservations.end()};
}

std::string optionName(const std::string& column) {
  std::string name = "--" + column;
  for (char& c : name) {
    if (c == '_') c = '-';
  }
  return name;
}

/// Counts per status and prints the first messages about failed rows.
class Accounting {
 public:
  explicit Accounting(bool quiet) : quiet_(quiet) {}
  /// @p where is called only for rows that are reported.
  template <typename Where>
  void add(const Geolocation& result, const Where& where, const std::string& id) {
    ++counts_[statusIndex(result.status)];
    if (!result.ok() && !quiet_) {
      if (messages_ < kMaxMessages) {
        std::cerr << where() << ": id '" << id << "': " << statusName(result.status) << ": " << result.detail << "\n";
      }
      ++messages_;
    }
  }
  void summary(std::ostream& err) const {
    if (messages_ > kMaxMessages) err << "... and " << messages_ - kMaxMessages << " more rows not located\n";
    std::uint64_t total = 0;
    for (auto c : counts_) total += c;
    err << "locate: " << total << " rows: " << statusCountsText(counts_) << "\n";
  }

 private:
  static constexpr std::uint64_t kMaxMessages = 20;
  bool quiet_;
  StatusCounts counts_{};
  std::uint64_t messages_ = 0;
};

/// What one run writes to and counts with.
struct LocateRun {
  const Geolocator& locator;
  Model model;
  std::ostream& out;
  OutputFormat format;
  Accounting& accounting;
};

/// One observation from the command line: kExitOk, or kExitUsage when options are missing.
int locateOne(const LocateOptions& options, LocateRun& run) {
  std::string missing;
  for (const CsvColumn& field : observationFields()) {
    if (field.required && !options.values.count(field.name)) {
      missing += (missing.empty() ? "" : " ") + optionName(field.name);
    }
  }
  if (!missing.empty()) {
    std::cerr << "seageo locate: give --input FILE, or one observation with all of: " << missing << "\n";
    return kExitUsage;
  }
  auto value = [&](const char* key) { return options.values.at(key); };
  Observation obs;
  obs.ins = {value("ins_lat_deg"), value("ins_lon_deg"), value("ins_height_m"),
             value("heading_deg"), value("pitch_deg"),   value("roll_deg")};
  obs.pod = {value("pan_deg"), value("tilt_deg"), value("focal_mm")};
  if (options.values.count("pod_roll_deg")) obs.pod.roll_deg = value("pod_roll_deg");
  obs.pixel = {value("u_px"), value("v_px")};
  if (options.values.count("surface_height_m")) obs.surface_height_m = value("surface_height_m");
  if (options.values.count("range_m")) obs.range_m = value("range_m");
  const int truth_fields = static_cast<int>(options.values.count("truth_lat_deg") +
                                            options.values.count("truth_lon_deg") +
                                            options.values.count("truth_height_m"));
  if (truth_fields != 0 && truth_fields != 3) {
    std::cerr << "seageo locate: truth needs all of --truth-lat-deg --truth-lon-deg --truth-height-m\n";
    return kExitUsage;
  }
  ResultWriter writer(run.out, run.format, {"id"}, truth_fields == 3);
  const Geolocation result = run.locator.locate(obs, run.model);
  std::optional<TruthError> error;
  if (truth_fields == 3 && result.ok()) {
    error = compareWithTruth(result, obs.ins, {value("truth_lat_deg"), value("truth_lon_deg"), value("truth_height_m")});
  }
  writer.write({options.id}, obs.pixel, result, error);
  writer.flush();
  run.accounting.add(result, [] { return "command line"; }, options.id);
  return kExitOk;
}

/// With --on-error fail, a first pass: a malformed row fails before anything is written.
bool allRowsParse(const CsvReader& reader, const ObservationColumns& columns) {
  CsvReader check = reader;  // (a copy reads the same mapped file again from the first row)
  CsvRow row;
  while (check.next(row)) {
    const ObservationRecord record = parseObservation(check, columns, row);
    if (record.parsed()) continue;
    std::cerr << check.where(row) << ": " << record.parse_error << " (--on-error fail)\n";
    return false;
  }
  return true;
}

/// Every row of --input: kExitOk, or kExitFailure when the file cannot be read.
int locateBatch(const LocateOptions& options, LocateRun& run) {
  try {
    CsvReader reader = CsvReader::open(options.input);
    const ObservationColumns columns = observationColumns(reader, false);
    if (options.on_error == "fail" && !allRowsParse(reader, columns)) return kExitFailure;
    ResultWriter writer(run.out, run.format, {"id"}, columns.hasTruth());
    const bool progress = isatty(STDERR_FILENO) && !options.quiet;
    std::uint64_t count = 0;
    CsvRow row;
    while (reader.next(row)) {
      const ObservationRecord record = parseObservation(reader, columns, row);
      Geolocation result;
      std::optional<TruthError> error;
      Pixel pixel{std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
      if (!record.parsed()) {
        result.status = Status::InvalidInput;
        result.detail = record.parse_error.c_str();
      } else {
        pixel = record.observation.pixel;
        result = run.locator.locate(record.observation, run.model);
        if (record.truth && result.ok()) error = compareWithTruth(result, record.observation.ins, *record.truth);
      }
      writer.write({record.id}, pixel, result, error);
      run.accounting.add(result, [&] { return reader.where(row); }, record.id);
      if (progress && (++count & 0xFFFF) == 0) {
        std::fprintf(stderr, "\rlocate: %3.0f %%", 100.0 * reader.progress());
      }
    }
    if (progress && count > 0xFFFF) std::fprintf(stderr, "\rlocate: 100 %%\n");
    writer.flush();
  } catch (const CsvError& e) {
    std::cerr << "seageo locate: " << e.what() << "\n";
    return kExitFailure;
  }
  if (!options.quiet) run.accounting.summary(std::cerr);
  return kExitOk;
}

/// --klv: the image centre of every packet, id = its index among the file's packets.
int locateKlv(const LocateOptions& options, const Config& config, LocateRun& run) {
  try {
    const auto input = openKlvInput(options.klv, config);
    ResultWriter writer(run.out, run.format, {"id"}, false);
    const Pixel centre{config.camera.principalU(), config.camera.principalV()};
    std::size_t without_frame_centre = 0;  // located on the configured surface instead
    for (std::size_t i = 0; i < input->producer.size(); ++i) {
      const KlvProducerView& view = input->producer[i];
      Geolocation result;
      if (view.ins && view.pod) {
        std::optional<double> surface;
        if (options.klv_surface == "frame-centre") {
          if (view.frame_centre) surface = view.frame_centre->height_m;
          else ++without_frame_centre;
        }
        result = run.locator.locate(run.locator.prepare(*view.ins, *view.pod), centre, surface, run.model);
      } else {
        result.status = Status::InvalidInput;
        result.detail = view.problem.c_str();
      }
      const std::string id = std::to_string(i);
      writer.write({id}, centre, result, std::nullopt);
      run.accounting.add(result, [&] { return options.klv + ": packet at byte " + std::to_string(view.offset); }, id);
    }
    writer.flush();
    if (without_frame_centre > 0 && !options.quiet) {
      std::cerr << "seageo locate: " << without_frame_centre << " of " << input->producer.size()
                << " packets have no frame-centre height (tags 23–25 or 78): located on the configured surface ("
                << config.surface.model << ")\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "seageo locate: " << e.what() << "\n";
    return kExitFailure;
  }
  if (!options.quiet) run.accounting.summary(std::cerr);
  return kExitOk;
}

int runLocate(const LocateOptions& options) {
  auto config = loadCommandConfig(options.configs, "locate");
  if (!config) return kExitUsage;
  if (!options.klv.empty()) applyKlvConventions(*config);  // docs/cli.md
  std::unique_ptr<Geolocator> locator;
  try {
    locator = std::make_unique<Geolocator>(*config, loadGeoidGrids(*config));  // may open a geoid dataset
  } catch (const ConfigError& e) {
    std::cerr << "seageo locate: configuration error: " << e.what() << "\n";
    return kExitUsage;
  }
  RunPaths paths;
  for (const std::string& c : options.configs) paths.input("--config", c);
  paths.input("--input", options.input).input("--klv", options.klv).output("--out", options.out);
  if (!pathsAreSafe(paths, "locate")) return kExitUsage;
  std::unique_ptr<OutputFile> file;
  if (!options.out.empty()) {
    try {
      file = std::make_unique<OutputFile>(options.out);  // appears under its name only when complete
    } catch (const OutputError& e) {
      std::cerr << "seageo locate: " << e.what() << "\n";
      return kExitFailure;
    }
  }
  Accounting accounting(options.quiet);
  LocateRun run{*locator, options.model == "aop" ? Model::Aop : Model::Iesi, file ? file->stream() : std::cout,
                options.json ? OutputFormat::Json : OutputFormat::Csv, accounting};
  const int located = !options.klv.empty()     ? locateKlv(options, *config, run)
                      : options.input.empty() ? locateOne(options, run)
                                              : locateBatch(options, run);
  if (located != kExitOk) return located;
  if (!file) return run.out ? kExitOk : kExitFailure;
  try {
    file->commit();
  } catch (const OutputError& e) {
    std::cerr << "seageo locate: " << e.what() << "\n";
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace

Runner addLocateCommand(CLI::App& app) {
  auto options = std::make_shared<LocateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "locate", "Locate detections given as full observations (pose, pod angles, pixel) and print results CSV");
  addConfigOption(cmd, options->configs);
  auto* input = cmd->add_option("--input", options->input,
                                "Observations CSV: " + csvColumnsHelp(csv_schema::kObservations));
  auto* klv = cmd->add_option("--klv", options->klv,
                              "MISB ST 0601 KLV (raw or MPEG-TS): the image centre of every packet (id = its index)")
                  ->excludes(input);
  cmd->add_option("--klv-surface", options->klv_surface,
                  "--klv: sea (default) or frame-centre (each packet's frame-centre height)")
      ->check(CLI::IsMember({"sea", "frame-centre"}));
  cmd->add_option("--model", options->model, "iesi: exact curved surface (default); aop: flat-earth baseline")
      ->check(CLI::IsMember({"iesi", "aop"}));
  cmd->add_flag("--json", options->json, "One JSON object per result instead of CSV");
  cmd->add_option("--out", options->out, "Write results here instead of stdout");
  cmd->add_option("--on-error", options->on_error, "Malformed rows: skip (reported, INVALID_INPUT) or fail")
      ->check(CLI::IsMember({"skip", "fail"}));
  cmd->add_flag("--quiet", options->quiet, "No per-row messages or summary on stderr");
  cmd->add_option("--id", options->id, "Id of the single observation")->excludes(input)->excludes(klv);
  auto add_value = [&](const char* column, bool required) {
    cmd->add_option_function<double>(
           optionName(column), [options, column](double v) { options->values[column] = v; },
           std::string(required ? "Single observation: " : "Single observation, optional: ") + column)
        ->excludes(input)
        ->excludes(klv);
  };
  for (const CsvColumn& column : observationFields()) add_value(column.name, column.required);
  return [options] { return runLocate(*options); };
}

}  // namespace sea_target_geolocation::cli
