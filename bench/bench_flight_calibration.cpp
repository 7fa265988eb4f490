// Calibration from the flight over many flights (docs/benchmarks.md "Calibration from
// the flight"): config/scenarios/calibration_orbit.yaml with a new seed each time, its
// configuration not compensating the 30 ms INS and 10 ms pod latency nor knowing the
// (0.3°, 0.1°, −0.1°) installation error. Per term: the error's mean, RMS and largest,
// the mean σ, the share within 2σ; the NEES of the five terms together (mean 5 when
// the σ and correlations hold); how often each term was written. Then flights that must
// be refused: a staring hover, and drifting_search's pod holding its target. Then the
// health check: an hour of a right configuration, and remounts and a latency change.
// Usage: bench_flight_calibration [FLIGHTS]   (50)
#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <algorithm>
#include <cstdlib>
#include <string>
#include <vector>

#include "sea_target_geolocation/app/pipeline.h"
#include "sea_target_geolocation/app/simulator.h"
#include "sea_target_geolocation/reporting/track_log.h"
#include "sea_target_geolocation/estimation/flight_calibration.h"
#include "sea_target_geolocation/io/geoid_files.h"
#include "sea_target_geolocation/io/scenario.h"

using namespace sea_target_geolocation;

namespace {

/// The pose streams of @p sim, and with @p detections its detections as records.
RecordedStreams streamsOf(const Simulation& sim, bool detections = false) {
  RecordedStreams s;
  s.ins = sim.ins;
  s.pod = sim.pod;
  for (std::size_t i = 0; detections && i < sim.detections.size(); ++i) s.detections.push_back({sim.detections[i], i, nullptr});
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

/// The health check over @p s with its configuration right (latencies compensated, the
/// installation as built before any change).
TrackLog::HealthLog health(Scenario s) {
  s.latency_known = true;
  s.config.install.heading_deg += s.install_misalignment_deg[0];
  s.config.install.pitch_deg += s.install_misalignment_deg[1];
  s.config.install.roll_deg += s.install_misalignment_deg[2];
  const Simulation sim = simulate(s);
  TrackLog tracks(sim.config.tracking, nullptr);
  Pipeline(sim.config, Model::Iesi).run(streamsOf(sim, true), nullptr, [&](const DetectionOutcome& o) { tracks.add(o); });
  tracks.finish();
  return tracks.health();
}

void healthFlights(int flights) {
  std::printf("\nHealth check (`tracking.health_nis_limit` %.1f over %.0f s), the orbit with the pod holding its "
              "target, the configuration right until the change:\n\n| flight | flights | warned | largest mean NIS | "
              "time to the first warning after the change (median, largest) |\n|---|---:|---:|---:|---:|\n",
              Config().tracking.health_nis_limit, Config().tracking.health_window_s);
  struct Case {
    const char* name;
    double duration_s;
    int axis;           ///< installation axis remounted 0.2° at 240 s; −1: none
    double pod_latency;  ///< the pod's latency from 240 s (NaN: unchanged)
  };
  const Case cases[] = {{"an hour, nothing changes", 3600.0, -1, NAN},
                        {"0.2° remount in heading at 240 s", 420.0, 0, NAN},
                        {"0.2° remount in pitch at 240 s", 420.0, 1, NAN},
                        {"0.2° remount in roll at 240 s", 420.0, 2, NAN},
                        {"pod latency 10 → 30 ms at 240 s", 420.0, -1, 0.030}};
  for (const Case& c : cases) {
    const int n = c.duration_s > 1000.0 ? std::max(1, flights / 10) : flights;
    int warned = 0;
    double worst = 0.0;
    std::vector<double> delays;
    for (int f = 0; f < n; ++f) {
      Scenario s = scenario("calibration_orbit.yaml", 4000 + f);
      s.pod_mode = "track";
      s.duration_s = c.duration_s;
      if (c.axis >= 0 || std::isfinite(c.pod_latency)) s.change.at_s = 240.0;
      if (c.axis >= 0) s.change.install_deg[c.axis] = 0.2;
      if (std::isfinite(c.pod_latency)) s.change.pod_latency_s = c.pod_latency;
      const TrackLog::HealthLog h = health(s);
      warned += h.first_warning.has_value();
      worst = std::max(worst, h.worst.mean_nis);
      if (h.first_warning) delays.push_back(*h.first_warning - s.start_stamp - s.change.at_s);
    }
    std::sort(delays.begin(), delays.end());
    const std::string delay = delays.empty() ? std::string("–")
                                             : std::to_string(static_cast<int>(std::lround(delays[delays.size() / 2]))) +
                                                   " s, " + std::to_string(static_cast<int>(std::lround(delays.back()))) + " s";
    std::printf("| %s | %d | %d | %.2f | %s |\n", c.name, n, warned, worst, std::isfinite(c.duration_s) && c.axis < 0 && !std::isfinite(c.pod_latency) ? "–" : delay.c_str());
  }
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
  healthFlights(std::max(1, flights / 5));
  return 0;
}
