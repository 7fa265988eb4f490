// seageo analyze sensitivity|montecarlo: error analysis of the locator (docs/cli.md).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <numeric>
#include <sstream>

#include "child_process.h"
#include "commands.h"
#include "sea_target_geolocation/io/output_file.h"
#include "sea_target_geolocation/app/analysis.h"
#include "sea_target_geolocation/geometry/camera.h"
#include "sea_target_geolocation/core/numbers.h"
#include "sea_target_geolocation/io/observations.h"
#include "sea_target_geolocation/io/geoid_files.h"


namespace sea_target_geolocation::cli {

namespace {

struct SensitivityOptions {
  std::vector<std::string> configs;
  std::string input, id;
  std::vector<std::string> steps;  // name=a,b,c
  bool csv = false;
};

/// The geometry to perturb: a row of --input (the --id one, else the first usable),
/// else the worked example of docs/frames.md; its description in @p geometry. False (with a
/// message) when --input has no such row or cannot be read.
bool sensitivityGeometry(const SensitivityOptions& o, Observation& observation, std::string& geometry) {
  observation.ins = {38.864295959, 121.640563965, 86.9, 246.54, -0.22, 2.09};
  observation.pod = {36.88, 1.82, 50.0};
  observation.pixel = {240.0, 336.0};
  geometry = "the worked example of docs/frames.md";
  if (o.input.empty()) return true;
  try {
    CsvReader reader = CsvReader::open(o.input);
    for (const auto& r : readObservations(reader, false)) {
      if (!r.parsed() || (!o.id.empty() && r.id != o.id)) continue;
      observation = r.observation;
      geometry = "observation '" + r.id + "' of " + o.input;
      return true;
    }
    std::cerr << "seageo analyze sensitivity: no usable observation" << (o.id.empty() ? "" : " '" + o.id + "'")
              << " in " << o.input << "\n";
  } catch (const CsvError& e) {
    std::cerr << "seageo analyze sensitivity: " << e.what() << "\n";
  }
  return false;
}

/// --step NAME=a,b,c replaces that input's steps; false (with a message) on a bad one.
bool applySteps(const std::vector<std::string>& specs, std::vector<std::pair<std::string, std::vector<double>>>& steps) {
  for (const std::string& spec : specs) {
    const auto equals = spec.find('=');
    std::vector<double> values;
    std::stringstream list(equals == std::string::npos ? "" : spec.substr(equals + 1));
    for (std::string item; std::getline(list, item, ',');) {
      const auto v = parseNumber(item);
      if (!v || !std::isfinite(*v)) {
        std::cerr << "seageo analyze sensitivity: --step " << spec << ": '" << item << "' is not a number\n";
        return false;
      }
      values.push_back(*v);
    }
    const std::string name = spec.substr(0, equals);
    auto it = std::find_if(steps.begin(), steps.end(), [&](const auto& s) { return s.first == name; });
    if (it == steps.end() || values.empty()) {
      std::cerr << "seageo analyze sensitivity: --step " << spec
                << ": expected NAME=a,b,c with NAME one of height, heading, pitch, roll, pan, tilt, pixel_u, pixel_v, focal\n";
      return false;
    }
    it->second = values;
  }
  return true;
}

void printSensitivityTable(const std::string& geometry, const Geolocation& nominal,
                           const std::vector<std::pair<std::string, std::vector<double>>>& steps,
                           const std::vector<SensitivityRow>& rows) {
  std::cout << "# Sensitivity of " << geometry << "\n\nNominal: " << fixed(nominal.lat_deg, 8) << " N, "
            << fixed(nominal.lon_deg, 8) << " E, ground range " << fixed(nominal.ground_range_m, 1)
            << " m, slant range " << fixed(nominal.slant_range_m, 1) << " m.\n\n"
            << "| input | step | error distance m | relative error |\n|---|---:|---:|---:|\n";
  const char* unit[] = {"m", "°", "°", "°", "°", "°", "px", "px", "mm"};
  for (const auto& r : rows) {
    std::size_t k = 0;
    while (k < steps.size() && steps[k].first != r.input) ++k;
    std::cout << "| " << r.input << " | " << r.step << " " << unit[k] << " | "
              << (r.located ? fixed(r.error_m, 2) : "no intersection") << " | "
              << (r.located ? fixed(100 * r.rel_error, 3) + " %" : "–") << " |\n";
  }
}

int runSensitivity(const SensitivityOptions& o) {
  const auto loaded = loadCommandConfig(o.configs, "analyze sensitivity");
  if (!loaded) return kExitUsage;
  const Config& config = *loaded;
  Observation observation;
  std::string geometry;
  if (!sensitivityGeometry(o, observation, geometry)) return kExitFailure;
  auto steps = defaultSensitivitySteps();
  if (!applySteps(o.steps, steps)) return kExitUsage;
  try {
    const Geolocation nominal = Geolocator(config, loadGeoidGrids(config)).locate(observation);
    const auto rows = sensitivity(config, observation, steps);
    if (!o.csv) {
      printSensitivityTable(geometry, nominal, steps, rows);
      return kExitOk;
    }
    std::cout << "input,step,error_m,rel_error\n";
    for (const auto& r : rows) {
      std::cout << r.input << "," << r.step << "," << (r.located ? fixed(r.error_m, 4) : "") << ","
                << (r.located ? fixed(r.rel_error, 8) : "") << "\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "seageo analyze sensitivity: " << e.what() << "\n";
    return kExitFailure;
  }
  return kExitOk;
}

struct MonteCarloCliOptions {
  std::vector<std::string> configs;
  std::vector<double> ranges, heights;
  std::size_t samples = 400;
  std::uint64_t seed = 1;
  double focal_mm = 50.0;
  std::string out;
  bool no_plots = false;
};

/// The inputs with a budget column: all, but refraction only when its σ is set (a
/// configuration without refraction keeps the columns it had before refraction existed).
int budgetColumns(const Config& config) {
  return config.sigmas.refraction_k > 0.0 ? kRefractionK + 1 : kRefractionK;  // never a laser range
}

void writeMonteCarloCsv(std::ostream& csv, const std::vector<MonteCarloCell>& cells, int columns) {
  csv << "slant_range_m,height_m,impossible,ground_range_m,samples,missed,median_error_m,p95_error_m,median_rel_error,"
         "p95_rel_error";
  for (int k = 0; k < columns; ++k) {
    std::string name = uncertaintyInputName(k);
    std::replace(name.begin(), name.end(), ' ', '_');
    csv << ",budget_" << name << "_m";
  }
  csv << "\n";
  for (const auto& c : cells) {
    csv << c.slant_range_m << "," << c.height_m << "," << (c.impossible ? c.impossible : "");
    if (c.impossible) {  // no figures for a geometry that does not exist
      for (int k = 0; k < 7 + columns; ++k) csv << ",";
      csv << "\n";
      continue;
    }
    csv << "," << fixed(c.ground_range_m, 2) << "," << c.samples << "," << c.missed << "," << fixed(c.median_error_m, 4)
        << "," << fixed(c.p95_error_m, 4) << "," << fixed(c.median_rel_error, 8) << "," << fixed(c.p95_rel_error, 8);
    for (int k = 0; k < columns; ++k) csv << "," << fixed(c.budget_m[k], 4);
    csv << "\n";
  }
}

/// Median / p95 relative error per height × range.
void writeMonteCarloTable(std::ostream& md, const MonteCarloOptions& options, const std::vector<MonteCarloCell>& cells) {
  md << "# Monte Carlo of the configured sensor errors\n\n" << options.samples << " draws per cell, seed " << options.seed
     << ", level platform, pod at " << options.focal_mm
     << " mm pointed at a sea target; every input drawn from its configured sigma.\n\n"
     << "Median / p95 relative error (horizontal error ÷ ground range), rows platform height, columns slant range:\n\n| height |";
  for (double r : options.slant_ranges_m) md << " " << r << " m |";
  md << "\n|---|";
  for (std::size_t i = 0; i < options.slant_ranges_m.size(); ++i) md << "---:|";
  md << "\n";
  for (double h : options.heights_m) {
    md << "| " << h << " m |";
    for (double r : options.slant_ranges_m) {
      const auto it = std::find_if(cells.begin(), cells.end(),
                                   [&](const MonteCarloCell& c) { return c.height_m == h && c.slant_range_m == r; });
      if (it == cells.end() || it->impossible) {
        md << " " << (it == cells.end() ? "–" : it->impossible) << " |";
      } else {
        md << " " << fixed(100 * it->median_rel_error, 2) << " / " << fixed(100 * it->p95_rel_error, 2) << " % |";
      }
    }
    md << "\n";
  }
}

/// The error budget of the cell nearest 3 km from 150 m (the seed's regime).
void writeErrorBudget(std::ostream& md, const std::vector<MonteCarloCell>& cells) {
  const MonteCarloCell* reference = nullptr;
  for (const auto& c : cells) {
    if (c.impossible) continue;
    if (!reference || std::abs(c.slant_range_m - 3000) + std::abs(c.height_m - 150) <
                          std::abs(reference->slant_range_m - 3000) + std::abs(reference->height_m - 150)) {
      reference = &c;
    }
  }
  if (!reference) return;
  double total = 0.0;
  for (double b : reference->budget_m) total += b * b;
  std::vector<int> order(kUncertaintyInputCount);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return reference->budget_m[a] > reference->budget_m[b]; });
  md << "\nError budget at " << reference->slant_range_m << " m slant range from " << reference->height_m
     << " m (first order, 1σ horizontal error of " << fixed(std::sqrt(total), 2)
     << " m):\n\n| input | 1σ contribution m | share of variance |\n|---|---:|---:|\n";
  for (int k : order) {
    if (reference->budget_m[k] <= 0) continue;
    md << "| " << uncertaintyInputName(k) << " | " << fixed(reference->budget_m[k], 2) << " | "
       << fixed(100 * reference->budget_m[k] * reference->budget_m[k] / total, 1) << " % |\n";
  }
}

/// --ranges and --heights are positive numbers of metres; false (with a message) if not.
bool checkGrid(const MonteCarloCliOptions& o) {
  for (const auto* list : {&o.ranges, &o.heights}) {
    for (double v : *list) {
      if (!(v > 0.0) || !std::isfinite(v)) {
        std::cerr << "seageo analyze montecarlo: " << (list == &o.ranges ? "--ranges" : "--heights") << ": " << v
                  << " is not a positive number of metres\n";
        return false;
      }
    }
  }
  return true;
}

int runMonteCarlo(const MonteCarloCliOptions& o) {
  const auto loaded = loadCommandConfig(o.configs, "analyze montecarlo");
  if (!loaded) return kExitUsage;
  if (!checkGrid(o)) return kExitUsage;
  if (const char* why = CameraModel(loaded->camera).focalProblem(o.focal_mm)) {
    std::cerr << "seageo analyze montecarlo: --focal-mm " << o.focal_mm << ": " << why << "\n";
    return kExitUsage;
  }
  MonteCarloOptions options;
  if (!o.ranges.empty()) options.slant_ranges_m = o.ranges;
  if (!o.heights.empty()) options.heights_m = o.heights;
  options.samples = o.samples;
  options.seed = o.seed;
  options.focal_mm = o.focal_mm;
  RunPaths paths;
  for (const std::string& c : o.configs) paths.input("--config", c);
  const std::vector<std::string> names{"montecarlo.csv", "montecarlo.md", "heatmap_median.png", "heatmap_p95.png"};
  auto folder = openOutputFolder(o.out, names,
                                 o.no_plots ? std::vector<std::string>(names.begin(), names.begin() + 2) : names, paths,
                                 "analyze montecarlo");
  if (!folder) return kExitUsage;
  const auto cells = monteCarlo(*loaded, options);
  try {
    folder->begin();
    OutputFile csv_file(o.out + "/montecarlo.csv");
    writeMonteCarloCsv(csv_file.stream(), cells, budgetColumns(*loaded));
    std::ostringstream md;
    writeMonteCarloTable(md, options, cells);
    writeErrorBudget(md, cells);
    writeFileAtomically(o.out + "/montecarlo.md", md.str());
    csv_file.commit();  // the plotting script reads it next
    // The heat maps of an earlier run would not show these figures.
    folder->finish({"montecarlo.csv", "montecarlo.md"});
    std::cout << md.str();
    if (!o.no_plots) {
      ChildProcess script({"/usr/bin/python3", scriptPath("plot_heatmap.py"), "--", o.out + "/montecarlo.csv"}, false);
      if (!script.finish()) std::cerr << "analyze: warning: heat map not made (" << script.describe() << " failed)\n";
      folder->record({"heatmap_median.png", "heatmap_p95.png"});
    }
  } catch (const std::exception& e) {
    std::cerr << "seageo analyze montecarlo: " << e.what() << "\n";
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace

Runner addAnalyzeCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("analyze", "Error analysis: one-at-a-time sensitivity, Monte Carlo over range × height");
  cmd->require_subcommand(1);
  auto s = std::make_shared<SensitivityOptions>();
  CLI::App* sens = cmd->add_subcommand("sensitivity", "Perturb each input of one geometry by given steps (seed Tables 3.4–3.8)");
  addConfigOption(sens, s->configs);
  sens->add_option("--input", s->input, "Observations CSV holding the geometry (default: the worked example of docs/frames.md)");
  sens->add_option("--id", s->id, "Which observation of --input (default: the first)");
  sens->add_option("--step", s->steps, "NAME=a,b,c: steps for one input (height m; heading/pitch/roll/pan/tilt °; "
                                       "pixel_u/pixel_v px; focal mm); repeatable");
  sens->add_flag("--csv", s->csv, "CSV instead of a table");
  auto m = std::make_shared<MonteCarloCliOptions>();
  CLI::App* mc = cmd->add_subcommand("montecarlo", "Median and p95 relative error over slant range × height, heat maps, error budget");
  addConfigOption(mc, m->configs, "the sigmas drawn");
  mc->add_option("--ranges", m->ranges, "Slant ranges, m (default 500 1000 2000 3000 5000 8000)")->delimiter(',');
  mc->add_option("--heights", m->heights, "Platform heights, m (default 30 150 300 1000)")->delimiter(',');
  mc->add_option("--samples", m->samples, "Draws per cell (default 400)")->check(CLI::PositiveNumber);
  mc->add_option("--seed", m->seed, "Random seed (default 1)");
  mc->add_option("--focal-mm", m->focal_mm, "Focal length (default 50)")->check(CLI::PositiveNumber);
  mc->add_option("--out", m->out, "Output directory: montecarlo.csv, montecarlo.md, heat maps")->required();
  mc->add_flag("--no-plots", m->no_plots, "Do not draw the heat maps");
  return [sens, mc, s, m]() -> int {
    if (sens->parsed()) return runSensitivity(*s);
    if (mc->parsed()) return runMonteCarlo(*m);
    return kExitUsage;
  };
}

}  // namespace sea_target_geolocation::cli
