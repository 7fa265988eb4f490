// LCM messages: through LCM's own memq:// provider and in a log written by its file://
// provider, they decode into the same samples (no network in the tests).
#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "sea_target_geolocation/io/lcm_codec.h"
#include "sea_target_geolocation/io/lcm_log.h"
#include "seageo_lcm/detections_t.hpp"
#include "seageo_lcm/ins_t.hpp"
#include "seageo_lcm/pod_t.hpp"

namespace sea_target_geolocation {
namespace {

seageo_lcm::ins_t insMessage() {
  seageo_lcm::ins_t m{};
  m.utime = 1682906400123456;
  m.lat_deg = 38.864295959;
  m.lon_deg = 121.640563965;
  m.height_m = 86.9;
  m.heading_deg = 246.54;
  m.pitch_deg = -0.22;
  m.roll_deg = 2.09;
  return m;
}

seageo_lcm::detections_t detectionsMessage() {
  seageo_lcm::detections_t m{};
  m.utime = 1682906400200000;
  m.frame = 7;
  m.count = 2;
  m.target_id = {3, 9};
  m.u_px = {240.0, 100.5};
  m.v_px = {336.0, 20.25};
  return m;
}

struct Received {
  std::vector<InsSample> ins;
  std::vector<std::vector<Detection>> images;
  std::vector<std::string> errors;
};

void onMessage(const lcm::ReceiveBuffer* rbuf, const std::string& channel, Received* out) {
  if (channel == "INS") {
    const auto s = decodeIns(rbuf->data, rbuf->data_size);
    if (s) out->ins.push_back(*s); else out->errors.push_back(s.why());
  } else {
    const auto d = decodeDetections(rbuf->data, rbuf->data_size);
    if (d) out->images.push_back(d->detections); else out->errors.push_back(d.why());
  }
}

TEST(Lcm, MessagesThroughMemqDecode) {
  lcm::LCM lcm("memq://");
  ASSERT_TRUE(lcm.good());
  Received received;
  lcm.subscribeFunction("INS", &onMessage, &received);
  lcm.subscribeFunction("DETECTIONS", &onMessage, &received);
  const auto ins = insMessage();
  const auto det = detectionsMessage();
  ASSERT_EQ(lcm.publish("INS", &ins), 0);
  ASSERT_EQ(lcm.publish("DETECTIONS", &det), 0);
  const std::uint8_t garbage[40] = {1, 2, 3};
  ASSERT_EQ(lcm.publish("DETECTIONS", garbage, sizeof garbage), 0);
  for (int i = 0; i < 3; ++i) ASSERT_GT(lcm.handleTimeout(1000), 0);
  ASSERT_EQ(received.ins.size(), 1u);
  EXPECT_DOUBLE_EQ(received.ins[0].stamp, 1682906400.123456);
  EXPECT_DOUBLE_EQ(received.ins[0].pose.heading_deg, 246.54);  // -fno-strict-aliasing at work
  ASSERT_EQ(received.images.size(), 1u);
  ASSERT_EQ(received.images[0].size(), 2u);
  EXPECT_EQ(received.images[0][1].target_id, 9);
  EXPECT_DOUBLE_EQ(received.images[0][1].pixel.v, 20.25);
  ASSERT_EQ(received.errors.size(), 1u);  // the garbage is reported, not decoded
}

TEST(Lcm, CorruptCountIsRejectedBeforeDecoding) {
  auto det = detectionsMessage();
  std::vector<std::uint8_t> bytes(det.getEncodedSize());
  det.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  bytes[24] = 0x7f;  // count ≈ 2^31: the generated decoder would try to allocate 48 GB
  EXPECT_FALSE(decodeDetections(bytes.data(), bytes.size()));
  EXPECT_STREQ(decodeDetections(bytes.data(), 10).why(), "does not decode as seageo_lcm.detections_t");  // truncated
  bytes[24] = 0;
  bytes[27] = 0;  // count 0 with two detections after it: does not fit either
  EXPECT_FALSE(decodeDetections(bytes.data(), bytes.size()));
}

// Laser ranges travel as ranged_detections_t (detections_t keeps its fingerprint): a
// detection without one is 0 on the wire and none again after; a corrupt count is
// refused before decoding, as for detections_t.
TEST(Lcm, RangedDetectionsTravelAsTheirOwnTypeAndComeBack) {
  std::vector<Detection> image{{1682906400.25, 7, 3, {100.5, 200.25}, 5012.25}, {1682906400.25, 7, 4, {10, 20}}};
  const auto ranged = encodeDetections(image[0].stamp, image[0].frame, image.data(), image.size(), true);
  const auto plain = encodeDetections(image[0].stamp, image[0].frame, image.data(), image.size());
  EXPECT_EQ(ranged.size(), plain.size() + 2 * 8);
  EXPECT_EQ(lcm_types::typeOf({reinterpret_cast<const char*>(ranged.data()), ranged.size()}), lcm_types::kDetections);
  const auto back = decodeDetections(ranged.data(), ranged.size());
  ASSERT_TRUE(back);
  ASSERT_EQ(back->detections.size(), 2u);
  EXPECT_EQ(back->detections[0].range_m, std::optional<double>(5012.25));
  EXPECT_FALSE(back->detections[1].range_m);
  EXPECT_EQ(back->detections[1].pixel.v, 20.0);
  const auto unranged = decodeDetections(plain.data(), plain.size());
  ASSERT_TRUE(unranged);
  EXPECT_FALSE(unranged->detections[0].range_m);
  std::vector<std::uint8_t> corrupt = ranged;
  corrupt[24] = 0x7f;
  EXPECT_STREQ(decodeDetections(corrupt.data(), corrupt.size()).why(), "does not decode as seageo_lcm.ranged_detections_t");
  EXPECT_FALSE(decodeDetections(ranged.data(), ranged.size() - 8));  // cut: refused
}

// A rolling gimbal goes out as gimbal3_t (pod_t keeps its fingerprint, so logs
// recorded with it still read); both come back as pod samples, the roll included.
TEST(Lcm, ARollingGimbalTravelsAsGimbal3AndPodTStillDecodes) {
  PodSample rolled{1682906400.5, {36.9, -12.25, 50.0}};
  rolled.pod.roll_deg = -33.5;
  const auto three_axis = encodePod(rolled);
  EXPECT_EQ(lcm_types::typeOf({reinterpret_cast<const char*>(three_axis.data()), three_axis.size()}), lcm_types::kPod);
  const auto back = decodePod(three_axis.data(), three_axis.size());
  ASSERT_TRUE(back);
  EXPECT_EQ(back->pod.roll_deg, -33.5);
  EXPECT_EQ(back->pod.tilt_deg, -12.25);
  EXPECT_EQ(back->pod.focal_mm, 50.0);
  EXPECT_EQ(back->stamp, 1682906400.5);
  EXPECT_FALSE(decodePod(three_axis.data(), three_axis.size() - 1));  // cut: refused
  PodSample two_axis = rolled;
  two_axis.pod.roll_deg = 0.0;
  const auto plain = encodePod(two_axis);
  EXPECT_EQ(plain.size() + 8, three_axis.size());  // pod_t: one double fewer
  const auto plain_back = decodePod(plain.data(), plain.size());
  ASSERT_TRUE(plain_back);
  EXPECT_EQ(plain_back->pod.roll_deg, 0.0);
  EXPECT_EQ(plain_back->pod.pan_deg, 36.9);
}

TEST(Lcm, LogWrittenByLcmsFileProviderIsReadBack) {
  const auto path = std::filesystem::temp_directory_path() / ("seageo_lcm_" + std::to_string(::getpid()) + ".lcmlog");
  {
    lcm::LCM writer("file://" + path.string() + "?mode=w");
    ASSERT_TRUE(writer.good());
    const auto ins = insMessage();
    const auto det = detectionsMessage();
    seageo_lcm::pod_t pod{};
    pod.utime = 1682906400150000;
    pod.pan_deg = 36.88;
    pod.tilt_deg = 1.82;
    pod.focal_mm = 50;
    writer.publish("INS", &ins);
    writer.publish("POD", &pod);
    writer.publish("DETECTIONS", &det);
    writer.publish("OTHER", &ins);  // a second channel of ins_t
  }
  // Found by type, two channels carry ins_t: which one is the INS is the user's call.
  try {
    readLcmLog(path.string());
    ADD_FAILURE() << "an ambiguous log was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'INS' (1), 'OTHER' (1); choose one with --ins-channel"), std::string::npos)
        << e.what();
  }
  StreamNames names;
  names.ins = "INS";
  const RecordedStreams s = readLcmLog(path.string(), names);
  std::filesystem::remove(path);
  ASSERT_EQ(s.ins.size(), 1u);
  ASSERT_EQ(s.pod.size(), 1u);
  ASSERT_EQ(s.detections.size(), 2u);
  EXPECT_DOUBLE_EQ(s.pod[0].pod.pan_deg, 36.88);
  EXPECT_EQ(s.detections[0].detection.frame, 7);
  EXPECT_TRUE(s.rejected_ins.empty() && s.rejected_pod.empty());
}

}  // namespace
}  // namespace sea_target_geolocation
