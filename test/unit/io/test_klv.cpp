// MISB ST 0601 KLV: the standard's example values and public decoders' packets decode
// to their printed values, the checksum is verified, damage is counted and read past,
// our encoder round-trips within the quantisation, and MPEG-TS is demultiplexed.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <fstream>
#include <random>

#include "sea_target_geolocation/core/streams.h"
#include "sea_target_geolocation/io/klv.h"

namespace sea_target_geolocation {
namespace {

using Bytes = std::vector<std::uint8_t>;

/// A packet around @p items (tag, length, value …), with its checksum.
Bytes packetOf(const Bytes& items) {
  Bytes out(klv::kUasLocalSetKey.begin(), klv::kUasLocalSetKey.end());
  out.push_back(static_cast<std::uint8_t>(items.size() + 4));
  out.insert(out.end(), items.begin(), items.end());
  out.push_back(0x01);
  out.push_back(0x02);
  const std::uint16_t sum = klv::checksum(out.data(), out.size());
  out.push_back(static_cast<std::uint8_t>(sum >> 8));
  out.push_back(static_cast<std::uint8_t>(sum));
  return out;
}

std::vector<klv::ReadPacket> read(const Bytes& bytes, klv::ReadStats& stats) {
  return klv::readPackets(bytes.data(), bytes.size(), stats);
}

klv::UasPacket only(const Bytes& bytes) {
  klv::ReadStats stats;
  const auto packets = read(bytes, stats);
  EXPECT_EQ(packets.size(), 1u);
  return packets.empty() ? klv::UasPacket{} : packets[0].packet;
}

// A packet jmisb's parser test decodes (sensor latitude, longitude, true altitude),
// its checksum 0x2DC4 as printed there.
TEST(Klv, APublicDecodersPacketDecodesToItsValues) {
  const Bytes bytes{0x06, 0x0e, 0x2b, 0x34, 0x02, 0x0b, 0x01, 0x01, 0x0e, 0x01, 0x03, 0x01, 0x01,
                    0x00, 0x00, 0x00, 0x14, 0x0d, 0x04, 0x3c, 0x4e, 0xad, 0xfa, 0x0e, 0x04, 0xcd,
                    0x6b, 0x78, 0x4e, 0x0f, 0x02, 0x1b, 0xc4, 0x01, 0x02, 0x2d, 0xc4};
  const klv::UasPacket k = only(bytes);
  // Printed to 1e-4° and 0.1 m; the codes resolve 4.2e-8°, 8.4e-8° and 0.3 m.
  EXPECT_NEAR(*k.sensor_lat_deg, 42.4036, 1e-7);
  EXPECT_NEAR(*k.sensor_lon_deg, -71.1284, 1e-7);
  EXPECT_NEAR(*k.sensor_msl_m, 1258.3, 0.16);
  EXPECT_FALSE(k.time_us.has_value());
  // The two other checksums printed there: a set of the checksum alone (0x4C51) and
  // one with an unknown two-byte tag 0x90 0x00 (BER-OID 2048, 0x5AEF), skipped.
  const Bytes alone{0x06, 0x0e, 0x2b, 0x34, 0x02, 0x0b, 0x01, 0x01, 0x0e, 0x01, 0x03, 0x01, 0x01,
                    0x00, 0x00, 0x00, 0x04, 0x01, 0x02, 0x4c, 0x51};
  EXPECT_EQ(only(alone).unknown_tags, 0);
  const Bytes unknown{0x06, 0x0e, 0x2b, 0x34, 0x02, 0x0b, 0x01, 0x01, 0x0e, 0x01, 0x03, 0x01, 0x01,
                      0x00, 0x00, 0x00, 0x09, 0x90, 0x00, 0x02, 0x0a, 0x0b, 0x01, 0x02, 0x5a, 0xef};
  EXPECT_EQ(only(unknown).unknown_tags, 1);
}

// ST 0601's example values (tags 5, 7, 18, 19, 20) and ST 1201's (tag 104), as the
// standard and public decoders print them. For tags 7 and 18 the standard's own
// printed values (3.405814°, 160.719211474396°) are not what its formula gives for its
// codes; decoders agree on the formula's (3.405865°, 160.719211436975°), as do we.
TEST(Klv, TheStandardsExampleValues) {
  const klv::UasPacket k = only(packetOf({5, 2, 0x71, 0xC2,                     // heading
                                         7, 2, 0x08, 0xB8,                      // roll
                                         18, 4, 0x72, 0x4A, 0x0A, 0x20,         // relative azimuth
                                         19, 4, 0x87, 0xF8, 0x4B, 0x86,         // relative elevation
                                         20, 4, 0x7D, 0xC5, 0x5E, 0xCE,         // relative roll
                                         104, 3, 0x2F, 0x92, 0x1E,              // ellipsoid height (IMAPB)
                                         2, 8, 0x00, 0x04, 0x59, 0xF4, 0xA6, 0xAA, 0x4A, 0xA8}));
  EXPECT_NEAR(*k.platform_heading_deg, 159.9744, 1e-4);
  EXPECT_NEAR(*k.platform_roll_deg, 3.405865, 1e-6);
  EXPECT_NEAR(*k.relative_azimuth_deg, 160.719211436975, 1e-12);
  EXPECT_NEAR(*k.relative_elevation_deg, -168.792324833941, 1e-12);
  EXPECT_NEAR(*k.relative_roll_deg, 176.865437690572, 42e-9);  // half its 84 n° resolution
  EXPECT_NEAR(*k.sensor_hae_m, 23456.24, 0.01);                // 1/128 m resolution
  EXPECT_EQ(*k.time_us, 1224807209913000u);                     // 2008-10-24 00:13:29.913 UTC
  EXPECT_EQ(klv::imapbEncode(23456.24, 3, -900.0, 40000.0), 0x2F921Eu);
}

TEST(Klv, ErrorValuesAreMissingAndFullRangeTagsWin) {
  const klv::UasPacket k = only(packetOf({13, 4, 0x80, 0x00, 0x00, 0x00,   // latitude: error value
                                         6, 2, 0x80, 0x00,                 // pitch: error value
                                         90, 4, 0x20, 0x00, 0x00, 0x00,    // full pitch: 22.5°
                                         7, 2, 0x10, 0x00,                 // roll (short form)
                                         91, 4, 0xF0, 0x00, 0x00, 0x00,    // full roll: −11.25°
                                         104, 3, 0x80, 0x00, 0x00,         // IMAPB special value
                                         75, 2, 0x00, 0x00,                // ellipsoid height −900 m
                                         15, 3, 0x00, 0x00, 0x00}));       // wrong length: skipped
  EXPECT_FALSE(k.sensor_lat_deg.has_value());
  EXPECT_NEAR(*k.platform_pitch_deg, 22.5, 1e-7);
  EXPECT_NEAR(*k.platform_roll_deg, -11.25, 1e-7);
  EXPECT_EQ(*k.sensor_hae_m, -900.0);  // 104 special, so tag 75's
  EXPECT_FALSE(k.sensor_msl_m.has_value());
  EXPECT_EQ(k.unknown_tags, 1);
}

TEST(Klv, AnImapbCodeBeyondTheRangeIsMissing) {
  // IMAPB(-900, 40 000) in 3 bytes can code up to -900 + 2^16 m: beyond 40 000 m the
  // value is outside tag 104's range, like an error value (tag 75 then serves).
  EXPECT_FALSE(klv::imapbDecode(0x7FFFFF, 3, -900.0, 40000.0).has_value());
  EXPECT_NEAR(*klv::imapbDecode(klv::imapbEncode(40000.0, 3, -900.0, 40000.0), 3, -900.0, 40000.0), 40000.0, 1.0 / 128);
  const klv::UasPacket k = only(packetOf({104, 3, 0x7F, 0xFF, 0xFF, 75, 2, 0x00, 0x00}));
  EXPECT_EQ(*k.sensor_hae_m, -900.0);
}

TEST(Klv, DamageIsCountedAndTheNextPacketStillReads) {
  klv::UasPacket a;
  a.time_us = 1000;
  a.sensor_lat_deg = 38.9;
  klv::UasPacket b = a;
  b.time_us = 2000;
  const Bytes good_a = klv::encode(a), good_b = klv::encode(b);
  Bytes bad_sum = good_a;
  bad_sum[20] ^= 0x01;  // a value byte: the checksum no longer holds
  Bytes bad_length = good_a;
  bad_length[16] = 0x7f;  // the set's length: runs over the next packet
  // Security local set (ST 0102's label), skipped by its length.
  const Bytes other{0x06, 0x0e, 0x2b, 0x34, 0x02, 0x03, 0x01, 0x01, 0x0e, 0x01, 0x03, 0x03, 0x02,
                    0x00, 0x00, 0x00, 0x03, 0x01, 0x01, 0x01};
  Bytes stream;
  for (const Bytes* part : std::initializer_list<const Bytes*>{&bad_sum, &other, &bad_length, &good_a}) stream.insert(stream.end(), part->begin(), part->end());
  stream.insert(stream.end(), {0xde, 0xad, 0xbe, 0xef, 0x00});  // garbage
  stream.insert(stream.end(), good_b.begin(), good_b.end());
  stream.insert(stream.end(), good_b.begin(), good_b.begin() + 25);  // cut short
  klv::ReadStats stats;
  const auto packets = read(stream, stats);
  ASSERT_EQ(packets.size(), 2u);
  EXPECT_EQ(*packets[0].packet.time_us, 1000u);
  EXPECT_EQ(*packets[1].packet.time_us, 2000u);
  EXPECT_EQ(stats.packets, 2u);
  EXPECT_EQ(stats.bad_checksum, 1u);
  EXPECT_EQ(stats.malformed, 1u);
  EXPECT_EQ(stats.other_sets, 1u);
  EXPECT_EQ(stats.truncated_bytes, 25u);
  EXPECT_GT(stats.skipped_bytes, 5u);  // the garbage, and the bytes of the damaged sets
  EXPECT_FALSE(stats.notes.empty());
}

// Encode → decode, within each tag's quantisation (half a code): what `simulate`
// writes and `process --klv` reads back.
TEST(Klv, EncodedPacketsReadBackWithinTheQuantisation) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    klv::UasPacket k;
    k.time_us = 1682906400000000u + static_cast<std::uint64_t>(i) * 33333;
    k.platform_heading_deg = 360.0 * u(rng);
    k.platform_pitch_deg = -60.0 + 120.0 * u(rng);
    k.platform_roll_deg = -80.0 + 160.0 * u(rng);
    k.sensor_lat_deg = -89.0 + 178.0 * u(rng);
    k.sensor_lon_deg = -180.0 + 360.0 * u(rng);
    k.sensor_msl_m = -100.0 + 5000.0 * u(rng);
    k.sensor_hae_m = -100.0 + 30000.0 * u(rng);
    k.hfov_deg = 0.5 + 60.0 * u(rng);
    k.relative_azimuth_deg = 360.0 * u(rng);
    k.relative_elevation_deg = -90.0 + 100.0 * u(rng);
    k.relative_roll_deg = 360.0 * u(rng);
    k.slant_range_m = 20000.0 * u(rng);
    k.frame_lat_deg = k.sensor_lat_deg;
    k.frame_lon_deg = k.sensor_lon_deg;
    k.frame_hae_m = 50.0 * u(rng);
    k.corner_dlat_deg[2] = -0.07 + 0.14 * u(rng);
    const klv::UasPacket r = only(klv::encode(k));
    EXPECT_EQ(r.time_us, k.time_us);
    EXPECT_NEAR(*r.platform_heading_deg, *k.platform_heading_deg, 0.5 * 360.0 / 65535);
    EXPECT_NEAR(*r.platform_pitch_deg, *k.platform_pitch_deg, 0.5 * 90.0 / 2147483647);  // tag 90
    EXPECT_NEAR(*r.platform_roll_deg, *k.platform_roll_deg, 0.5 * 90.0 / 2147483647);    // tag 91
    EXPECT_NEAR(*r.sensor_lat_deg, *k.sensor_lat_deg, 0.5 * 90.0 / 2147483647);
    EXPECT_NEAR(*r.sensor_lon_deg, *k.sensor_lon_deg, 0.5 * 180.0 / 2147483647);
    EXPECT_NEAR(*r.sensor_msl_m, *k.sensor_msl_m, 0.5 * 19900.0 / 65535);
    EXPECT_NEAR(*r.sensor_hae_m, *k.sensor_hae_m, 1.0 / 128);  // tag 104, floor-coded
    EXPECT_NEAR(*r.hfov_deg, *k.hfov_deg, 0.5 * 180.0 / 65535);
    EXPECT_NEAR(*r.relative_azimuth_deg, *k.relative_azimuth_deg, 0.5 * 360.0 / 4294967295.0);
    EXPECT_NEAR(*r.relative_elevation_deg, *k.relative_elevation_deg, 0.5 * 180.0 / 2147483647);
    EXPECT_NEAR(*r.relative_roll_deg, *k.relative_roll_deg, 0.5 * 360.0 / 4294967295.0);
    EXPECT_NEAR(*r.slant_range_m, *k.slant_range_m, 0.5 * 5e6 / 4294967295.0);
    EXPECT_NEAR(*r.frame_hae_m, *k.frame_hae_m, 0.5 * 19900.0 / 65535);
    EXPECT_NEAR(*r.corner_dlat_deg[2], *k.corner_dlat_deg[2], 0.5 * 0.075 / 32767);
    EXPECT_FALSE(r.corner_dlat_deg[0].has_value());
  }
}

