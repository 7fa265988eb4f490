// The pipeline end to end on simulated flights: noise-free accuracy, honest uncertainty
// under noise, every detection accounted for, threads, latency, the tracks, the filter.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <random>
#include <vector>

#include "sea_target_geolocation/app/pipeline.h"
#include "sea_target_geolocation/app/simulator.h"
#include "sea_target_geolocation/io/config_yaml.h"
#include "sea_target_geolocation/io/scenario.h"
#include "sea_target_geolocation/io/stream_csv.h"
#include "sea_target_geolocation/io/truth.h"
#include "sea_target_geolocation/reporting/report.h"
#include "sea_target_geolocation/reporting/track_log.h"
#include "support.h"

namespace sea_target_geolocation {
namespace {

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
  const Simulation sim = simulate(test::longRangePass());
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
  // centimetre here; 5 cm is the bound asked of time matching.
  EXPECT_LT(worst, 0.05);
  EXPECT_GT(farthest, 4900.0);
}

// A three-axis gimbal rolling ±40° through the flight (8°/s at most): its roll travels
// with the pod samples and is interpolated between them, so the noise-free answer
// stays within the same 5 cm (at 36°/s, a 7 s period, the 50 Hz samples' linear
// interpolation alone costs 0.12 m at the far grazing targets); the same flight with
// the roll dropped lands tens of metres off.
TEST(EndToEnd, ARollingGimbalIsFollowedAndDroppingTheRollIsWrong) {
  Scenario s = test::longRangePass();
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
  Scenario s = test::longRangePass();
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
  Scenario s = test::longRangePass();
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
  Scenario s = test::longRangePass();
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
  Scenario s = test::longRangePass();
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
  const Simulation sim = simulate(test::longRangePass());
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
  // A detector's log need not be in time order: shuffled within 90 % of
  // tracking.reorder_s, the detections are tracked in time order all the same, and
  // the tracks are those of the ordered log. Shuffled over 6 windows, some come too late.
  Scenario s = test::longRangePass();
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
  const double window = sim.config.tracking.reorder_s;
  ASSERT_GT(window, 0.0);
  EXPECT_EQ(tracksCsvOf(sim, shuffled(0.9 * window)), in_order);
  EXPECT_NE(tracksCsvOf(sim, shuffled(6.0 * window)), in_order);
}

TEST(Tracks, TheCorrelatedCovarianceIsThePartOfTheInputsThatStay) {
  // With every INS and pod error white (correlated_* false) and no installation,
  // surface or refraction error, nothing stays: the correlated part is zero and the
  // tracks may average everything; with the INS correlated it is part of the whole,
  // never more.
  Scenario s = test::longRangePass();
  setTable21Noise(s);
  s.duration_s = 2.0;
  s.config.sigmas.install_deg = 0.0;
  s.config.sigmas.surface_m = 0.0;
  s.config.sigmas.refraction_k = 0.0;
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

TEST(FilteredFlight, MemsGradeNoiseP95AtLeastThirtyPercentLower) {
  Scenario s;
  s.seed = 21;
  s.duration_s = 120;
  s.path = "orbit";
  s.height_m = 200;
  s.speed_mps = 25;
  s.radius_m = 1500;
  s.wobble_heading_deg = 0.5;
  s.wobble_pitch_deg = 0.8;
  s.wobble_roll_deg = 1.5;
  s.wobble_period_s = 9;
  s.focal_mm = 35;
  s.targets = {{1, 300, 200, 0, 0}, {2, 360, 130, 0, 0}, {3, 230, 280, 0, 0}};
  // MEMS grade: 0.1° white on every angle at 50 Hz, plus the Table 2.1 accuracies as biases.
  s.heading = {0.1, 0.04, 0.0};
  s.pitch = {0.1, 0.02, 0.0};
  s.roll = {0.1, 0.02, 0.0};
  s.pan = {0.1, 0.02, 0.0};
  s.tilt = {0.1, 0.02, 0.0};
  s.config.surface.model = "egm96";
  const Simulation sim = simulate(s);
  const RecordedStreams streams = test::streamsOf(sim);
  auto p95 = [&](bool filtered) {
    Config config = sim.config;
    config.filter.enabled = filtered;
    ProcessReport report;
    const auto summary = Pipeline(config, Model::Iesi).run(streams, &sim.truth, [&](const DetectionOutcome& o) { report.add(o); });
    if (filtered) {
      EXPECT_NEAR(summary.nis.mean, 1.0, 0.3);
    }
    EXPECT_EQ(report.count(Status::Ok), sim.detections.size());
    return report.overall().rel_errors.percentile(95);
  };
  const double without = p95(false), with = p95(true);
  EXPECT_LT(with, 0.7 * without) << "p95 relative error without " << without << ", with " << with;
}

}  // namespace
}  // namespace sea_target_geolocation
