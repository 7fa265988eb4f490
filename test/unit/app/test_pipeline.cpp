// End to end on simulated flights: noise-free accuracy, honest uncertainty under
// noise, every detection accounted for, faults in the streams.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <vector>

#include "sea_target_geolocation/pipeline.h"
#include "sea_target_geolocation/frame_sequence.h"
#include "sea_target_geolocation/map_writer.h"
#include "sea_target_geolocation/numbers.h"
#include "sea_target_geolocation/plot_data.h"
#include "sea_target_geolocation/surface.h"
#include "sea_target_geolocation/report.h"
#include "sea_target_geolocation/simulator.h"
#include "sea_target_geolocation/stream_csv.h"
#include "sea_target_geolocation/track_log.h"
#include "sea_target_geolocation/truth.h"
#include "test_support.h"

namespace sea_target_geolocation {
namespace {

/// A straight pass at 300 m with targets from 0.5 to 5 km ahead, wide lens.
Scenario longRangePass() {
  Scenario s;
  s.seed = 11;
  s.duration_s = 20.0;
  s.path = "line";
  s.height_m = 300.0;
  s.speed_mps = 40.0;
  s.course_deg = 0.0;
  s.focal_mm = 25.0;
  s.pod_mode = "track";
  s.track_target = 3;
  s.targets = {{1, 1500, -150, 0, 0}, {2, 3000, 100, 0, 0}, {3, 4000, 0, 0.5, 0.3}, {4, 5000, 200, 0, 0},
               {5, 2200, -300, -0.4, 0}};
  s.heading = s.pitch = s.roll = s.pan = s.tilt = AngleNoise{};
  s.position_sigma_m = s.height_sigma_m = s.pixel_sigma_px = 0.0;
  s.config.surface.model = "egm96";
  return s;
}

struct Processed {
  std::vector<DetectionOutcome> outcomes;
  ProcessReport report;
};

Processed process(const Simulation& sim, Model model = Model::Iesi) {
  const RecordedStreams streams = test::streamsOf(sim);
  Processed run;
  const Pipeline pipeline(sim.config, model);
  pipeline.run(streams, &sim.truth, [&](const DetectionOutcome& o) {
    run.outcomes.push_back(o);
    run.outcomes.back().record = nullptr;  // the streams go out of scope
    run.report.add(o);
  });
  return run;
}

TEST(EndToEnd, NoiseFreeFlightWithinFiveCentimetresToFiveKilometres) {
  const Simulation sim = simulate(longRangePass());
  ASSERT_GT(sim.detections.size(), 1000u);
  const Processed run = process(sim);
  ASSERT_EQ(run.outcomes.size(), sim.detections.size());
  double worst = 0.0, farthest = 0.0;
  for (const auto& o : run.outcomes) {
    ASSERT_TRUE(o.result.ok()) << o.result.detail;
    ASSERT_TRUE(o.error.has_value());
    worst = std::max(worst, o.error->error_m);
    farthest = std::max(farthest, o.result.ground_range_m);
  }
  // Interpolating 50 Hz samples of a smooth flight is exact to well under a
  // centimetre here; 5 cm is the bound.
  EXPECT_LT(worst, 0.05);
  EXPECT_GT(farthest, 4900.0);
}

// A three-axis gimbal rolling ±40° through the flight (8°/s at most): its roll travels
// with the pod samples and is interpolated between them, so the noise-free answer
// stays within the same 5 cm (at 36°/s, a 7 s period, the 50 Hz samples' linear
// interpolation alone costs 0.12 m at the far grazing targets); the same flight with
// the roll dropped lands tens of metres off.
TEST(EndToEnd, ARollingGimbalIsFollowedAndDroppingTheRollIsWrong) {
  Scenario s = longRangePass();
  s.gimbal_roll_deg = 40.0;
  s.gimbal_roll_period_s = 30.0;
  Simulation sim = simulate(s);
  double largest_roll = 0.0;
  for (const auto& p : sim.pod) largest_roll = std::max(largest_roll, std::abs(p.pod.roll_deg));
  EXPECT_GT(largest_roll, 39.0);
  double worst = 0.0;
  for (const auto& o : process(sim).outcomes) {
    ASSERT_TRUE(o.result.ok()) << o.result.detail;
    worst = std::max(worst, o.error->error_m);
  }
  EXPECT_LT(worst, 0.05);
  for (auto& p : sim.pod) p.pod.roll_deg = 0.0;
  const Processed unrolled = process(sim);
  EXPECT_GT(unrolled.report.overall().errors_m.percentile(95), 10.0);
}

TEST(EndToEnd, NoisyFlightErrorsMatchTheReportedUncertainty) {
  Scenario s = longRangePass();
  setTable21Noise(s);
  s.position_sigma_m = 0.02;
  s.height_sigma_m = 0.10;
  s.pixel_sigma_px = 1.0;
  // The processing's sigmas describe this flight: no installation error, surface
  // known exactly (it is the same geoid).
  s.config.sigmas.install_deg = 0.0;
  s.config.sigmas.surface_m = 0.0;
  s.config.sigmas.rtk_baseline_m = 0.0;
  const Processed run = process(simulate(s));
  const auto& g = run.report.overall();
  ASSERT_GT(g.errors_m.size(), 1000u);
  const double inside = static_cast<double>(g.inside_cep95) / g.errors_m.size();
  // Interpolation averages two noisy samples, so errors run a little below the
  // per-sample sigma: the circle may hold more than 95 %, never much less.
  EXPECT_GE(inside, 0.93);
  EXPECT_LE(inside, 0.995);
  EXPECT_GT(g.errors_m.percentile(50), 0.2);  // the noise is really there
}

TEST(EndToEnd, EveryDetectionAccountedForThroughDropoutsAndGaps) {
  Scenario s = longRangePass();
  s.ins_dropout = 0.2;
  s.pod_dropout = 0.1;
  Simulation sim = simulate(s);
  // A 2 s INS outage and an INS log that ends 3 s early.
  std::vector<InsSample> ins;
  for (const auto& x : sim.ins) {
    const double t = x.stamp - s.start_stamp;
    if ((t > 8.0 && t < 10.0) || t > 17.0) continue;
    ins.push_back(x);
  }
  sim.ins = ins;
  const Processed run = process(sim);
  EXPECT_EQ(run.outcomes.size(), sim.detections.size());
  const auto& g = run.report.overall();
  std::uint64_t total = 0;
  for (auto c : g.counts) total += c;
  EXPECT_EQ(total, sim.detections.size());
  EXPECT_GT(run.report.count(Status::NoPose), 200u);
  EXPECT_GT(run.report.count(Status::Ok), 1000u);
  for (const auto& o : run.outcomes) {
    if (o.result.ok()) {
      EXPECT_TRUE(std::isfinite(o.result.lat_deg) && std::isfinite(o.result.cep95_m));
    } else {
      EXPECT_STRNE(o.result.detail, "");
    }
  }
}

// --jobs: the same outcomes in the same order on 1, 2 and 5 threads, through batch
// edges that split images, gaps (NO_POSE), unparsed records and the truth errors.
TEST(EndToEnd, SeveralThreadsGiveTheSameOutcomesInTheSameOrder) {
  Scenario s = longRangePass();
  setTable21Noise(s);
  s.ins_dropout = 0.2;
  s.duration_s = 100.0;
  s.speed_mps = 8.0;  // still short of the nearest target at the end
  const Simulation sim = simulate(s);
  ASSERT_GT(sim.detections.size(), 3 * 4096u);  // several batches of the parallel run
  RecordedStreams streams = test::streamsOf(sim);
  auto failure = std::make_shared<RecordFailure>();
  failure->why = "column 'u_px': not a number";
  failure->category = "unreadable row";
  streams.detections[5000].failure = failure;
  auto run = [&](int jobs) {
    std::vector<DetectionOutcome> outcomes;
    std::vector<std::uint64_t> positions;
    Pipeline(sim.config, Model::Iesi).jobs(jobs).run(streams, &sim.truth, [&](const DetectionOutcome& o) {
      outcomes.push_back(o);
      positions.push_back(o.record->position);
    });
    return std::pair(outcomes, positions);
  };
  const auto [one, one_positions] = run(1);
  ASSERT_EQ(one.size(), streams.detections.size());
  for (int jobs : {2, 5}) {
    const auto [many, many_positions] = run(jobs);
    ASSERT_EQ(many.size(), one.size()) << jobs;
    EXPECT_EQ(many_positions, one_positions) << jobs;
    std::size_t no_pose = 0;
    for (std::size_t i = 0; i < one.size(); ++i) {
      const Geolocation &a = one[i].result, &b = many[i].result;
      ASSERT_EQ(a.status, b.status) << i;
      ASSERT_STREQ(a.detail, b.detail) << i;
      no_pose += a.status == Status::NoPose;
      // Bit for bit: the same computation, not merely close.
      ASSERT_EQ(a.lat_deg, b.lat_deg) << i;
      ASSERT_EQ(a.lon_deg, b.lon_deg) << i;
      ASSERT_EQ(a.cep95_m, b.cep95_m) << i;
      ASSERT_EQ(one[i].error.has_value(), many[i].error.has_value()) << i;
      if (one[i].error) {
        ASSERT_EQ(one[i].error->error_m, many[i].error->error_m) << i;
      }
    }
    EXPECT_GT(no_pose, 0u);
    EXPECT_EQ(many[5000].result.status, Status::InvalidInput);
  }
}

TEST(EndToEnd, LatencyIsCompensatedByTheOffsets) {
  Scenario s = longRangePass();
  s.ins_latency_s = 0.040;
  s.pod_latency_s = 0.015;
  const Simulation sim = simulate(s);
  EXPECT_DOUBLE_EQ(sim.config.time_matching.ins_offset_s, -0.040);
  const Processed with = process(sim);
  Simulation uncompensated = sim;
  uncompensated.config.time_matching.ins_offset_s = 0.0;
  uncompensated.config.time_matching.pod_offset_s = 0.0;
  const Processed without = process(uncompensated);
  EXPECT_LT(with.report.overall().errors_m.percentile(95), 0.05);
  EXPECT_GT(without.report.overall().errors_m.percentile(95), 0.5);
}

TEST(EndToEnd, CsvRoundTripGivesTheSameResults) {
  const Simulation sim = simulate(longRangePass());
  const auto dir = std::filesystem::temp_directory_path() / ("seageo_pipeline_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  writeSimulationFiles(sim, dir.string());
  RecordedStreams streams;
  readInsCsv((dir / "ins.csv").string(), streams);
  readPodCsv((dir / "pod.csv").string(), streams);
  streams.detections = readDetectionsCsv((dir / "detections.csv").string());
  const TruthTable truth = readTruthCsv((dir / "truth.csv").string());
  const Config config = loadConfig({(dir / "config.yaml").string()});
  // The same detections streamed from the file (as `process` reads them) give the
  // same outcomes, bit for bit, in the same order, with the same progress to 100 %.
  DetectionCsvReader streamed((dir / "detections.csv").string());
  std::vector<DetectionOutcome> from_stream;
  double last_progress = 0.0;
  Pipeline(config, Model::Iesi)
      .run(streams, streamed, &truth, [&](const DetectionOutcome& o) { from_stream.push_back(o); },
           [&](double fraction) { last_progress = fraction; });
  std::filesystem::remove_all(dir);
  EXPECT_TRUE(streams.rejected_ins.empty() && streams.rejected_pod.empty());
  ASSERT_EQ(streams.detections.size(), sim.detections.size());
  const Processed direct = process(sim);
  std::vector<DetectionOutcome> from_csv;
  Pipeline(config, Model::Iesi).run(streams, &truth, [&](const DetectionOutcome& o) { from_csv.push_back(o); });
  ASSERT_EQ(from_csv.size(), direct.outcomes.size());
  ASSERT_EQ(from_stream.size(), from_csv.size());
  EXPECT_EQ(last_progress, 1.0);
  for (std::size_t i = 0; i < from_csv.size(); ++i) {
    EXPECT_EQ(from_stream[i].result.ecef, from_csv[i].result.ecef) << i;
    EXPECT_EQ(from_stream[i].result.cep95_m, from_csv[i].result.cep95_m) << i;
  }
  for (std::size_t i = 0; i < from_csv.size(); ++i) {
    // CSV keeps 1e-10° and 1e-6°: the same answer to a millimetre.
    EXPECT_LT((from_csv[i].result.ecef - direct.outcomes[i].result.ecef).norm(), 0.001) << i;
  }
}

std::string tracksCsvOf(const Simulation& sim, const RecordedStreams& streams) {
  std::string csv;
  TrackLog tracks(sim.config.tracking, &sim.truth, [&](const TrackLog::Row& row) { tracks.appendCsv(csv, row); });
  Pipeline(sim.config, Model::Iesi).run(streams, &sim.truth, [&](const DetectionOutcome& o) { tracks.add(o); });
  tracks.finish();
  return tracks.csvHeader() + csv;
}

TEST(Tracks, TheSameWhateverTheOrderOfTheDetectionsWithinTheReorderWindow) {
  // A detector's log need not be in time order: shuffled within 0.9 s (under
  // tracking.reorder_s), the detections are tracked in time order all the same, and
  // the tracks are those of the ordered log. Shuffled over 3 s, some come too late.
  Scenario s = longRangePass();
  setTable21Noise(s);
  const Simulation sim = simulate(s);
  RecordedStreams streams = test::streamsOf(sim);
  const std::string in_order = tracksCsvOf(sim, streams);
  EXPECT_GT(std::count(in_order.begin(), in_order.end(), '\n'), 5 * 19);  // five targets, a row a second
  auto shuffled = [&](double span_s) {
    RecordedStreams copy = streams;
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> jitter(0.0, span_s);
    std::vector<std::pair<double, std::size_t>> keys;
    for (std::size_t i = 0; i < copy.detections.size(); ++i) keys.emplace_back(copy.detections[i].detection.stamp + jitter(rng), i);
    std::sort(keys.begin(), keys.end());
    std::vector<DetectionRecord> reordered;
    for (const auto& [key, i] : keys) reordered.push_back(copy.detections[i]);
    copy.detections = reordered;
    return copy;
  };
  EXPECT_EQ(tracksCsvOf(sim, shuffled(0.9)), in_order);
  EXPECT_NE(tracksCsvOf(sim, shuffled(3.0)), in_order);
}

TEST(Tracks, TheCorrelatedCovarianceIsThePartOfTheInputsThatStay) {
  // With every INS and pod error white (correlated_* false) and no installation or
  // surface error, nothing stays: the correlated part is zero and the tracks may
  // average everything; with the INS correlated it is part of the whole, never more.
  Scenario s = longRangePass();
  setTable21Noise(s);
  s.duration_s = 2.0;
  s.config.sigmas.install_deg = 0.0;
  s.config.sigmas.surface_m = 0.0;
  s.config.tracking.correlated_ins = false;
  Simulation sim = simulate(s);
  const RecordedStreams streams = test::streamsOf(sim);
  std::size_t ok = 0;
  Pipeline(sim.config, Model::Iesi).run(streams, nullptr, [&](const DetectionOutcome& o) {
    if (!o.result.ok()) return;
    ++ok;
    EXPECT_EQ(o.result.correlated_covariance.norm(), 0.0);
  });
  sim.config.tracking.correlated_ins = true;
  Pipeline(sim.config, Model::Iesi).run(streams, nullptr, [&](const DetectionOutcome& o) {
    if (!o.result.ok()) return;
    const Eigen::Matrix2d rest = o.result.covariance() - o.result.correlated_covariance;
    EXPECT_GT(o.result.correlated_covariance.trace(), 0.0);
    // What is left is the pixel's and the pod's part: still a covariance (1e-9 m² of rounding).
    EXPECT_GT(rest.trace(), 0.0);
    EXPECT_GT(rest.determinant(), -1e-9);
  });
  EXPECT_GT(ok, 100u);
}

TEST(Simulator, SameSeedSameFlightOtherSeedOtherNoise) {
  Scenario s = longRangePass();
  setTable21Noise(s);
  const Simulation a = simulate(s), b = simulate(s);
  s.seed = 12;
  const Simulation c = simulate(s);
  ASSERT_EQ(a.ins.size(), b.ins.size());
  for (std::size_t i = 0; i < a.ins.size(); ++i) ASSERT_EQ(a.ins[i].pose.heading_deg, b.ins[i].pose.heading_deg);
  EXPECT_NE(a.ins[5].pose.heading_deg, c.ins[5].pose.heading_deg);
}

TEST(Simulator, OnlyTargetsInViewAreDetected) {
  Scenario s = longRangePass();
  s.targets.push_back({9, -3000, 0, 0, 0});  // behind the camera
  s.targets.push_back({10, 80000, 0, 0, 0});  // beyond the horizon of a 300 m platform (62 km)
  const Simulation sim = simulate(s);
  for (const auto& d : sim.detections) {
    EXPECT_NE(d.target_id, 9);
    EXPECT_NE(d.target_id, 10);
  }
}

// The maps keep bounded memory: thinned multi-points, running means. A synthetic run
// across the antimeridian checks the thinning, the counts and the mean exactly.
// Issue 12: absurd rates ran out of memory; scenarios are as strict as configurations.
TEST(Simulator, ScenariosWithinLimitsAndStrictYaml) {
  const auto path = std::filesystem::temp_directory_path() / ("seageo_scenario_" + std::to_string(::getpid()) + ".yaml");
  auto error = [&](const std::string& yaml) {
    std::ofstream(path) << yaml;
    try {
      loadScenario(path.string());
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("duration_s: 3600\nrates: {ins_hz: 10000}\n").find("36000000 INS samples (duration_s × rates): at most"),
            std::string::npos);
  EXPECT_NE(error("rates: {pod_hz: 1e6}\n").find("must be at most 10000 Hz"), std::string::npos);
  EXPECT_NE(error("seed: 1\nseed: 2\n").find(":2: key 'seed': given twice"), std::string::npos);
  EXPECT_NE(error("noise: {none: \"true\"}\n").find("the quoted string"), std::string::npos);
  EXPECT_NE(error("config:\n  surface: {modle: egm96}\n").find("key 'surface.modle': unknown key"), std::string::npos);
  EXPECT_EQ(error("duration_s: 10\ntargets: [{id: 4, north_m: 100}]\n"), "");
  std::filesystem::remove(path);
}

TEST(MapWriter, ThinsLongRunsAndKeepsTheExactMean) {
  DetectionRecord record;
  record.detection.target_id = 4;
  auto outcome = [&record](double lat, double lon, double cep95) {
    DetectionOutcome o;
    o.record = &record;
    o.result.status = Status::Ok;
    o.result.lat_deg = lat;
    o.result.lon_deg = lon;
    o.result.cep95_m = cep95;
    return o;
  };
  MapWriter map(/*max_individual_points=*/50, /*max_points_per_target=*/100);
  const int n = 1037;
  double lat_sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const double lat = 10.0 + 1e-4 * i, lon = i % 2 ? 179.9999 : -179.9999;
    lat_sum += lat;
    map.add(outcome(lat, lon, 2.0 + i % 3));
    DetectionOutcome failed = outcome(0, 0, 0);
    failed.result.status = Status::NoPose;
    map.add(failed);  // not on the map
  }
  ASSERT_EQ(map.targets().size(), 1u);
  const MapWriter::Target& t = map.targets().at(4);
  EXPECT_EQ(t.count, static_cast<std::uint64_t>(n));
  EXPECT_FALSE(map.individual());
  EXPECT_TRUE(t.individual.empty());  // released once the run had too many
  // Stride 16: 1037 estimates → indices 0, 16, …, 1024, 65 points (≤ 100).
  EXPECT_EQ(t.every, 16u);
  ASSERT_EQ(t.thinned.size(), 65u);
  EXPECT_DOUBLE_EQ(t.thinned[3][0], 10.0 + 1e-4 * 48);
  EXPECT_DOUBLE_EQ(t.thinned.back()[0], 10.0 + 1e-4 * 1024);
  EXPECT_DOUBLE_EQ(t.lat_sum / n, lat_sum / n);
  // 519 estimates at −179.9999°, 518 at +179.9999° (0.0002° east of them, not 359.9998° west).
  EXPECT_NEAR(wrapDeg180(t.first_lon + t.lon_offset_sum / n), -179.9999 - 0.0002 * 518 / n, 1e-9);
  EXPECT_NEAR(t.cep95_sum / n, 3.0, 0.01);
  const std::string geojson = map.geojson();
  EXPECT_NE(geojson.find("\"count\":1037,\"every\":16"), std::string::npos);
  EXPECT_EQ(geojson.find("\"kind\":\"estimate\","), std::string::npos);  // no individual points
  // KML: a tenth of the GeoJSON's limit, 10 points here (every 7th of 65).
  const std::string kml = map.kml();
  std::size_t points = 0;
  for (std::size_t at = kml.find("<Point>"); at != std::string::npos; at = kml.find("<Point>", at + 1)) ++points;
  EXPECT_EQ(points, 10u);
}

TEST(MapWriter, ShortRunsGetIndividualPointsWithTheirUncertainty) {
  DetectionRecord record;
  record.detection.target_id = 1;
  MapWriter map(/*max_individual_points=*/50);
  for (int i = 0; i < 50; ++i) {
    DetectionOutcome o;
    o.record = &record;
    o.result.status = Status::Ok;
    o.result.lat_deg = 38.9;
    o.result.lon_deg = 121.6 + 1e-5 * i;
    o.result.cep95_m = 4.25;
    TruthError error;
    error.error_m = 1.5;
    o.error = error;
    map.add(o);
  }
  EXPECT_TRUE(map.individual());
  EXPECT_EQ(map.targets().at(1).individual.size(), 50u);
  const std::string geojson = map.geojson();
  std::size_t points = 0;
  for (std::size_t at = geojson.find("\"kind\":\"estimate\","); at != std::string::npos;
       at = geojson.find("\"kind\":\"estimate\",", at + 1)) {
    ++points;
  }
  EXPECT_EQ(points, 50u);
  EXPECT_NE(geojson.find("\"cep95_m\":4.250,\"error_m\":1.500"), std::string::npos);
}

TEST(FrameSequence, SkippedNumbersAreLostImagesAndStepsBackAreRestarts) {
  FrameSequence frames;
  for (std::int64_t f : {10, 11, 12, 15, 16}) frames.add(f);
  EXPECT_EQ(frames.images(), 5u);
  EXPECT_EQ(frames.skipped(), 2u);  // 13, 14
  EXPECT_EQ(frames.restarts(), 0u);
  frames.add(16);  // a repeat
  frames.add(1);   // the detector started again
  frames.add(2);
  EXPECT_EQ(frames.skipped(), 2u);
  EXPECT_EQ(frames.restarts(), 2u);
  // A jump past kMaxSkip (a new numbering), and the extremes of int64: restarts, no overflow.
  frames.add(2 + FrameSequence::kMaxSkip + 1);
  frames.add(std::numeric_limits<std::int64_t>::min());
  frames.add(std::numeric_limits<std::int64_t>::max());
  EXPECT_EQ(frames.restarts(), 5u);
  EXPECT_EQ(frames.skipped(), 2u);
  // Resumed after an earlier instance's last frame: the images in between were lost.
  FrameSequence resumed;
  resumed.resumeAfter(100);
  resumed.add(104);
  EXPECT_EQ(resumed.skipped(), 3u);
  EXPECT_EQ(resumed.images(), 1u);
}

// The report's percentiles: exact while a group holds up to Distribution::kExact
// values (every bundled scenario and test), then from a histogram whose bins are
// 1/1024 of an octave: within 0.1 % of the exact percentile, in memory that does not
// grow with the number of detections (issue 12: --truth grew ~55 B a detection).
TEST(Percentiles, ExactUpToTheCapThenWithinATenthOfAPercent) {
  std::mt19937_64 rng(12);
  std::lognormal_distribution<double> errors(2.0, 1.0);  // metres: median ~7 m, long tail
  for (std::size_t n : {0, 1, 2, 3, 20, 101, 4097, static_cast<int>(Distribution::kExact),
                        static_cast<int>(Distribution::kExact) + 1, 1000000}) {
    Distribution d;
    std::vector<double> values(n);
    for (auto& v : values) {
      v = errors(rng);
      d.add(v);
    }
    std::sort(values.begin(), values.end());
    EXPECT_EQ(d.exact(), n <= Distribution::kExact);
    for (double p : {0.0, 50.0, 95.0, 100.0}) {
      const double exact = sortedPercentile(values, p);
      if (d.exact() || p == 0.0 || p == 100.0) {
        ASSERT_EQ(d.percentile(p), exact) << "n " << n << " p " << p;
      } else {
        ASSERT_NEAR(d.percentile(p), exact, 1e-3 * exact) << "n " << n << " p " << p;
      }
    }
  }
}

// A histogram bin holds two bytes and carries past 65 535 elsewhere: a long run that
// puts 150 000 values in one bin (a fixed error, a stuck sensor) keeps every count.
TEST(Percentiles, ABinPastSixtyFiveThousandKeepsItsCount) {
  Distribution d;
  for (int i = 0; i < 150000; ++i) d.add(5.0);
  for (int i = 0; i < 50000; ++i) d.add(10.0);
  ASSERT_FALSE(d.exact());
  EXPECT_EQ(d.size(), 200000u);
  const auto counts = d.histogram(0.0, 20.0, 4);
  EXPECT_EQ(counts, (std::vector<std::uint64_t>{0, 150000, 50000, 0, 0, 0}));
  // 5.0 opens a bin 4/1024 m wide ([4, 8) in 1024 steps): the median is in it; the
  // 76th percentile is in the last bin, clamped to the largest value.
  for (double p : {50.0, 74.0}) {
    EXPECT_GE(d.percentile(p), 5.0);
    EXPECT_LT(d.percentile(p), 5.0 + 4.0 / 1024);
  }
  EXPECT_EQ(d.percentile(76.0), 10.0);
}

// A report keeps each target's errors and forms the overall distribution by merging
// them: that must equal adding every value to one distribution, in every state the
// parts and the whole can be in (both exact, exact parts whose union is past the cap,
// histograms with carries, an exact part merged into a histogram, empty parts).
TEST(Percentiles, MergingPartsEqualsAddingEveryValue) {
  std::mt19937_64 rng(17);
  std::lognormal_distribution<double> errors(2.0, 1.0);
  const std::vector<std::vector<std::size_t>> splits{
      {0, 0}, {10, 0, 7}, {30000, 30000}, {40000, 40000}, {Distribution::kExact, 1}, {200000, 3, 0, 90000}};
  for (const auto& sizes : splits) {
    for (bool stuck : {false, true}) {  // stuck: most values in one bin, past 65 535 in it
      Distribution whole, merged;
      std::vector<Distribution> parts(sizes.size());
      for (std::size_t k = 0; k < sizes.size(); ++k) {
        for (std::size_t i = 0; i < sizes[k]; ++i) {
          const double v = stuck && i % 4 != 0 ? 5.0 : errors(rng);
          parts[k].add(v);
          whole.add(v);
        }
      }
      for (const auto& part : parts) merged.merge(part);
      SCOPED_TRACE(testing::Message() << "parts of " << sizes[0] << "… stuck " << stuck);
      ASSERT_EQ(merged.size(), whole.size());
      ASSERT_EQ(merged.exact(), whole.exact());
      for (double p : {0.0, 1.0, 50.0, 95.0, 99.9, 100.0}) ASSERT_EQ(merged.percentile(p), whole.percentile(p)) << p;
      if (!whole.empty()) {
        ASSERT_EQ(merged.histogram(0.0, whole.percentile(99), 40), whole.histogram(0.0, whole.percentile(99), 40));
      }
    }
  }
}

// The histogram the error plot draws: exact counts while exact, then shared out of the
// fine bins (0.07 % of the value wide) by overlap: only the two fine bins that straddle
// a plot bin's edges can be split wrongly, each at most 1/24 of a plot bin here (14 mm
// at 20 m against 0.33 m), so a count is within 8 % of the exact one and none is lost.
TEST(Percentiles, HistogramCountsEqualTheValuesInEachBin) {
  std::mt19937_64 rng(16);
  std::lognormal_distribution<double> errors(1.5, 0.8);
  for (std::size_t n : {std::size_t{1000}, Distribution::kExact + 1, std::size_t{400000}}) {
    Distribution d;
    std::vector<double> values(n);
    for (auto& v : values) {
      v = errors(rng);
      d.add(v);
    }
    const double top = d.percentile(99.5);
    const int bins = 60;
    const auto counts = d.histogram(0.0, top, bins);
    ASSERT_EQ(counts.size(), static_cast<std::size_t>(bins) + 2);
    std::vector<std::uint64_t> expected(counts.size(), 0);
    for (double v : values) {
      expected[v >= top ? bins + 1 : static_cast<std::size_t>(std::min(v / (top / bins), bins - 1.0))]++;
    }
    std::uint64_t total = 0;
    for (std::size_t k = 0; k < counts.size(); ++k) {
      total += counts[k];
      if (d.exact()) {
        EXPECT_EQ(counts[k], expected[k]) << "n " << n << " bin " << k;
      } else {
        EXPECT_NEAR(static_cast<double>(counts[k]), static_cast<double>(expected[k]),
                    3.0 + 0.08 * static_cast<double>(expected[k]))
            << "n " << n << " bin " << k;
      }
    }
    EXPECT_NEAR(static_cast<double>(total), static_cast<double>(n), d.exact() ? 0.0 : 0.5 * (bins + 2));
    EXPECT_EQ(counts[static_cast<std::size_t>(bins)], 0u);  // nothing below 0
  }
}

/// The JSON number after "key": in text (the first one).
double jsonNumber(const std::string& text, const std::string& key) {
  const std::size_t at = text.find("\"" + key + "\":");
  if (at == std::string::npos) return std::numeric_limits<double>::quiet_NaN();
  return std::stod(text.substr(at + key.size() + 3));
}

TEST(PlotData, TheHistogramsPercentilesAreTheReportsAndEveryValueIsANumber) {
  Scenario s = longRangePass();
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
  map.addPlatformTrack(streams.ins, InsHeightModel(config), *makeGeoidModel("egm96"));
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

// RFC 7946: GeoJSON heights are above the ellipsoid; KML's `absolute` is above mean sea
// level. INS heights recorded as MSL: GeoJSON gets them + N, KML as recorded.
TEST(MapWriter, PlatformHeightsAreEllipsoidalInGeojsonAndMslInKml) {
  Config config;
  config.ins_height_reference = HeightReference::Msl;
  InsSample sample;
  sample.stamp = 1682899200.0;
  sample.pose.lat_deg = 38.8786;
  sample.pose.lon_deg = 121.6032;
  sample.pose.height_m = 150.0;
  const auto egm96 = makeGeoidModel("egm96");
  const double n = egm96->undulation(sample.pose.lat_deg, sample.pose.lon_deg);  // ≈ 9 m: far above 1 cm
  MapWriter map;
  map.addPlatformTrack({sample}, InsHeightModel(config), *egm96);
  EXPECT_NE(map.geojson().find("[121.603200000,38.878600000," + fixed(150.0 + n, 2) + "]"), std::string::npos);
  const std::string kml = map.kml();
  EXPECT_NE(kml.find("<altitudeMode>absolute</altitudeMode><coordinates>121.603200000,38.878600000,150.00 "),
            std::string::npos)
      << kml;
  EXPECT_NE(kml.find("<begin>2023-05-01T00:00:00.0Z</begin>"), std::string::npos) << kml;
}

}  // namespace
}  // namespace sea_target_geolocation
