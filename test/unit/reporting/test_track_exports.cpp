#include <gtest/gtest.h>

#include <string>

#include "sea_target_geolocation/reporting/track_exports.h"

namespace sea_target_geolocation {
namespace {

TrackLog::Row rowAt(double lat_deg, double lon_deg) {
  TrackLog::Row row;
  row.state.target_id = 107;
  row.state.stamp = 1682906459.996;  // 02:00:59.996, which the sentence rounds to 02:01:00.00
  row.state.last_fix = row.state.stamp - 2.0;
  row.state.position = {lat_deg, lon_deg, 0.0};
  row.state.vel_north_mps = 1.0;
  row.platform = {lat_deg, lon_deg + 0.01, 0.0};
  return row;
}

// Each field written as NMEA 0183 lays it out: two digits of target number, ddmm.mmmm
// and dddmm.mmmm with their leading zeros, the hemispheres, hhmmss.ss, and a checksum
// that is the XOR of the bytes between '$' and '*'.
TEST(TrackExports, NmeaSentencesHoldEachFieldInItsForm) {
  std::string nmea;
  appendNmea(nmea, rowAt(-5.5, -7.25));
  const std::string tll = nmea.substr(0, nmea.find("\r\n") + 2);
  EXPECT_EQ(tll.substr(0, tll.find('*')), "$IITLL,07,0530.0000,S,00715.0000,W,T107,020100.00,T,");
  const std::string body = tll.substr(1, tll.find('*') - 1);
  char checksum[4];
  std::snprintf(checksum, sizeof checksum, "%02X", nmeaChecksum(body));
  EXPECT_EQ(tll.substr(tll.find('*') + 1), std::string(checksum) + "\r\n");
  const std::string ttm = nmea.substr(tll.size());
  // 0.01° of longitude at 5.5° S is 1,108 m: 0.598 NM, the target due west of the platform.
  EXPECT_EQ(ttm.substr(0, 26), "$IITTM,07,0.598,270.0,T,1.");
  EXPECT_NE(ttm.find(",T,,,N,T107,T,,020100.00,A*"), std::string::npos) << ttm;
  nmea.clear();
  appendNmea(nmea, rowAt(38.86, 121.64));
  EXPECT_EQ(nmea.substr(0, nmea.find('*')), "$IITLL,07,3851.6000,N,12138.4000,E,T107,020100.00,T,");
}

}  // namespace
}  // namespace sea_target_geolocation
