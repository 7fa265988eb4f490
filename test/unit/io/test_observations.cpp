// The observations CSV: every row back with its line, optional columns, truth.
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "sea_target_geolocation/io/csv.h"
#include "sea_target_geolocation/io/observations.h"
#include "sea_target_geolocation/io/stream_csv.h"

namespace sea_target_geolocation {
namespace {

const char* kHeader =
    "id,ins_lat_deg,ins_lon_deg,ins_height_m,heading_deg,pitch_deg,roll_deg,pan_deg,tilt_deg,focal_mm,u_px,v_px";

TEST(Observations, EveryRowComesBackWithItsLineAndAnyErrorNamed) {
  std::string text = std::string(kHeader) + ",surface_height_m\n";
  text += "ok,38.8,121.6,86.9,246.5,-0.2,2.1,36.9,1.8,50,240,336,\n";   // empty surface = model
  text += "surveyed,38.8,121.6,86.9,246.5,-0.2,2.1,36.9,1.8,50,240,336,12.5\n";
  text += "bad,38.8,121.6,86.9,north,-0.2,2.1,36.9,1.8,50,240,336,\n";
  text += "short,38.8,121.6\n";
  text += "nan,38.8,121.6,nan,246.5,-0.2,2.1,36.9,1.8,50,240,336,\n";
  CsvReader reader = CsvReader::fromText(text, "obs.csv");
  const auto records = readObservations(reader, false);
  ASSERT_EQ(records.size(), 5u);
  EXPECT_TRUE(records[0].parsed());
  EXPECT_FALSE(records[0].observation.surface_height_m.has_value());
  EXPECT_DOUBLE_EQ(*records[1].observation.surface_height_m, 12.5);
  EXPECT_FALSE(records[2].parsed());
  EXPECT_NE(records[2].parse_error.find("heading_deg"), std::string::npos);
  EXPECT_EQ(records[2].line, 4u);
  EXPECT_FALSE(records[3].parsed());
  EXPECT_EQ(records[3].id, "short");
  // NaN parses; the locator turns it into INVALID_INPUT.
  EXPECT_TRUE(records[4].parsed());
}

// A three-axis gimbal: roll_deg in pod.csv and pod_roll_deg in observations (their
// roll_deg is the INS's), optional, written only when a roll is not zero.
TEST(Observations, GimbalRollIsAnOptionalColumn) {
  std::string text = std::string(kHeader) + ",pod_roll_deg\n";
  text += "a,38.8,121.6,86.9,246.5,-0.2,2.1,36.9,1.8,50,240,336,-12.5\n";
  CsvReader reader = CsvReader::fromText(text, "obs.csv");
  const auto records = readObservations(reader, false);
  ASSERT_EQ(records.size(), 1u);
  EXPECT_EQ(records[0].observation.pod.roll_deg, -12.5);
  EXPECT_EQ(records[0].observation.ins.roll_deg, 2.1);

  const std::string dir = ::testing::TempDir();
  std::vector<PodSample> pod{{10.0, {30.0, -5.0, 50.0}}, {10.02, {30.5, -5.5, 50.0}}};
  writePodCsv(dir + "/two_axis.csv", pod);
  std::ifstream two_axis(dir + "/two_axis.csv");
  std::string header;
  std::getline(two_axis, header);
  EXPECT_EQ(header, "stamp,pan_deg,tilt_deg,focal_mm");
  pod[1].pod.roll_deg = 179.25;
  writePodCsv(dir + "/three_axis.csv", pod);
  RecordedStreams streams;
  readPodCsv(dir + "/three_axis.csv", streams);
  ASSERT_EQ(streams.pod.size(), 2u);
  EXPECT_EQ(streams.pod[0].pod.roll_deg, 0.0);
  EXPECT_EQ(streams.pod[1].pod.roll_deg, 179.25);
}

TEST(Observations, TruthColumnsRequiredForCalibration) {
  CsvReader reader = CsvReader::fromText(std::string(kHeader) + "\n", "obs.csv");
  EXPECT_THROW(readObservations(reader, true), CsvError);
  CsvReader partial = CsvReader::fromText(std::string(kHeader) + ",truth_lat_deg\n", "obs.csv");
  EXPECT_THROW(readObservations(partial, false), CsvError);
}

}  // namespace
}  // namespace sea_target_geolocation
