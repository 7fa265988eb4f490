// GeoJSON and KML maps: bounded memory (thinned runs, exact means), individual points
// for short runs, heights in each format's datum.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "sea_target_geolocation/core/numbers.h"
#include "sea_target_geolocation/io/geoid_files.h"
#include "sea_target_geolocation/reporting/map_writer.h"

namespace sea_target_geolocation {
namespace {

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
  map.addPlatformTrack({sample}, InsHeightModel(config, loadGeoidGrids(config).ins), *egm96);
  EXPECT_NE(map.geojson().find("[121.603200000,38.878600000," + fixed(150.0 + n, 2) + "]"), std::string::npos);
  const std::string kml = map.kml();
  EXPECT_NE(kml.find("<altitudeMode>absolute</altitudeMode><coordinates>121.603200000,38.878600000,150.00 "),
            std::string::npos)
      << kml;
  EXPECT_NE(kml.find("<begin>2023-05-01T00:00:00.0Z</begin>"), std::string::npos) << kml;
}

// The maps keep bounded memory: thinned multi-points, running means. A synthetic run
// across the antimeridian checks the thinning, the counts and the mean exactly.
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

}  // namespace
}  // namespace sea_target_geolocation
