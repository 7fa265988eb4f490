// CoT destinations on loopback only: UDP to 127.0.0.1, TCP to a listener of the test's
// own on 127.0.0.1 (TAK Server's plain-text input is a TCP stream of events).
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>

#include "cot_polling.h"
#include "sea_target_geolocation/io/cot_transport.h"

namespace sea_target_geolocation {
namespace {

/// A socket of the test bound to 127.0.0.1 (port 0: any free one).
struct LoopbackSocket {
  explicit LoopbackSocket(int type, int port = 0) {
    fd = ::socket(AF_INET, type, 0);
    const int one = 1;
    setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    bound = ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
    socklen_t length = sizeof a;
    getsockname(fd, reinterpret_cast<sockaddr*>(&a), &length);
    this->port = ntohs(a.sin_port);
    if (type == SOCK_STREAM) ::listen(fd, 4);
  }
  ~LoopbackSocket() { ::close(fd); }
  /// What arrives within @p timeout_ms (one datagram, or what a stream has so far).
  static std::string receive(int from, int timeout_ms = 2000) {
    pollfd p{from, POLLIN, 0};
    if (::poll(&p, 1, timeout_ms) <= 0) return "";
    char buffer[65536];
    const ssize_t n = ::recv(from, buffer, sizeof buffer, 0);
    return n > 0 ? std::string(buffer, static_cast<std::size_t>(n)) : "";
  }
  int accept(int timeout_ms = 2000) const {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, timeout_ms) <= 0) return -1;
    return ::accept(fd, nullptr, nullptr);
  }
  int fd = -1, port = 0;
  bool bound = false;
};

using test::now;

/// Polls the transport until @p done or 2 s.
template <typename Done>
bool pollUntil(CotTransport& t, Done done) {
  return test::pollUntil(t, done, 2.0);
}

TEST(CotDestination, ParsesWhatTakUsesAndRefusesTheRest) {
  const auto multicast = CotDestination::parse("udp://239.2.3.1:6969");
  EXPECT_EQ(multicast.protocol, CotDestination::Protocol::Udp);
  EXPECT_EQ(multicast.host, "239.2.3.1");
  EXPECT_EQ(multicast.port, 6969);
  EXPECT_EQ(multicast.ttl, 1);
  EXPECT_EQ(CotDestination::parse("udp://239.2.3.1:6969?ttl=8").ttl, 8);
  const auto server = CotDestination::parse("tcp://tak.example:8087");
  EXPECT_EQ(server.protocol, CotDestination::Protocol::Tcp);
  EXPECT_EQ(server.describe(), "tcp://tak.example:8087");
  const auto tls = CotDestination::parse("tls://tak.example:8089");
  EXPECT_EQ(tls.protocol, CotDestination::Protocol::Tls);
  EXPECT_EQ(tls.describe(), "tls://tak.example:8089");
  for (const char* bad : {"239.2.3.1:6969", "udp://239.2.3.1", "udp://239.2.3.1:0", "udp://239.2.3.1:70000",
                          "ssl://tak:8089", "tls://tak:8089?ttl=2", "udp://a b:1", "tcp://host:8087?ttl=2",
                          "udp://h:1?ttl=0", ""}) {
    EXPECT_THROW(CotDestination::parse(bad), std::invalid_argument) << bad;
  }
}

TEST(CotTransport, UdpDatagramsReachALoopbackListener) {
  LoopbackSocket listener(SOCK_DGRAM);
  ASSERT_TRUE(listener.bound);
  CotTransport t(CotDestination::parse("udp://127.0.0.1:" + std::to_string(listener.port)));
  EXPECT_TRUE(t.connected());
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(t.send("<event n=\"" + std::to_string(i) + "\"/>", now()));
    EXPECT_EQ(LoopbackSocket::receive(listener.fd), "<event n=\"" + std::to_string(i) + "\"/>\n");
  }
  EXPECT_EQ(t.sent(), 3u);
  EXPECT_EQ(t.failed(), 0u);
}

TEST(CotTransport, TcpQueuesUntilConnectedAndDeliversInOrder) {
  LoopbackSocket server(SOCK_STREAM);
  ASSERT_TRUE(server.bound);
  CotTransport t(CotDestination::parse("tcp://127.0.0.1:" + std::to_string(server.port)), 0.05);
  t.send("<event a=\"1\"/>", now());
  t.send("<event a=\"2\"/>", now());
  const int peer = server.accept();
  ASSERT_GE(peer, 0);
  ASSERT_TRUE(pollUntil(t, [&] { return t.sent() == 2; }));
  std::string got;
  while (got.size() < 30) {
    const std::string more = LoopbackSocket::receive(peer);
    if (more.empty()) break;
    got += more;
  }
  EXPECT_EQ(got, "<event a=\"1\"/>\n<event a=\"2\"/>\n");
  ::close(peer);
}

TEST(CotTransport, RefusedConnectionIsSaidRetriedAndRecovers) {
  int port = 0;
  {
    LoopbackSocket probe(SOCK_STREAM);  // a free port, closed again: nothing listens there
    port = probe.port;
  }
  CotTransport t(CotDestination::parse("tcp://127.0.0.1:" + std::to_string(port)), 0.05);
  EXPECT_FALSE(t.send("<event first=\"1\"/>", now()));
  ASSERT_TRUE(pollUntil(t, [&] { return t.lastError().find("refused") != std::string::npos; })) << t.lastError();
  EXPECT_FALSE(t.connected());
  EXPECT_EQ(t.sent(), 0u);
  // The server comes up on that port: the retry connects and the queued event goes.
  LoopbackSocket server(SOCK_STREAM, port);
  ASSERT_TRUE(server.bound);
  t.send("<event second=\"1\"/>", now());
  ASSERT_TRUE(pollUntil(t, [&] { return t.connected(); })) << t.lastError();
  const int peer = server.accept();
  ASSERT_GE(peer, 0);
  ASSERT_TRUE(pollUntil(t, [&] { return t.sent() == 2; }));
  const std::string expected = "<event first=\"1\"/>\n<event second=\"1\"/>\n";
  std::string got;
  while (got.size() < expected.size()) {
    const std::string more = LoopbackSocket::receive(peer);
    if (more.empty()) break;
    got += more;
  }
  EXPECT_EQ(got, expected);
  EXPECT_GE(t.reconnects(), 2u);
  ::close(peer);
}

TEST(CotTransport, QueueIsBoundedWhileTheServerIsAway) {
  int port = 0;
  {
    LoopbackSocket probe(SOCK_STREAM);
    port = probe.port;
  }
  CotTransport t(CotDestination::parse("tcp://127.0.0.1:" + std::to_string(port)), 10.0);
  const std::string event(1000, 'x');
  for (int i = 0; i < 2000; ++i) t.send(event, now());
  // 2 MB offered, 1 MB kept: about half dropped (counted), memory bounded.
  EXPECT_GT(t.dropped(), 900u);
  EXPECT_LT(t.dropped(), 1100u);
  EXPECT_EQ(t.sent(), 0u);
}

TEST(CotTransport, AnUnknownHostIsRefusedAtConstruction) {
  EXPECT_THROW(CotTransport(CotDestination::parse("udp://no-such-host.invalid:6969")), std::invalid_argument);
}

}  // namespace
}  // namespace sea_target_geolocation
