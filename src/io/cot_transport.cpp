#include "sea_target_geolocation/io/cot_transport.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <openssl/err.h>
#include <openssl/pkcs12.h>
#include <openssl/ssl.h>
#include <openssl/x509v3.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <regex>
#include <stdexcept>

namespace sea_target_geolocation {

CotDestination CotDestination::parse(const std::string& url) {
  static const std::regex pattern(R"(^(udp|tcp|tls)://([A-Za-z0-9.\-]+):([0-9]{1,5})(\?ttl=([0-9]{1,3}))?$)");
  std::smatch m;
  if (!std::regex_match(url, m, pattern)) {
    throw std::invalid_argument("CoT destination '" + url +
                                "': expected udp://HOST:PORT[?ttl=N], tcp://HOST:PORT or tls://HOST:PORT");
  }
  CotDestination d;
  d.protocol = m[1] == "udp" ? Protocol::Udp : m[1] == "tcp" ? Protocol::Tcp : Protocol::Tls;
  d.host = m[2];
  d.port = std::stoi(m[3]);
  if (d.port < 1 || d.port > 65535) throw std::invalid_argument("CoT destination '" + url + "': port in 1-65535");
  if (m[5].matched) {
    if (d.protocol != Protocol::Udp) throw std::invalid_argument("CoT destination '" + url + "': ttl is for UDP");
    d.ttl = std::stoi(m[5]);
    if (d.ttl < 1 || d.ttl > 255) throw std::invalid_argument("CoT destination '" + url + "': ttl in 1-255");
  }
  return d;
}

std::string CotDestination::describe() const {
  const char* scheme = protocol == Protocol::Udp ? "udp://" : protocol == Protocol::Tcp ? "tcp://" : "tls://";
  return scheme + host + ":" + std::to_string(port);
}

namespace {

/// SIGPIPE held back in this thread while OpenSSL writes to a socket the server may have
/// closed (it writes without MSG_NOSIGNAL, and the signal would end the process); one
/// raised meanwhile is taken, the write's own error saying what happened.
class NoSigpipe {
 public:
  NoSigpipe() {
    sigemptyset(&pipe_);
    sigaddset(&pipe_, SIGPIPE);
    sigset_t pending;
    sigpending(&pending);
    was_pending_ = sigismember(&pending, SIGPIPE) == 1;
    pthread_sigmask(SIG_BLOCK, &pipe_, &old_);
  }
  ~NoSigpipe() {
    sigset_t pending;
    sigpending(&pending);
    if (!was_pending_ && sigismember(&pending, SIGPIPE) == 1) {
      const timespec now{0, 0};
      sigtimedwait(&pipe_, nullptr, &now);
    }
    pthread_sigmask(SIG_SETMASK, &old_, nullptr);
  }
  NoSigpipe(const NoSigpipe&) = delete;
  NoSigpipe& operator=(const NoSigpipe&) = delete;