// A transport stream of KLV (what a full-motion video recording is without its video),
// written with libavformat's muxer, demultiplexed back to the same packets.
TEST(Klv, MpegTransportStreamIsDemultiplexed) {
  std::vector<Bytes> packets;
  std::vector<double> stamps;
  for (int i = 0; i < 60; ++i) {
    klv::UasPacket k;
    k.time_us = 1682906400000000u + static_cast<std::uint64_t>(i) * 33333;
    k.sensor_lat_deg = 38.9 + 1e-5 * i;
    packets.push_back(klv::encode(k));
    stamps.push_back(static_cast<double>(*k.time_us) * 1e-6);
  }
  const std::string path = ::testing::TempDir() + "/klv_" + std::to_string(::getpid()) + ".ts";
  klv::writeTransportStream(path, packets, stamps);
  std::ifstream in(path, std::ios::binary);
  char sync = 0;
  in.get(sync);
  EXPECT_EQ(sync, 0x47);  // a transport stream, not the raw packets
  klv::ReadStats stats;
  const auto back = klv::readFile(path, stats);
  ASSERT_EQ(back.size(), 60u);
  for (int i = 0; i < 60; ++i) {
    EXPECT_EQ(*back[static_cast<std::size_t>(i)].packet.time_us, 1682906400000000u + static_cast<std::uint64_t>(i) * 33333);
  }
  EXPECT_EQ(stats.bad_checksum + stats.malformed + stats.skipped_bytes, 0u);
  // Raw KLV: the same packets from the concatenated bytes.
  const std::string raw = path + ".klv";
  {
    std::ofstream out(raw, std::ios::binary);
    for (const auto& p : packets) out.write(reinterpret_cast<const char*>(p.data()), static_cast<std::streamsize>(p.size()));
  }
  klv::ReadStats raw_stats;
  EXPECT_EQ(klv::readFile(raw, raw_stats).size(), 60u);
  EXPECT_THROW(klv::readFile(path + ".missing", raw_stats), InputError);
  std::remove(path.c_str());
  std::remove(raw.c_str());
}

}  // namespace
}  // namespace sea_target_geolocation
