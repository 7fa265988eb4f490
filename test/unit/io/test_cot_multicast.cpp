// CoT to TAK's situational-awareness group 239.2.3.1:6969, as the CotSender sends by
// default. Only ever run by test_lcm_udpm.sh inside a network namespace it creates,
// whose one interface is loopback: the test refuses to run anywhere else, so no
// datagram reaches a real multicast group on the machine's interfaces.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "sea_target_geolocation/io/cot_transport.h"

namespace sea_target_geolocation {
namespace {

std::vector<std::string> interfaces() {
  std::vector<std::string> names;
  std::ifstream dev("/proc/self/net/dev");  // this namespace's interfaces
  for (std::string line; std::getline(dev, line);) {
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    const auto first = line.find_first_not_of(' ');
    names.push_back(line.substr(first, colon - first));
  }
  return names;
}

TEST(CotMulticast, TheSaGroupReachesAMemberInsideTheNamespace) {
  ASSERT_STREQ(std::getenv("SEAGEO_IN_NETNS"), "1") << "run through test_lcm_udpm.sh";
  ASSERT_EQ(interfaces(), std::vector<std::string>{"lo"}) << "not an isolated namespace";
  // A member of 239.2.3.1 on port 6969, as ATAK listens.
  const int member = ::socket(AF_INET, SOCK_DGRAM, 0);
  const int one = 1;
  setsockopt(member, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_ANY);
  a.sin_port = htons(6969);
  ASSERT_EQ(::bind(member, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  ip_mreq group{};
  group.imr_multiaddr.s_addr = inet_addr("239.2.3.1");
  group.imr_interface.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(setsockopt(member, IPPROTO_IP, IP_ADD_MEMBERSHIP, &group, sizeof group), 0);

  CotTransport sender(CotDestination::parse("udp://239.2.3.1:6969"));
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(sender.send("<event n=\"" + std::to_string(i) + "\"/>", 0.0)) << sender.lastError();
  int received = 0;
  char buffer[2048];
  pollfd p{member, POLLIN, 0};
  while (received < 5 && ::poll(&p, 1, 1000) > 0) {
    const ssize_t n = ::recv(member, buffer, sizeof buffer, 0);
    EXPECT_EQ(std::string(buffer, static_cast<std::size_t>(n)), "<event n=\"" + std::to_string(received) + "\"/>\n");
    ++received;
  }
  EXPECT_EQ(received, 5);
  ::close(member);
}

}  // namespace
}  // namespace sea_target_geolocation