 private:
  sigset_t pipe_, old_;
  bool was_pending_ = false;
};

/// OpenSSL's queued errors as one line (and the queue cleared).
std::string opensslErrors() {
  std::string text;
  while (const unsigned long e = ERR_get_error()) {
    char line[256];
    ERR_error_string_n(e, line, sizeof line);
    text += (text.empty() ? "" : "; ") + std::string(line);
  }
  return text.empty() ? "no detail from OpenSSL" : text;
}

bool isPkcs12(const std::string& path) {
  const auto dot = path.rfind('.');
  if (dot == std::string::npos) return false;
  std::string ext = path.substr(dot + 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == "p12" || ext == "pfx";
}

/// The certificate, key and further certificates of a PKCS#12 file (TAK Server's user
/// .p12 and truststore .p12), opened with @p password; false when it cannot be.
struct Pkcs12Contents {
  EVP_PKEY* key = nullptr;
  X509* cert = nullptr;
  STACK_OF(X509)* others = nullptr;
  ~Pkcs12Contents() {
    EVP_PKEY_free(key);
    X509_free(cert);
    sk_X509_pop_free(others, X509_free);
  }
  bool read(const std::string& path, const std::string& password) {
    FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) return false;
    PKCS12* p12 = d2i_PKCS12_fp(f, nullptr);
    std::fclose(f);
    const bool ok = p12 && PKCS12_parse(p12, password.c_str(), &key, &cert, &others) == 1;
    PKCS12_free(p12);
    return ok;
  }
};

/// The server's CA: a PEM file, or the certificates of a PKCS#12 truststore.
bool loadCa(SSL_CTX* context, const CotTlsFiles& files) {
  if (!isPkcs12(files.ca)) return SSL_CTX_load_verify_locations(context, files.ca.c_str(), nullptr) == 1;
  Pkcs12Contents store;
  if (!store.read(files.ca, files.password)) return false;
  X509_STORE* trusted = SSL_CTX_get_cert_store(context);
  int added = 0;
  if (store.cert) added += X509_STORE_add_cert(trusted, store.cert);
  for (int i = 0; store.others && i < sk_X509_num(store.others); ++i) {
    added += X509_STORE_add_cert(trusted, sk_X509_value(store.others, i));
  }
  return added > 0;
}

/// Our certificate and key: PEM files (the key unencrypted, or encrypted with the
/// password), or one PKCS#12 file holding both; the reason when they cannot be loaded.
std::string loadIdentity(SSL_CTX* context, const CotTlsFiles& files) {
  if (isPkcs12(files.cert)) {
    if (!files.key.empty()) return "a .p12 holds its own key: give no key file with it";
    Pkcs12Contents id;
    if (!id.read(files.cert, files.password)) return "certificate " + files.cert + " (wrong password?)";
    if (!id.cert || !id.key || SSL_CTX_use_certificate(context, id.cert) != 1 ||
        SSL_CTX_use_PrivateKey(context, id.key) != 1) {
      return "certificate " + files.cert + ": no certificate and key in it";
    }
    for (int i = 0; id.others && i < sk_X509_num(id.others); ++i) {
      SSL_CTX_add1_chain_cert(context, sk_X509_value(id.others, i));
    }
  } else {
    if (files.key.empty()) return "TLS needs the key file";
    if (SSL_CTX_use_certificate_chain_file(context, files.cert.c_str()) != 1) return "certificate " + files.cert;
    if (SSL_CTX_use_PrivateKey_file(context, files.key.c_str(), SSL_FILETYPE_PEM) != 1) {
      if (ERR_GET_REASON(ERR_peek_last_error()) == X509_R_KEY_VALUES_MISMATCH) {
        return "key " + files.key + " is not the certificate's";
      }
      return "key " + files.key + (files.password.empty() ? " (encrypted? give its password)" : " (wrong password?)");
    }
  }
  if (SSL_CTX_check_private_key(context) != 1) return "the key is not the certificate's";
  return "";
}

/// A client context: TLS 1.2, the server verified against @p files.ca, our certificate and
/// key shown to it. (TLS 1.3 would end our handshake before the server has judged our
/// certificate: a server refusing it would throw away the first events we count sent. TAK
/// Server takes 1.2.)
ssl_ctx_st* clientContext(const CotTlsFiles& files, const std::string& where) {
  for (const auto& [name, path] : {std::pair{"CA", &files.ca}, {"certificate", &files.cert}}) {
    if (path->empty()) throw std::invalid_argument(where + ": TLS needs the " + std::string(name) + " file");
  }
  SSL_CTX* context = SSL_CTX_new(TLS_client_method());
  if (!context) throw std::invalid_argument(where + ": " + opensslErrors());
  auto refuse = [&](const std::string& what) {
    const std::string why = opensslErrors();
    SSL_CTX_free(context);
    throw std::invalid_argument(where + ": " + what + ": " + why);
  };
  SSL_CTX_set_min_proto_version(context, TLS1_2_VERSION);
  SSL_CTX_set_max_proto_version(context, TLS1_2_VERSION);
  // (OpenSSL's default callback reads an encrypted PEM key's password from here)
  SSL_CTX_set_default_passwd_cb_userdata(context, const_cast<char*>(files.password.c_str()));
  if (!loadCa(context, files)) refuse("CA " + files.ca + (isPkcs12(files.ca) ? " (wrong password?)" : ""));
  const std::string identity = loadIdentity(context, files);
  SSL_CTX_set_default_passwd_cb_userdata(context, nullptr);
  if (!identity.empty()) refuse(identity);
  SSL_CTX_set_verify(context, SSL_VERIFY_PEER, nullptr);
  // (an event is written in pieces when the socket is full; the queue keeps it in place)
  SSL_CTX_set_mode(context, SSL_MODE_ENABLE_PARTIAL_WRITE | SSL_MODE_ACCEPT_MOVING_WRITE_BUFFER);
  return context;
}

}  // namespace

CotTransport::CotTransport(CotDestination destination, double retry_s, const CotTlsFiles& tls)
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
  if (destination_.protocol == CotDestination::Protocol::Tls) {
    tls_context_ = clientContext(tls, "CoT destination " + destination_.describe());
  }
}

CotTransport::~CotTransport() {
  closeSocket();
  if (tls_context_) SSL_CTX_free(tls_context_);
}

