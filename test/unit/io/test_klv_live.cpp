// A live MPEG-TS of KLV over UDP on loopback (127.0.0.1 only), as a pod streams it: every
// packet that arrives reads as the recording's, lost datagrams are counted, a stream that
// stops and starts again is read again by a new reader.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <iterator>
#include <map>
#include <thread>

#include "sea_target_geolocation/core/streams.h"
#include "sea_target_geolocation/io/klv.h"

namespace sea_target_geolocation {
namespace {

using Bytes = std::vector<std::uint8_t>;

/// 300 packets at 30 Hz of a moving platform, as a transport stream's bytes.
Bytes flightStream(std::map<std::uint64_t, klv::UasPacket>& sent) {
  std::vector<Bytes> packets;
  std::vector<double> stamps;
  for (int i = 0; i < 300; ++i) {
    klv::UasPacket k;
    k.time_us = 1682906400000000u + static_cast<std::uint64_t>(i) * 33333;
    k.sensor_lat_deg = 38.9 + 1e-5 * i;
    k.sensor_lon_deg = 121.6;
    k.sensor_hae_m = 300.0;
    k.platform_heading_deg = 90.0;
    packets.push_back(klv::encode(k));
    stamps.push_back(static_cast<double>(*k.time_us) * 1e-6);
    klv::ReadStats stats;
    sent[*k.time_us] = klv::readPackets(packets.back().data(), packets.back().size(), stats)[0].packet;
  }
  const std::string path = ::testing::TempDir() + "/live_" + std::to_string(::getpid()) + ".ts";
  klv::writeTransportStream(path, packets, stamps);
  std::ifstream in(path, std::ios::binary);
  const Bytes bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::remove(path.c_str());
  return bytes;
}

/// A free UDP port of 127.0.0.1 (bound and released).
int freePort() {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t n = sizeof a;
  getsockname(fd, reinterpret_cast<sockaddr*>(&a), &n);
  ::close(fd);
  return ntohs(a.sin_port);
}

/// Sends @p ts to 127.0.0.1:@p port in datagrams of 7 transport packets (1316 bytes, as
/// pods and encoders do), after @p delay, dropping every @p drop_every-th datagram (0: none).
std::thread sender(const Bytes& ts, int port, int drop_every, std::chrono::milliseconds delay) {
  return std::thread([&ts, port, drop_every, delay] {
    std::this_thread::sleep_for(delay);
    const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    to.sin_port = htons(static_cast<std::uint16_t>(port));
    int n = 0;
    for (std::size_t at = 0; at < ts.size(); at += 1316, ++n) {
      if (drop_every > 0 && n % drop_every == drop_every - 1) continue;
      ::sendto(fd, ts.data() + at, std::min<std::size_t>(1316, ts.size() - at), 0, reinterpret_cast<sockaddr*>(&to),
               sizeof to);
      std::this_thread::sleep_for(std::chrono::microseconds(300));  // a stream's pace, not a burst
    }
    ::close(fd);
  });
}

/// Every packet the reader gives until the stream falls silent.
std::vector<klv::ReadPacket> readAll(klv::TransportStreamReader& reader) {
  std::vector<klv::ReadPacket> all, some;
  while (reader.next(some)) all.insert(all.end(), some.begin(), some.end());
  return all;
}

TEST(KlvLive, UdpPacketsThatArriveAreTheRecordingsAndTheLostAreCounted) {
  std::map<std::uint64_t, klv::UasPacket> sent;
  const Bytes ts = flightStream(sent);
  const int port = freePort();
  const std::string url = "udp://127.0.0.1:" + std::to_string(port) + "?timeout=700000";
  std::thread send = sender(ts, port, 25, std::chrono::milliseconds(300));  // 4 % of datagrams lost
  klv::TransportStreamReader reader(url);
  const auto got = readAll(reader);
  send.join();
  // Each packet that came is the one sent at its time, to the bit of its decoding.
  for (const klv::ReadPacket& r : got) {
    ASSERT_TRUE(r.packet.time_us);
    const auto it = sent.find(*r.packet.time_us);
    ASSERT_NE(it, sent.end());
    EXPECT_EQ(r.packet.sensor_lat_deg, it->second.sensor_lat_deg);
    EXPECT_EQ(r.packet.sensor_hae_m, it->second.sensor_hae_m);
  }
  // Most arrived; every one lost is accounted for — a datagram holds 7 transport packets,
  // each of these packets' PES one of them, so a lost datagram takes whole packets, which
  // their time stamps show missing; a PES cut in two would be flagged or fail its checksum.
  EXPECT_GT(got.size(), 250u);
  EXPECT_LT(got.size(), 300u);
  const std::uint64_t counted =
      reader.missing() + reader.corrupt() + reader.stats().bad_checksum + reader.stats().malformed;
  EXPECT_EQ(got.size() + counted, 300u) << "every packet read or counted lost";
}

TEST(KlvLive, AStreamThatStopsAndStartsAgainIsReadAgain) {
  std::map<std::uint64_t, klv::UasPacket> sent;
  const Bytes ts = flightStream(sent);
  const int port = freePort();
  const std::string url = "udp://127.0.0.1:" + std::to_string(port) + "?timeout=400000";
  std::thread first = sender(ts, port, 0, std::chrono::milliseconds(300));
  std::size_t passes = 0, packets = 0;
  {
    klv::TransportStreamReader reader(url);
    packets += readAll(reader).size();
    ++passes;
  }
  first.join();
  std::thread second = sender(ts, port, 0, std::chrono::milliseconds(300));  // the pod's encoder restarted
  {
    klv::TransportStreamReader reader(url);  // the bridge opens the stream again
    packets += readAll(reader).size();
    ++passes;
  }
  second.join();
  EXPECT_EQ(passes, 2u);
  EXPECT_GE(packets, 2u * 300u - 4u);  // (loopback drops nothing at this pace; a PES at an end may be cut)
}

TEST(KlvLive, NothingThereIsSaid) {
  const int port = freePort();
  EXPECT_THROW(klv::TransportStreamReader("udp://127.0.0.1:" + std::to_string(port) + "?timeout=200000"), InputError);
  EXPECT_THROW(klv::TransportStreamReader(::testing::TempDir() + "/no_such.ts"), InputError);
}

}  // namespace
}  // namespace sea_target_geolocation
