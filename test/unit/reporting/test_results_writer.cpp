// results.csv and JSON lines: never a NaN, empty fields for failed rows, the reason.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "sea_target_geolocation/reporting/results_writer.h"

namespace sea_target_geolocation {
namespace {

TEST(ResultWriter, NoNaNEverAndEmptyFieldsForFailedRows) {
  std::ostringstream out;
  {
    ResultWriter writer(out, OutputFormat::Csv, {"id"}, true);
    Geolocation failed;
    failed.status = Status::InvalidInput;
    failed.lat_deg = std::nan("");
    writer.write({"x"}, {std::nan(""), 3.0}, failed, std::nullopt);
    Geolocation ok;
    ok.status = Status::Ok;
    ok.lat_deg = 38.5;
    writer.write({"y"}, {1.0, 2.0}, ok, TruthError{1.5, 0.001});
  }
  const std::string s = out.str();
  EXPECT_EQ(s.find("nan"), std::string::npos) << s;
  // (the last column, range_sea_height_m, empty without a laser range)
  EXPECT_NE(s.find("x,,3.000,INVALID_INPUT,,,,,,,,,,,\n"), std::string::npos) << s;
  EXPECT_NE(s.find("y,1.000,2.000,OK,38.500000000,"), std::string::npos) << s;
  EXPECT_NE(s.find(",1.5000,0.00100000,\n"), std::string::npos) << s;
}

// A laser range's sea height goes last in CSV; in JSON with its σ, and an OK row's note.
TEST(ResultWriter, TheLaserRangesSeaHeightAndItsNote) {
  Geolocation ranged;
  ranged.status = Status::Ok;
  ranged.range_sea_height_m = -0.25;
  ranged.range_sea_height_sigma_m = 1.5;
  ranged.detail = "laser range note";
  std::ostringstream csv, json;
  {
    ResultWriter writer(csv, OutputFormat::Csv, {"id"}, false, {"track_id"});
    writer.write({"r"}, {1.0, 2.0}, ranged, std::nullopt, {"7"});
    ResultWriter writer_json(json, OutputFormat::Json, {"id"}, false);
    writer_json.write({"r"}, {1.0, 2.0}, ranged, std::nullopt);
  }
  EXPECT_NE(csv.str().find(",track_id,range_sea_height_m\n"), std::string::npos) << csv.str();
  EXPECT_NE(csv.str().find(",7,-0.2500\n"), std::string::npos) << csv.str();
  EXPECT_NE(json.str().find("\"range_sea_height_m\":-0.2500,\"range_sea_height_sigma_m\":1.5000"), std::string::npos)
      << json.str();
  EXPECT_NE(json.str().find("\"detail\":\"laser range note\""), std::string::npos) << json.str();
}

TEST(ResultWriter, JsonEscapesAndCarriesTheReason) {
  std::ostringstream out;
  {
    ResultWriter writer(out, OutputFormat::Json, {"id"}, false);
    Geolocation failed;
    failed.status = Status::NoIntersection;
    failed.detail = "line of sight does not descend";
    writer.write({"a\"b"}, {1.0, 2.0}, failed, std::nullopt);
  }
  EXPECT_EQ(out.str(),
            "{\"id\":\"a\\\"b\",\"status\":\"NO_INTERSECTION\",\"detail\":\"line of sight does not descend\","
            "\"u_px\":1.000,\"v_px\":2.000}\n");
}

}  // namespace
}  // namespace sea_target_geolocation