void CotTransport::closeSocket() {
  if (tls_) SSL_free(tls_);
  tls_ = nullptr;
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  connected_ = connecting_ = handshaking_ = false;
}

void CotTransport::failTls(const std::string& what) {
  const long verified = tls_ ? SSL_get_verify_result(tls_) : X509_V_OK;
  last_error_ = what + ": " +
                (verified != X509_V_OK ? std::string("server certificate not accepted: ") + X509_verify_cert_error_string(verified)
                                       : opensslErrors());
  ERR_clear_error();
}

void CotTransport::onConnected() {
  if (destination_.protocol != CotDestination::Protocol::Tls) {
    connected_ = true;
    return;
  }
  tls_ = SSL_new(tls_context_);
  if (!tls_ || SSL_set_fd(tls_, fd_) != 1) {
    failTls("TLS to " + destination_.describe());
    closeSocket();
    return;
  }
  // The server's certificate must name the host we asked for (an address or a name).
  X509_VERIFY_PARAM* param = SSL_get0_param(tls_);
  if (X509_VERIFY_PARAM_set1_ip_asc(param, destination_.host.c_str()) != 1) {
    X509_VERIFY_PARAM_set1_host(param, destination_.host.c_str(), 0);
    SSL_set_tlsext_host_name(tls_, destination_.host.c_str());
  }
  handshaking_ = true;
  handshake();
}

void CotTransport::handshake() {
  const int r = SSL_connect(tls_);
  if (r == 1) {
    handshaking_ = false;
    connected_ = true;
    return;
  }
  const int why = SSL_get_error(tls_, r);
  if (why == SSL_ERROR_WANT_READ || why == SSL_ERROR_WANT_WRITE) return;  // (the next poll goes on)
  failTls("TLS handshake with " + destination_.describe());
  closeSocket();
}

void CotTransport::drain() {
  // What the server sends (TAK Server's pings, TLS's own records after the handshake) is
  // read and let go, so that its buffers never fill; an end of stream means it closed the
  // connection.
  char buffer[4096];
  for (;;) {
    const int n = tls_ ? SSL_read(tls_, buffer, sizeof buffer)
                       : static_cast<int>(::recv(fd_, buffer, sizeof buffer, MSG_DONTWAIT));
    if (n > 0) continue;
    if (tls_) {
      const int why = SSL_get_error(tls_, n);
      if (why == SSL_ERROR_WANT_READ || why == SSL_ERROR_WANT_WRITE) return;
      failTls("TLS from " + destination_.describe() + (why == SSL_ERROR_ZERO_RETURN ? ": closed by the server" : ""));
    } else {
      if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return;
      if (n == 0) last_error_ = "connection to " + destination_.describe() + " closed by the server";
      if (n < 0) fail("receive from " + destination_.describe(), errno);
    }
    closeSocket();  // retried after retry_s; the unsent events stay queued
    written_of_front_ = 0;
    return;
  }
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
    onConnected();
  } else if (errno == EINPROGRESS) {
    connecting_ = true;
  } else {
    fail("connect to " + destination_.describe(), errno);
    closeSocket();
  }
}

void CotTransport::poll(double now_s) {
  if (destination_.protocol == CotDestination::Protocol::Udp) return;
  const NoSigpipe guard;
  if (fd_ < 0 && now_s >= next_attempt_s_) startTcp(now_s);
  if (connecting_) {
    pollfd p{fd_, POLLOUT, 0};
    if (::poll(&p, 1, 0) > 0) {
      int error = 0;
      socklen_t length = sizeof error;
      getsockopt(fd_, SOL_SOCKET, SO_ERROR, &error, &length);
      connecting_ = false;
      if (error == 0) {
        onConnected();
      } else {
        fail("connect to " + destination_.describe(), error);
        closeSocket();
      }
    }
  }
  if (handshaking_) handshake();
  if (connected_) drain();
  if (connected_) flushQueue();
}

void CotTransport::flushQueue() {
  while (!queue_.empty()) {
    const std::string& front = queue_.front();
    const char* from = front.data() + written_of_front_;
    const std::size_t left = front.size() - written_of_front_;
    const ssize_t n = tls_ ? SSL_write(tls_, from, static_cast<int>(left)) : ::send(fd_, from, left, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n == 0 && !tls_) return;
    if (n <= 0) {
      if (tls_) {
        const int why = SSL_get_error(tls_, static_cast<int>(n));
        if (why == SSL_ERROR_WANT_READ || why == SSL_ERROR_WANT_WRITE) return;
        failTls("TLS to " + destination_.describe());
      } else {
        if (errno == EAGAIN || errno == EWOULDBLOCK) return;
        fail("send to " + destination_.describe(), errno);
      }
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
