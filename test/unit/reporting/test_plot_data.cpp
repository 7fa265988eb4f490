// The plot data: its histograms and percentiles are the report's, every value a number.
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "sea_target_geolocation/app/pipeline.h"
#include "sea_target_geolocation/core/numbers.h"
#include "sea_target_geolocation/io/geoid_files.h"
#include "sea_target_geolocation/reporting/map_writer.h"
#include "sea_target_geolocation/reporting/plot_data.h"
#include "sea_target_geolocation/reporting/report.h"
#include "support.h"

namespace sea_target_geolocation {
namespace {

/// The JSON number after "key": in text (the first one).
double jsonNumber(const std::string& text, const std::string& key) {
  const std::size_t at = text.find("\"" + key + "\":");
  if (at == std::string::npos) return std::numeric_limits<double>::quiet_NaN();
  return std::stod(text.substr(at + key.size() + 3));
}

TEST(PlotData, TheHistogramsPercentilesAreTheReportsAndEveryValueIsANumber) {
  Scenario s = test::longRangePass();
  setTable21Noise(s);
  s.pixel_sigma_px = 1.0;
  const Simulation sim = simulate(s);
  const Config& config = sim.config;
  const RecordedStreams streams = test::streamsOf(sim);
  const TruthTable& truth = sim.truth;
  ProcessReport report;
  MapWriter map;
  ErrorSamples samples(500);
  report.addTargets(truth.targets());
  Pipeline(config, Model::Iesi).run(streams, &truth, [&](const DetectionOutcome& o) {
    report.add(o);
    map.add(o);
    samples.add(o);
  });
  map.addPlatformTrack(streams.ins, InsHeightModel(config, loadGeoidGrids(config).ins), *makeGeoidModel("egm96"));
  map.addTruth(truth);
  const std::string json = plotDataJson(report, map, samples, nullptr);
  EXPECT_EQ(jsonNumber(json, "p50"), std::stod(fixed(report.overall().errors_m.percentile(50), 4)));
  EXPECT_EQ(jsonNumber(json, "p95"), std::stod(fixed(report.overall().errors_m.percentile(95), 4)));
  EXPECT_EQ(jsonNumber(json, "count"), static_cast<double>(report.overall().errors_m.size()));
  EXPECT_LE(samples.points().size(), 500u);
  EXPECT_GT(samples.points().size(), 250u);  // evenly thinned, not cut short
  EXPECT_EQ(json.find("nan"), std::string::npos);
  EXPECT_EQ(json.find("inf"), std::string::npos);
  EXPECT_NE(json.find("\"platform\":[["), std::string::npos);
  EXPECT_NE(json.find("\"truth\":[{\"id\":"), std::string::npos);
}

}  // namespace
}  // namespace sea_target_geolocation
