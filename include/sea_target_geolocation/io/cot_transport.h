/**
 * @file cot_transport.h
 * @brief Where Cursor-on-Target events go (docs/ros.md "CotSender"): UDP to a
 * multicast group (TAK's situational-awareness default 239.2.3.1:6969) or one host, TCP
 * to TAK Server's plain-text input (port 8087), or TLS to its streaming input (port
 * 8089: OpenSSL, the server verified against the CA given, our client certificate shown
 * to it). Never blocks the caller: a connection (and its TLS handshake) is made without
 * waiting, events queue (bounded) while it is being made, and a refused, failed or lost
 * connection is retried every retry_s; every failure is counted and the last one said,
 * never thrown after construction.
 */
#pragma once

#include <cstdint>
#include <deque>
#include <string>

struct ssl_st;
struct ssl_ctx_st;

namespace sea_target_geolocation {

/// TLS to TAK Server: the files its certificate tools give (PEM, or PKCS#12 by the
/// extension .p12/.pfx).
struct CotTlsFiles {
  std::string ca;        ///< the CA that signed the server's certificate: PEM, or a truststore .p12
  std::string cert;      ///< our client certificate (chain), shown to the server: PEM, or a .p12 with its key
  std::string key;       ///< with a PEM certificate: its private key (PEM); none with a .p12
  std::string password;  ///< of the .p12 files, or of an encrypted PEM key (TAK's default: atakatak)
};

struct CotDestination {
  enum class Protocol { Udp, Tcp, Tls };
  Protocol protocol = Protocol::Udp;
  std::string host;
  int port = 0;
  int ttl = 1;  ///< multicast hops (`?ttl=N`); 1 stays on the local network
  /// `udp://HOST:PORT[?ttl=N]`, `tcp://HOST:PORT` or `tls://HOST:PORT`; std::invalid_argument
  /// naming what is wrong.
  static CotDestination parse(const std::string& url);
  std::string describe() const;
};

class CotTransport {
 public:
  /// Resolves the host and, for TLS, loads @p tls's files (std::invalid_argument when one
  /// cannot be: what and why), and opens the socket.
  explicit CotTransport(CotDestination destination, double retry_s = 5.0, const CotTlsFiles& tls = {});
  ~CotTransport();
  CotTransport(const CotTransport&) = delete;
  CotTransport& operator=(const CotTransport&) = delete;

  /// Sends one event (a newline is added) at monotonic time @p now_s; false when it did
  /// not go out now (UDP: the send failed; TCP: queued or dropped while not connected).
  bool send(const std::string& event, double now_s);
  /// TCP and TLS: moves queued bytes, finishes or retries the connection and the
  /// handshake, and reads (and discards) what the server sends (send() calls it).
  void poll(double now_s);

  bool connected() const { return connected_; }
  std::uint64_t sent() const { return sent_; }
  std::uint64_t failed() const { return failed_; }      ///< events that could not go out
  std::uint64_t dropped() const { return dropped_; }    ///< TCP: queued events dropped (queue full)
  std::uint64_t reconnects() const { return reconnects_; }
  /// The latest failure (empty when none since the last event that went out).
  const std::string& lastError() const { return last_error_; }
  const CotDestination& destination() const { return destination_; }
  /// The most bytes queued while TCP is not connected (the oldest events go first).
  static constexpr std::size_t kMaxQueuedBytes = 1 << 20;

 private:
  void openUdp();
  void startTcp(double now_s);
  void closeSocket();
  void fail(const std::string& what, int error);
  void failTls(const std::string& what);
  void flushQueue();
  /// TCP connected: TLS starts its handshake, plain TCP is ready.
  void onConnected();
  void handshake();
  void drain();

  CotDestination destination_;
  double retry_s_;
  int fd_ = -1;
  bool connected_ = false, connecting_ = false, handshaking_ = false;
  ssl_ctx_st* tls_context_ = nullptr;
  ssl_st* tls_ = nullptr;
  double next_attempt_s_ = 0.0;
  std::deque<std::string> queue_;  ///< TCP: whole events not yet (fully) written
  std::size_t queued_bytes_ = 0, written_of_front_ = 0;
  std::uint64_t sent_ = 0, failed_ = 0, dropped_ = 0, reconnects_ = 0;
  std::string last_error_;
  unsigned char address_[128] = {};  ///< the resolved sockaddr
  unsigned address_length_ = 0;
};

}  // namespace sea_target_geolocation
