#include "sea_target_geolocation/io/cot_transport.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <regex>
#include <stdexcept>

namespace sea_target_geolocation {

CotDestination CotDestination::parse(const std::string& url) {
  static const std::regex pattern(R"(^(udp|tcp)://([A-Za-z0-9.\-]+):([0-9]{1,5})(\?ttl=([0-9]{1,3}))?$)");
  std::smatch m;
  if (!std::regex_match(url, m, pattern)) {
    throw std::invalid_argument("CoT destination '" + url + "': expected udp://HOST:PORT[?ttl=N] or tcp://HOST:PORT");
  }
  CotDestination d;
  d.protocol = m[1] == "udp" ? Protocol::Udp : Protocol::Tcp;
  d.host = m[2];
  d.port = std::stoi(m[3]);
  if (d.port < 1 || d.port > 65535) throw std::invalid_argument("CoT destination '" + url + "': port in 1-65535");
  if (m[5].matched) {
    if (d.protocol == Protocol::Tcp) throw std::invalid_argument("CoT destination '" + url + "': ttl is for UDP");
    d.ttl = std::stoi(m[5]);
    if (d.ttl < 1 || d.ttl > 255) throw std::invalid_argument("CoT destination '" + url + "': ttl in 1-255");
  }
  return d;
}

std::string CotDestination::describe() const {
  return std::string(protocol == Protocol::Udp ? "udp://" : "tcp://") + host + ":" + std::to_string(port);
}

CotTransport::CotTransport(CotDestination destination, double retry_s)
    : destination_(std::move(destination)), retry_s_(retry_s) {
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = destination_.protocol == CotDestination::Protocol::Udp ? SOCK_DGRAM : SOCK_STREAM;
  addrinfo* found = nullptr;
  const int rc = getaddrinfo(destination_.host.c_str(), std::to_string(destination_.port).c_str(), &hints, &found);
  if (rc != 0 || !found) {
    throw std::invalid_argument("CoT destination " + destination_.describe() + ": " + gai_strerror(rc));
  }
  address_length_ = static_cast<unsigned>(std::min<std::size_t>(found->ai_addrlen, sizeof address_));
  std::memcpy(address_, found->ai_addr, address_length_);
  freeaddrinfo(found);
  if (destination_.protocol == CotDestination::Protocol::Udp) openUdp();
}

CotTransport::~CotTransport() { closeSocket(); }

void CotTransport::closeSocket() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  connected_ = connecting_ = false;
}

void CotTransport::fail(const std::string& what, int error) {
  last_error_ = what + ": " + std::strerror(error);
}

void CotTransport::openUdp() {
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd_ < 0) throw std::runtime_error(std::string("CoT: UDP socket: ") + std::strerror(errno));
  const auto* in = reinterpret_cast<const sockaddr_in*>(address_);
  if (IN_MULTICAST(ntohl(in->sin_addr.s_addr))) {
    const unsigned char ttl = static_cast<unsigned char>(destination_.ttl);
    setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_TTL, &ttl, sizeof ttl);
  }
  connected_ = true;  // a datagram socket needs no connection
}

void CotTransport::startTcp(double now_s) {
  closeSocket();
  next_attempt_s_ = now_s + retry_s_;
  fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd_ < 0) {
    fail("TCP socket", errno);
    return;
  }
  ++reconnects_;
  if (::connect(fd_, reinterpret_cast<const sockaddr*>(address_), address_length_) == 0) {
    connected_ = true;
  } else if (errno == EINPROGRESS) {
    connecting_ = true;
  } else {
    fail("connect to " + destination_.describe(), errno);
    closeSocket();
  }
}

void CotTransport::poll(double now_s) {
  if (destination_.protocol != CotDestination::Protocol::Tcp) return;
  if (fd_ < 0 && now_s >= next_attempt_s_) startTcp(now_s);
  if (connecting_) {
    pollfd p{fd_, POLLOUT, 0};
    if (::poll(&p, 1, 0) > 0) {
      int error = 0;
      socklen_t length = sizeof error;
      getsockopt(fd_, SOL_SOCKET, SO_ERROR, &error, &length);
      connecting_ = false;
      if (error == 0) {
        connected_ = true;
      } else {
        fail("connect to " + destination_.describe(), error);
        closeSocket();
      }
    }
  }
  if (connected_) flushQueue();
}

void CotTransport::flushQueue() {
  while (!queue_.empty()) {
    const std::string& front = queue_.front();
    const ssize_t n = ::send(fd_, front.data() + written_of_front_, front.size() - written_of_front_,
                             MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK) return;
      fail("send to " + destination_.describe(), errno);
      closeSocket();  // retried after retry_s; the unsent events stay queued
      written_of_front_ = 0;
      return;
    }
    written_of_front_ += static_cast<std::size_t>(n);
    if (written_of_front_ < front.size()) return;
    queued_bytes_ -= front.size();
    queue_.pop_front();
    written_of_front_ = 0;
    ++sent_;
    last_error_.clear();
  }
}

bool CotTransport::send(const std::string& event, double now_s) {
  if (destination_.protocol == CotDestination::Protocol::Udp) {
    const std::string datagram = event + "\n";
    if (::sendto(fd_, datagram.data(), datagram.size(), MSG_NOSIGNAL, reinterpret_cast<const sockaddr*>(address_),
                 address_length_) < 0) {
      fail("send to " + destination_.describe(), errno);
      ++failed_;
      return false;
    }
    ++sent_;
    last_error_.clear();
    return true;
  }
  queue_.push_back(event + "\n");
  queued_bytes_ += queue_.back().size();
  // Full: the oldest events go (each track's newer one supersedes them), never the one
  // being written.
  while (queued_bytes_ > kMaxQueuedBytes && queue_.size() > 1) {
    const auto oldest = queue_.begin() + (written_of_front_ > 0 ? 1 : 0);
    queued_bytes_ -= oldest->size();
    queue_.erase(oldest);
    ++dropped_;
    ++failed_;
  }
  const std::uint64_t before = sent_;
  poll(now_s);
  return sent_ > before && queue_.empty();
}

}  // namespace sea_target_geolocation
