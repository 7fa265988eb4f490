/**
 * @file analysis.h
 * @brief Error analysis (docs/cli.md): one-at-a-time sensitivity of a geometry, and a
 * Monte Carlo of the configured sensor errors over slant range × platform height,
 * with each input's share of the error budget.
 */
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "sea_target_geolocation/core/config.h"
#include "sea_target_geolocation/geometry/geolocator.h"

namespace sea_target_geolocation {

/// The perturbable inputs of `analyze sensitivity`, with the seed's steps (its
/// Tables 3.4–3.8) as defaults: height m, angles °, pixels px, focal mm.
const std::vector<std::pair<std::string, std::vector<double>>>& defaultSensitivitySteps();

struct SensitivityRow {
  std::string input;
  double step = 0.0;
  double error_m = 0.0;    ///< geodesic distance from the unperturbed result
  double rel_error = 0.0;  ///< error_m / geodesic distance platform → unperturbed result
  bool located = true;     ///< false when the perturbed ray no longer meets the surface
};

/// One input at a time, each step added to the observation. Throws
/// std::invalid_argument for an unknown input name or an observation that is not
/// located.
std::vector<SensitivityRow> sensitivity(const Config& config, const Observation& observation,
                                        const std::vector<std::pair<std::string, std::vector<double>>>& steps);

struct MonteCarloCell {
  double slant_range_m = 0.0;
  double height_m = 0.0;
  double ground_range_m = 0.0;
  /// Why this geometry cannot be (no figures then): a slant range not above the
  /// height, a target beyond the horizon. Null for a cell with figures.
  const char* impossible = nullptr;
  std::size_t samples = 0;     ///< draws located
  std::size_t missed = 0;      ///< draws whose ray no longer met the surface
  double median_rel_error = 0.0;
  double p95_rel_error = 0.0;
  double median_error_m = 0.0;
  double p95_error_m = 0.0;
  /// Each input's 1σ contribution to the horizontal error, metres (first order:
  /// √(J_east² + J_north²)·σ); their squares add up to σ_east² + σ_north².
  std::array<double, kUncertaintyInputCount> budget_m{};
};

struct MonteCarloOptions {
  std::vector<double> slant_ranges_m{500, 1000, 2000, 3000, 5000, 8000};
  std::vector<double> heights_m{30, 150, 300, 1000};
  std::size_t samples = 400;
  std::uint64_t seed = 1;
  double focal_mm = 50.0;
  double latitude_deg = 38.86, longitude_deg = 121.64;
};

/**
 * @brief For every (slant range, height) with range > height: a level platform, the
 * pod pointed at a sea target at that slant range, and @p samples draws of every
 * configured input error (sigmas, installation sigma) through the exact locator.
 * Deterministic for a seed.
 */
std::vector<MonteCarloCell> monteCarlo(const Config& config, const MonteCarloOptions& options);

}  // namespace sea_target_geolocation
