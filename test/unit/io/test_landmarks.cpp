// landmarks.csv for a flight calibration: still and moving landmarks, bound to a target
// or not, and the rows that are refused (a landmark is a yardstick: an error, not a skip).
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "sea_target_geolocation/io/csv.h"
#include "sea_target_geolocation/io/landmarks.h"

namespace sea_target_geolocation {
namespace {

std::string written(const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("seageo_landmarks_" + std::to_string(::getpid()) + ".csv");
  std::ofstream(path) << text;
  return path.string();
}

TEST(Landmarks, StillAndMovingOnesBoundOrNot) {
  const std::string path = written(
      "id,lat_deg,lon_deg,height_m,stamp,target_id\n"
      "1,38.8631,121.6423,2.5,,\n"
      "7,38.8700,121.6500,0,1682910020,12\n"
      "7,38.8690,121.6500,0,1682910010,12\n");
  const auto landmarks = readLandmarksCsv(path);
  ASSERT_EQ(landmarks.size(), 2u);
  EXPECT_EQ(landmarks[0].id, "1");
  EXPECT_FALSE(landmarks[0].target_id.has_value());
  ASSERT_EQ(landmarks[0].fixes.size(), 1u);
  EXPECT_FALSE(landmarks[0].fixes[0].stamp.has_value());
  EXPECT_DOUBLE_EQ(landmarks[0].fixes[0].height_m, 2.5);
  EXPECT_EQ(landmarks[1].target_id.value_or(-1), 12);
  ASSERT_EQ(landmarks[1].fixes.size(), 2u);
  EXPECT_DOUBLE_EQ(*landmarks[1].fixes[0].stamp, 1682910010.0);  // sorted by time
  EXPECT_DOUBLE_EQ(landmarks[1].fixes[0].lat_deg, 38.869);
  // The optional columns may be absent.
  EXPECT_EQ(readLandmarksCsv(written("id,lat_deg,lon_deg,height_m\n3,38.8,121.6,0\n")).size(), 1u);
  std::filesystem::remove(path);
}

TEST(Landmarks, RowsThatCannotBeAYardstickAreErrors) {
  const struct {
    const char* text;
    const char* says;
  } cases[] = {
      {"id,lat_deg,lon_deg,height_m\n1,38.8,121.6,0\n1,38.9,121.6,0\n", "needs a stamp in each row"},
      {"id,lat_deg,lon_deg,height_m\n1,138.8,121.6,0\n", ":2: not a position on Earth"},
      {"id,lat_deg,lon_deg,height_m\n1,38.8,121.6,nan\n", ":2: not a position on Earth"},
      {"id,lat_deg,lon_deg,height_m\n1,north,121.6,0\n", "column 'lat_deg': not a number"},
      {"id,lat_deg,lon_deg,height_m,stamp,target_id\n1,38.8,121.6,0,10,4\n1,38.8,121.6,0,11,5\n", "names two targets"},
      {"id,lat_deg,lon_deg\n1,38.8,121.6\n", "height_m"},
  };
  for (const auto& c : cases) {
    try {
      readLandmarksCsv(written(c.text));
      ADD_FAILURE() << "accepted: " << c.text;
    } catch (const CsvError& e) {
      EXPECT_NE(std::string(e.what()).find(c.says), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace sea_target_geolocation
