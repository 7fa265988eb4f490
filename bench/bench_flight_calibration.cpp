// Calibration from the flight over many flights (docs/benchmarks.md "Calibration from
// the flight"): config/scenarios/calibration_orbit.yaml with a new seed each time, its
// configuration not compensating the 30 ms INS and 10 ms pod latency nor knowing the
// (0.3°, 0.1°, −0.1°) installation error. Per term: the error's mean, RMS and largest,
// the mean σ, the share within 2σ; the NEES of the five terms together (mean 5 when
// the σ and correlations hold); how often each term was written. Then flights that must
// be refused: a staring hover, and drifting_search's pod holding its target.
// Usage: bench_flight_calibration [FLIGHTS]   (50)
#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "sea_target_geolocation/app/simulator.h"
#include "sea_target_geolocation/estimation/flight_calibration.h"
#include "sea_target_geolocation/io/geoid_files.h"
#include "sea_target_geolocation/io/scenario.h"

using namespace sea_target_geolocation;

namespace {

RecordedStreams streamsOf(const Simulation& sim) {
  RecordedStreams s;
  s.ins = sim.ins;
  s.pod = sim.pod;
  return s;
}

Scenario scenario(const char* name, unsigned seed) {
  Scenario s = loadScenario(std::string(SEAGEO_CONFIG_DIR) + "/scenarios/" + name);
  s.seed = seed;
  return s;
}

FlightCalibration calibrated(const Scenario& s) {
  const Simulation sim = simulate(s);
  Config config = sim.config;
  config.time_matching.ins_offset_s = config.time_matching.pod_offset_s = 0.0;
  return calibrateFromFlight(config, loadGeoidGrids(config), streamsOf(sim), sim.detections);
}

struct TermStats {
  double sum = 0, sum2 = 0, max = 0, sigma = 0;
  int within2 = 0, written = 0;
};

void orbitFlights(int flights) {
  const Scenario base = scenario("calibration_orbit.yaml", 0);
  const double truth[kFlightTerms] = {-base.ins_latency_s, -base.pod_latency_s,
                                      base.config.install.heading_deg + base.install_misalignment_deg[0],
                                      base.config.install.pitch_deg + base.install_misalignment_deg[1],
                                      base.config.install.roll_deg + base.install_misalignment_deg[2]};
  TermStats t[kFlightTerms];
  double nees = 0.0;
  for (int f = 0; f < flights; ++f) {
    const FlightCalibration c = calibrated(scenario("calibration_orbit.yaml", 1000 + f));
    Eigen::Matrix<double, kFlightTerms, 1> e;
    for (int k = 0; k < kFlightTerms; ++k) {
      e[k] = c.value[k] - truth[k];
      t[k].sum += e[k], t[k].sum2 += e[k] * e[k], t[k].max = std::max(t[k].max, std::abs(e[k]));
      t[k].sigma += c.sigma[k] / flights;
      t[k].within2 += std::abs(e[k]) <= 2.0 * c.sigma[k];
      t[k].written += c.determined[k];
    }
    Eigen::Matrix<double, kFlightTerms, kFlightTerms> cov;
    for (int k = 0; k < kFlightTerms; ++k) {
      for (int l = 0; l < kFlightTerms; ++l) cov(k, l) = c.correlation(k, l) * c.sigma[k] * c.sigma[l];
    }
    nees += e.dot(cov.ldlt().solve(e)) / flights;
  }
  std::printf("%d flights of calibration_orbit (5 min each, seeds 1000-%d):\n\n", flights, 1000 + flights - 1);
  std::printf("| term | mean error | RMS error | largest error | mean 1σ | within 2σ | written |\n"
              "|---|---:|---:|---:|---:|---:|---:|\n");
  for (int k = 0; k < kFlightTerms; ++k) {
    const double scale = k <= kTermPodOffset ? 1e3 : 1.0;
    const char* unit = k <= kTermPodOffset ? " ms" : "°";
    std::printf("| `%s` | %.4f%s | %.4f%s | %.4f%s | %.4f%s | %.0f %% | %d/%d |\n", flightTermName(k),
                scale * t[k].sum / flights, unit, scale * std::sqrt(t[k].sum2 / flights), unit, scale * t[k].max, unit,
                scale * t[k].sigma, unit, 100.0 * t[k].within2 / flights, t[k].written, flights);
  }
  std::printf("\nNEES of the five terms together: mean %.2f (5 when the σ and correlations hold).\n\n", nees);
}

void refusedFlights(int flights) {
  int hover_refused = 0, holding_refused = 0, holding_covered = 0;
  for (int f = 0; f < flights; ++f) {
    Scenario hover = scenario("calibration_orbit.yaml", 2000 + f);
    hover.duration_s = 60.0;
    hover.path = "hover";
    hover.pod_mode = "track";
    hover.wobble_heading_deg = hover.wobble_pitch_deg = hover.wobble_roll_deg = 0.0;
    const FlightCalibration h = calibrated(hover);
    hover_refused += !h.determined[kTermInsOffset] && !h.determined[kTermPodOffset];
    Scenario holding = scenario("calibration_orbit.yaml", 3000 + f);
    holding.pod_mode = "track";
    const FlightCalibration c = calibrated(holding);
    holding_refused += !c.determined[kTermInsOffset] && !c.determined[kTermPodOffset];
    holding_covered += std::abs(c.value[kTermInsOffset] + holding.ins_latency_s) <= 3.0 * c.sigma[kTermInsOffset];
  }
  std::printf("Refusals, %d flights each: a 60 s staring hover — both latencies refused in %d; the same orbit with "
              "the pod holding target 1 at the centre (no slews) — both refused in %d, the INS estimate within 3σ "
              "in %d.\n",
              flights, hover_refused, holding_refused, holding_covered);
}

}  // namespace

int main(int argc, char** argv) {
  const int flights = argc > 1 ? std::atoi(argv[1]) : 50;
  if (flights < 1) {
    std::fprintf(stderr, "usage: bench_flight_calibration [FLIGHTS]\n");
    return 2;
  }
  orbitFlights(flights);
  refusedFlights(std::max(1, flights / 5));
  return 0;
}
