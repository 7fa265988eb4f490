// LCM's udpm:// (multicast) provider into the LcmReceiver. Only ever run by
// test_lcm_udpm.sh inside a network namespace it creates, whose one interface is
// loopback: the test refuses to run anywhere else, so no datagram leaves the machine.
#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>
#include <thread>

#include "sea_target_geolocation/io/lcm_receiver.h"
#include "sea_target_geolocation/io/lcm_codec.h"
#include "seageo_lcm/ins_t.hpp"

namespace sea_target_geolocation {
namespace {

TEST(LcmUdpm, MulticastReachesTheReceiverInsideTheNamespace) {
  ASSERT_STREQ(std::getenv("SEAGEO_IN_NETNS"), "1") << "run through test_lcm_udpm.sh";
  // /proc/self/net/dev lists this namespace's interfaces (/sys/class/net would show
  // the host's unless sysfs were remounted).
  std::vector<std::string> interfaces;
  std::ifstream dev("/proc/self/net/dev");
  for (std::string line; std::getline(dev, line);) {
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    const auto first = line.find_first_not_of(' ');
    interfaces.push_back(line.substr(first, colon - first));
  }
  ASSERT_EQ(interfaces, std::vector<std::string>{"lo"}) << "not an isolated namespace";

  const std::string url = "udpm://239.255.76.67:7667?ttl=0";
  std::atomic<int> received{0};
  std::atomic<double> lat{0};
  LcmReceiver::Handlers handlers;
  handlers.ins = [&](const InsSample& s) {
    lat = s.pose.lat_deg;
    ++received;
  };
  LcmReceiver receiver(url, LcmChannels(), handlers);
  receiver.start();

  lcm::LCM sender(url);
  ASSERT_TRUE(sender.good());
  seageo_lcm::ins_t m{};
  m.utime = 1682906400000000;
  m.lat_deg = 38.864295959;
  m.lon_deg = 121.640563965;
  m.height_m = 86.9;
  m.heading_deg = 246.54;
  for (int k = 0; k < 20; ++k) {
    m.utime += 20000;
    sender.publish("INS", &m);
    sender.publish("POD", "garbage", 7);  // rejected, counted, not fatal
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  for (int i = 0; i < 200 && received < 20; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  receiver.stop();
  EXPECT_EQ(received, 20);
  EXPECT_DOUBLE_EQ(lat, 38.864295959);
  EXPECT_EQ(receiver.counts().rejected_pod, 20u);
}

}  // namespace
}  // namespace sea_target_geolocation
