/**
 * @file simulator.h
 * @brief Deterministic flights for demos, tests and benchmarks (docs/cli.md): a
 * platform path, a pod that tracks a target or scans, static or drifting targets, and
 * sensors with white noise, bias, random walk, latency, jitter and dropouts.
 */
#pragma once

#include <cstdint>
#include <string>
#include <array>
#include <optional>
#include <vector>

#include "sea_target_geolocation/core/config.h"
#include "sea_target_geolocation/core/streams.h"
#include "sea_target_geolocation/io/scenario.h"
#include "sea_target_geolocation/io/truth.h"

namespace sea_target_geolocation {

/// The errors common to a pass that a configuration budgets, drawn once per flight when
/// the scenario says `draw_budgeted_errors: true`: the installation per axis
/// (install.sigma_deg, else sigmas.install_deg), the surface height (sigmas.surface_m)
/// and the coefficient of refraction (sigmas.refraction_k). Its own random stream: the
/// flight's other draws stay as they are.
struct BudgetedErrors {
  std::array<double, 3> install_deg{0, 0, 0};
  double surface_m = 0.0;
  double refraction_k = 0.0;
};
BudgetedErrors budgetedErrors(const Scenario& scenario);

struct Simulation {
  std::vector<InsSample> ins;
  std::vector<PodSample> pod;
  std::vector<Detection> detections;
  /// Which truth target (nothing: clutter) each detection is, in the same order:
  /// truth_detections.csv, never a column of detections.csv.
  std::vector<DetectionObject> objects;
  TruthTable truth;
  Config config;  ///< what `seageo process` should use: nominal install, latency offsets
  std::optional<BudgetedErrors> drawn;  ///< with draw_budgeted_errors: what was drawn
  bool video = false;  ///< the scenario's `video`: flight.ts carries the detector's view as video
};

/// Runs a scenario. The same scenario (and seed) gives the same output, bit for bit.
Simulation simulate(const Scenario& scenario);

/// Writes ins.csv, pod.csv, detections.csv, truth.csv, truth_detections.csv, flight.lcmlog and config.yaml
/// into @p dir (the rosbag is written by the ROS layer: see bag_io.h).
void writeSimulationFiles(const Simulation& simulation, const std::string& dir);
/// The names writeSimulationFiles() and `simulate` (its bag) write in their folder.
const std::vector<std::string>& simulationFileNames();
/// DIR/flight.klv (raw MISB ST 0601) and DIR/flight.ts (the same packets in MPEG-TS):
/// a packet per image, with the pose the CSV run matches to it; with `video`, flight.ts
/// also holds a grey MPEG-2 picture per packet, presented with it, the image's
/// detections drawn as warm spots where the detector saw them (syntheticPicture).
void writeKlvFiles(const Simulation& simulation, const std::string& dir);

/// The simulated IR picture of one image (width × height luma, rows from the top): a
/// dark sea (level kSeaLuma) with a warm spot (peak kSpotLuma, kSpotRadius_px) at each of
/// @p detections' pixels.
constexpr std::uint8_t kSeaLuma = 40, kSpotLuma = 230;
constexpr int kSpotRadius_px = 3;
void syntheticPicture(const CameraConfig& camera, const std::vector<Detection>& detections, std::vector<std::uint8_t>& luma);

}  // namespace sea_target_geolocation
