// A simulated flight through MISB ST 0601 and back, and packets without a pose refused
// by name.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "sea_target_geolocation/app/pipeline.h"
#include "sea_target_geolocation/app/simulator.h"
#include "sea_target_geolocation/io/klv.h"
#include "sea_target_geolocation/io/klv_streams.h"
#include "sea_target_geolocation/io/stream_csv.h"

namespace sea_target_geolocation {
namespace {

/// The outcomes of a run, by detection.
std::vector<DetectionOutcome> outcomesOf(const Config& config, const RecordedStreams& streams, DetectionSource& detections,
                                         const TruthTable& truth) {
  std::vector<DetectionOutcome> out;
  Pipeline(config, Model::Iesi).run(streams, detections, &truth, [&](const DetectionOutcome& o) {
    out.push_back(o);
    out.back().record = nullptr;
  });
  return out;
}

// Our own flight through ST 0601 and back: a pod installed the reference way (pan
// counted ccw from aft) on a rolling three-axis gimbal, written as KLV (the gimbal
// turned into ST 0601's relative azimuth/elevation/roll under an identity
// installation) and processed with the standard's conventions, lands where the CSV
// run lands, within the quantisation: the platform heading's 16 bits (±0.0027°) turn
// the line of sight by up to 4.8e-5 rad, i.e. ground range × 4.8e-5 across it; the
// rest (4.2e-8° positions, 1/128 m heights, 0.0014° fields of view) is millimetres.
TEST(KlvFlight, OurFlightThroughSt0601LandsWithinTheQuantisation) {
  Scenario s;
  s.seed = 21;
  s.duration_s = 12.0;
  s.path = "orbit";
  s.height_m = 400.0;
  s.focal_mm = 50.0;
  s.gimbal_roll_deg = 30.0;
  s.gimbal_roll_period_s = 9.0;
  s.targets = {{1, 2500, 300, 0, 0}, {2, 3200, -200, 0.3, -0.2}};
  const Simulation sim = simulate(s);
  const std::string dir = ::testing::TempDir() + "/klv_flight_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  writeSimulationFiles(sim, dir);

  const auto csv = openCsvInput(dir + "/ins.csv", dir + "/pod.csv", dir + "/detections.csv");
  const auto csv_detections = csv->detections();
  const auto expected = outcomesOf(sim.config, csv->streams, *csv_detections, sim.truth);
  Config klv_config = sim.config;
  applyKlvConventions(klv_config);
  for (const char* file : {"flight.klv", "flight.ts"}) {
    const auto klv = openKlvInput(dir + "/" + file, dir + "/detections.csv", klv_config);
    EXPECT_EQ(klv->stats.bad_checksum + klv->stats.malformed, 0u);
    EXPECT_GT(klv->streams.pod.size(), 300u);
    EXPECT_TRUE(klv->streams.rejected_ins.empty() && klv->streams.rejected_pod.empty());
    const auto klv_detections = klv->detections();
    const auto got = outcomesOf(klv_config, klv->streams, *klv_detections, sim.truth);
    ASSERT_EQ(got.size(), expected.size());
    double worst_ratio = 0.0, largest_roll = 0.0;
    for (std::size_t i = 0; i < got.size(); ++i) {
      ASSERT_EQ(got[i].result.status, expected[i].result.status) << i;
      if (!expected[i].result.ok()) continue;
      const double d = geodesicDistance(got[i].result.lat_deg, got[i].result.lon_deg, expected[i].result.lat_deg,
                                        expected[i].result.lon_deg);
      const double bound = 1.2 * expected[i].result.ground_range_m * 4.8e-5 + 0.02;
      EXPECT_LT(d, bound) << file << " detection " << i;
      worst_ratio = std::max(worst_ratio, d / bound);
    }
    for (const auto& p : klv->streams.pod) largest_roll = std::max(largest_roll, std::abs(p.pod.roll_deg));
    EXPECT_GT(largest_roll, 29.0) << file;  // the roll travelled
    EXPECT_GT(worst_ratio, 0.05) << file;    // the quantisation is really there
    // The producer's frame centre is our own: the consistency report shows only the
    // quantisation too (< 0.5 m at these ranges).
    const auto consistency = klvConsistency(klv_config, *klv);
    ASSERT_FALSE(consistency.empty());
    for (const auto& c : consistency) {
      ASSERT_TRUE(c.distance_m.has_value());
      EXPECT_LT(*c.distance_m, 0.5);
      EXPECT_LT(std::abs(*c.slant_difference_m), 0.5);
    }
  }
  std::filesystem::remove_all(dir);
}

// A packet that lacks what a sample needs is refused with the reason, never
// guessed; the other packet of the file still serves.
TEST(KlvFlight, PacketsWithoutAPoseAreRefusedByName) {
  klv::UasPacket full;
  full.time_us = 1682906400000000u;
  full.platform_heading_deg = 10.0;
  full.platform_pitch_deg = 1.0;
  full.platform_roll_deg = -2.0;
  full.sensor_lat_deg = 38.9;
  full.sensor_lon_deg = 121.6;
  full.sensor_msl_m = 300.0;
  full.relative_azimuth_deg = 350.0;
  full.relative_elevation_deg = -10.0;
  full.hfov_deg = 10.0;
  klv::UasPacket no_fov = full, no_time = full;
  no_fov.time_us = *full.time_us + 40000;
  no_fov.hfov_deg.reset();
  no_time.time_us.reset();
  const std::string dir = ::testing::TempDir() + "/klv_refused_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  {
    std::ofstream out(dir + "/f.klv", std::ios::binary);
    for (const auto* k : {&full, &no_fov, &no_time}) {
      const auto b = klv::encode(*k);
      out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
    }
    std::ofstream(dir + "/d.csv") << "stamp,frame,target_id,u_px,v_px\n1682906400.000000,1,1,320,256\n";
  }
  Config config;
  applyKlvConventions(config);
  const auto input = openKlvInput(dir + "/f.klv", dir + "/d.csv", config);
  EXPECT_EQ(input->streams.ins.size(), 2u);
  ASSERT_EQ(input->streams.pod.size(), 1u);
  EXPECT_NEAR(input->streams.pod[0].pod.pan_deg, -10.0, 1e-7);  // 350° cw is −10° (8.4e-8° codes)
  EXPECT_NEAR(input->streams.pod[0].pod.focal_mm, 0.5 * 640 * 0.015 / std::tan(deg2rad(5.0)), 0.01);
  EXPECT_EQ(input->streams.rejected_pod.count, 2u);
  EXPECT_EQ(input->streams.rejected_pod.reasons.count("no horizontal field of view (tag 16)"), 1u);
  EXPECT_EQ(input->streams.rejected_ins.reasons.count("no precision time stamp (tag 2)"), 1u);
  // MSL (tag 15) went through the geoid: EGM96 is +9 m here.
  EXPECT_NEAR(input->streams.ins[0].pose.height_m - 300.0, 9.0, 1.0);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace sea_target_geolocation
