/**
 * @file simulator.h
 * @brief Deterministic flights for demos, tests and benchmarks (docs/cli.md): a
 * platform path, a pod that tracks a target or scans, static or drifting targets, and
 * sensors with white noise, bias, random walk, latency, jitter and dropouts.
 */
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sea_target_geolocation/core/config.h"
#include "sea_target_geolocation/core/streams.h"
#include "sea_target_geolocation/io/scenario.h"
#include "sea_target_geolocation/io/truth.h"

namespace sea_target_geolocation {

struct Simulation {
  std::vector<InsSample> ins;
  std::vector<PodSample> pod;
  std::vector<Detection> detections;
  /// Which truth target (nothing: clutter) each detection is, in the same order:
  /// truth_detections.csv, never a column of detections.csv.
  std::vector<DetectionObject> objects;
  TruthTable truth;
  Config config;  ///< what `seageo process` should use: nominal install, latency offsets
};

/// Runs a scenario. The same scenario (and seed) gives the same output, bit for bit.
Simulation simulate(const Scenario& scenario);

/// Writes ins.csv, pod.csv, detections.csv, truth.csv, truth_detections.csv, flight.lcmlog and config.yaml
/// into @p dir (the rosbag is written by the ROS layer: see bag_io.h).
void writeSimulationFiles(const Simulation& simulation, const std::string& dir);
/// The names writeSimulationFiles() and `simulate` (its bag) write in their folder.
const std::vector<std::string>& simulationFileNames();
/// DIR/flight.klv (raw MISB ST 0601) and DIR/flight.ts (the same packets in MPEG-TS):
/// a packet per image, with the pose the CSV run matches to it.
void writeKlvFiles(const Simulation& simulation, const std::string& dir);

}  // namespace sea_target_geolocation
