// Cursor-on-Target over TLS, as TAK Server's streaming input (8089) takes it: a TLS server
// of the test's own on 127.0.0.1 that asks for a client certificate, with a CA, server
// and client certificates made here (OpenSSL's API, a temporary folder). Events arrive
// over mutual TLS; a server the CA did not sign, a client without the server's trust,
// and a server that goes away are refused, said and retried — never a crash or a block.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs12.h>
#include <openssl/ssl.h>
#include <openssl/x509v3.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>

#include "cot_polling.h"
#include "sea_target_geolocation/io/cot_transport.h"

namespace sea_target_geolocation {
namespace {

using test::now;

using Key = std::unique_ptr<EVP_PKEY, decltype(&EVP_PKEY_free)>;
using Cert = std::unique_ptr<X509, decltype(&X509_free)>;

/// A certificate for @p name, signed by @p issuer (itself when null), with @p extensions
/// ("subjectAltName" = "IP:127.0.0.1", …).
Cert makeCert(const std::string& name, EVP_PKEY* key, X509* issuer, EVP_PKEY* issuer_key,
              const std::vector<std::pair<int, std::string>>& extensions) {
  Cert c(X509_new(), X509_free);
  X509_set_version(c.get(), 2);
  static long serial = 1;
  ASN1_INTEGER_set(X509_get_serialNumber(c.get()), serial++);
  X509_gmtime_adj(X509_getm_notBefore(c.get()), -3600);
  X509_gmtime_adj(X509_getm_notAfter(c.get()), 24 * 3600);
  X509_set_pubkey(c.get(), key);
  X509_NAME_add_entry_by_txt(X509_get_subject_name(c.get()), "CN", MBSTRING_ASC,
                             reinterpret_cast<const unsigned char*>(name.c_str()), -1, -1, 0);
  X509_set_issuer_name(c.get(), issuer ? X509_get_subject_name(issuer) : X509_get_subject_name(c.get()));
  X509V3_CTX context;
  X509V3_set_ctx(&context, issuer ? issuer : c.get(), c.get(), nullptr, nullptr, 0);
  for (const auto& [nid, value] : extensions) {
    X509_EXTENSION* e = X509V3_EXT_conf_nid(nullptr, &context, nid, value.c_str());
    X509_add_ext(c.get(), e, -1);
    X509_EXTENSION_free(e);
  }
  X509_sign(c.get(), issuer_key ? issuer_key : key, EVP_sha256());
  return c;
}

void writePem(const std::string& path, X509* cert, EVP_PKEY* key) {
  FILE* f = std::fopen(path.c_str(), "w");
  if (cert) PEM_write_X509(f, cert);
  if (key) PEM_write_PrivateKey(f, key, nullptr, nullptr, 0, nullptr, nullptr);
  std::fclose(f);
}

/// @p key encrypted with @p password (AES-256), as TAK Server's certificate tools write it.
void writeEncryptedKey(const std::string& path, EVP_PKEY* key, const char* password) {
  FILE* f = std::fopen(path.c_str(), "w");
  PEM_write_PrivateKey(f, key, EVP_aes_256_cbc(), nullptr, 0, nullptr, const_cast<char*>(password));
  std::fclose(f);
}

/// A PKCS#12 file of @p cert (and @p key when given) with @p password, as TAK Server hands
/// out a user's certificate (key included) and its truststore (the CA alone).
void writePkcs12(const std::string& path, X509* cert, EVP_PKEY* key, const char* password) {
  PKCS12* p12 = PKCS12_create(password, "seageo", key, key ? cert : nullptr, nullptr, 0, 0, 0, 0, 0);
  if (!key) {  // (a truststore: the certificate alone)
    STACK_OF(X509)* certs = sk_X509_new_null();
    sk_X509_push(certs, cert);
    PKCS12_free(p12);
    p12 = PKCS12_create(password, "ca", nullptr, nullptr, certs, 0, 0, 0, 0, 0);
    sk_X509_free(certs);
  }
  FILE* f = std::fopen(path.c_str(), "wb");
  i2d_PKCS12_fp(f, p12);
  std::fclose(f);
  PKCS12_free(p12);
}

/// A CA, a server certificate for 127.0.0.1 and a client certificate, both signed by it,
/// as PEM files in a temporary folder; and a second CA that signed nothing of ours.
struct Pki {
  std::filesystem::path dir = std::filesystem::temp_directory_path() / ("cot_tls_" + std::to_string(::getpid()));
  Key ca_key{EVP_EC_gen("P-256"), EVP_PKEY_free}, server_key{EVP_EC_gen("P-256"), EVP_PKEY_free};
  Key client_key{EVP_EC_gen("P-256"), EVP_PKEY_free}, other_key{EVP_EC_gen("P-256"), EVP_PKEY_free};
  Cert ca{nullptr, X509_free}, server{nullptr, X509_free}, client{nullptr, X509_free}, other{nullptr, X509_free};
  Pki() {
    std::filesystem::create_directories(dir);
    const std::vector<std::pair<int, std::string>> authority{{NID_basic_constraints, "critical,CA:TRUE"},
                                                              {NID_key_usage, "critical,keyCertSign"}};
    ca = makeCert("seageo test CA", ca_key.get(), nullptr, nullptr, authority);
    other = makeCert("another CA", other_key.get(), nullptr, nullptr, authority);
    server = makeCert("tak-server", server_key.get(), ca.get(), ca_key.get(), {{NID_subject_alt_name, "IP:127.0.0.1"}});
    client = makeCert("seageo aircraft", client_key.get(), ca.get(), ca_key.get(), {});
    writePem(path("ca.pem"), ca.get(), nullptr);
    writePem(path("other_ca.pem"), other.get(), nullptr);
    writePem(path("client.pem"), client.get(), nullptr);
    writePem(path("client.key"), nullptr, client_key.get());
  }
  ~Pki() { std::filesystem::remove_all(dir); }
  std::string path(const char* name) const { return (dir / name).string(); }
  CotTlsFiles clientFiles(const char* ca_file = "ca.pem") const {
    return {path(ca_file), path("client.pem"), path("client.key"), ""};
  }
};

/// TAK Server's TLS input, small: on 127.0.0.1, one client at a time, a client
/// certificate signed by the CA required; what arrives is kept. A server made @p held
/// answers no one until release(): the kernel takes the connection, the handshake waits.
class TlsServer {
 public:
  explicit TlsServer(const Pki& pki, X509* cert, EVP_PKEY* key, bool held = false)
      : context_(SSL_CTX_new(TLS_server_method())), held_(held) {
    SSL_CTX_use_certificate(context_, cert);
    SSL_CTX_use_PrivateKey(context_, key);
    X509_STORE_add_cert(SSL_CTX_get_cert_store(context_), pki.ca.get());
    SSL_CTX_set_verify(context_, SSL_VERIFY_PEER | SSL_VERIFY_FAIL_IF_NO_PEER_CERT, nullptr);
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    const int one = 1;
    setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a);
    socklen_t length = sizeof a;
    getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &length);
    port = ntohs(a.sin_port);
    ::listen(fd_, 4);
    thread_ = std::thread([this] { serve(); });
  }
  ~TlsServer() {
    stop_ = true;
    thread_.join();
    ::close(fd_);
    SSL_CTX_free(context_);
  }
  std::string received() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return received_;
  }
  int handshakes_refused() const { return refused_; }
  void release() { held_ = false; }
  int port = 0;

 private:
  void serve() {
    // (SIGPIPE held back in the server's thread only: a client that hangs up mid-handshake
    // must not end the test, while one our transport raised still would)
    sigset_t pipe;
    sigemptyset(&pipe);
    sigaddset(&pipe, SIGPIPE);
    pthread_sigmask(SIG_BLOCK, &pipe, nullptr);
    while (!stop_) {
      if (held_) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
        continue;
      }
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 50) <= 0) continue;
      const int client = ::accept(fd_, nullptr, nullptr);
      SSL* tls = SSL_new(context_);
      SSL_set_fd(tls, client);
      if (SSL_accept(tls) == 1) {
        char buffer[4096];
        while (!stop_) {
          pollfd q{client, POLLIN, 0};
          if (SSL_pending(tls) == 0 && ::poll(&q, 1, 50) <= 0) continue;
          const int n = SSL_read(tls, buffer, sizeof buffer);
          if (n <= 0) break;
          std::lock_guard<std::mutex> lock(mutex_);
          received_.append(buffer, static_cast<std::size_t>(n));
        }
      } else {
        ++refused_;
      }
      SSL_free(tls);
      ::close(client);
    }
  }
  SSL_CTX* context_;
  int fd_ = -1;
  std::atomic<bool> stop_{false};
  std::atomic<bool> held_;
  std::atomic<int> refused_{0};
  mutable std::mutex mutex_;
  std::string received_;
  std::thread thread_;
};

template <typename Done>
bool pollUntil(CotTransport& t, Done done) {
  return test::pollUntil(t, done, 3.0);
}

TEST(CotTls, EventsReachTakServersTlsInputWithOurCertificate) {
  const Pki pki;
  // (held until both events are queued: were the server let answer at once, a busy
  // machine could see the handshake end within the first send)
  TlsServer server(pki, pki.server.get(), pki.server_key.get(), true);
  CotTransport t(CotDestination::parse("tls://127.0.0.1:" + std::to_string(server.port)), 0.2, pki.clientFiles());
  EXPECT_FALSE(t.send("<event uid=\"a\"/>", now()));  // (queued: the handshake is under way)
  EXPECT_FALSE(t.send("<event uid=\"b\"/>", now()));
  server.release();
  ASSERT_TRUE(pollUntil(t, [&] { return server.received().size() >= 34; })) << t.lastError();
  EXPECT_EQ(server.received(), "<event uid=\"a\"/>\n<event uid=\"b\"/>\n");
  EXPECT_TRUE(t.connected());
  EXPECT_EQ(t.sent(), 2u);
  EXPECT_TRUE(t.lastError().empty()) << t.lastError();
  // A big event goes out whole (TLS records, partial writes).
  const std::string big = "<event remarks=\"" + std::string(200000, 'x') + "\"/>";
  t.send(big, now());
  ASSERT_TRUE(pollUntil(t, [&] { return server.received().size() >= 34 + big.size() + 1; })) << t.lastError();
  EXPECT_EQ(server.received().substr(34), big + "\n");
}

TEST(CotTls, AServerTheCaDidNotSignIsRefusedSaidAndRetried) {
  const Pki pki;
  // The server shows a certificate of another CA: not TAK Server, or not ours.
  const Cert stranger = makeCert("stranger", pki.server_key.get(), pki.other.get(), pki.other_key.get(),
                                 {{NID_subject_alt_name, "IP:127.0.0.1"}});
  TlsServer server(pki, stranger.get(), pki.server_key.get());
  CotTransport t(CotDestination::parse("tls://127.0.0.1:" + std::to_string(server.port)), 0.1, pki.clientFiles());
  t.send("<event/>", now());
  ASSERT_TRUE(pollUntil(t, [&] { return !t.lastError().empty(); }));
  EXPECT_NE(t.lastError().find("server certificate not accepted"), std::string::npos) << t.lastError();
  EXPECT_FALSE(t.connected());
  const auto attempts = t.reconnects();
  EXPECT_TRUE(pollUntil(t, [&] { return t.reconnects() > attempts; })) << "retried after retry_s";
  EXPECT_TRUE(server.received().empty());
}

TEST(CotTls, AServerThatDoesNotKnowOurCertificateRefusesUs) {
  const Pki pki;
  TlsServer server(pki, pki.server.get(), pki.server_key.get());
  // Our certificate signed by a CA the server does not trust.
  const Cert self = makeCert("impostor", pki.client_key.get(), pki.other.get(), pki.other_key.get(), {});
  writePem(pki.path("impostor.pem"), self.get(), nullptr);
  CotTransport t(CotDestination::parse("tls://127.0.0.1:" + std::to_string(server.port)), 0.1,
                 {pki.path("ca.pem"), pki.path("impostor.pem"), pki.path("client.key"), ""});
  t.send("<event/>", now());
  EXPECT_TRUE(pollUntil(t, [&] { return !t.lastError().empty() && server.handshakes_refused() > 0; })) << t.lastError();
  EXPECT_TRUE(server.received().empty());
  EXPECT_EQ(t.sent(), 0u);
}

TEST(CotTls, AServerThatGoesAwayIsSaidAndTheEventsWaitForItsReturn) {
  const Pki pki;
  auto server = std::make_unique<TlsServer>(pki, pki.server.get(), pki.server_key.get());
  const int port = server->port;
  CotTransport t(CotDestination::parse("tls://127.0.0.1:" + std::to_string(port)), 0.1, pki.clientFiles());
  t.send("<event uid=\"1\"/>", now());
  ASSERT_TRUE(pollUntil(t, [&] { return t.sent() == 1; })) << t.lastError();
  server.reset();  // TAK Server restarts: its end of the connection is closed
  ASSERT_TRUE(pollUntil(t, [&] { return !t.connected(); })) << "the closed connection is seen";
  EXPECT_FALSE(t.lastError().empty());
  t.send("<event uid=\"2\"/>", now());  // (queued while the server is away; written on a dead socket never)
  EXPECT_EQ(t.sent(), 1u);
}

TEST(CotTls, TakServersOwnFilesServeAsTheyAre) {
  // TAK Server's certificate tools give a user's .p12 (certificate and key), a truststore
  // .p12 (the CA) and PEM files whose key is encrypted, all with one password.
  const Pki pki;
  writePkcs12(pki.path("user.p12"), pki.client.get(), pki.client_key.get(), "atakatak");
  writePkcs12(pki.path("truststore-root.p12"), pki.ca.get(), nullptr, "atakatak");
  writeEncryptedKey(pki.path("user.key"), pki.client_key.get(), "atakatak");
  TlsServer server(pki, pki.server.get(), pki.server_key.get());
  const auto to = CotDestination::parse("tls://127.0.0.1:" + std::to_string(server.port));
  auto t = std::make_unique<CotTransport>(
      to, 0.2, CotTlsFiles{pki.path("truststore-root.p12"), pki.path("user.p12"), "", "atakatak"});
  t->send("<event uid=\"p12\"/>", now());
  ASSERT_TRUE(pollUntil(*t, [&] { return t->sent() == 1; })) << t->lastError();
  ASSERT_TRUE(pollUntil(*t, [&] { return server.received() == "<event uid=\"p12\"/>\n"; })) << server.received();
  // (one client at a time: the server moves on when this one has gone)
  t = std::make_unique<CotTransport>(
      to, 0.2, CotTlsFiles{pki.path("ca.pem"), pki.path("client.pem"), pki.path("user.key"), "atakatak"});
  t->send("<event uid=\"pem\"/>", now());
  ASSERT_TRUE(pollUntil(*t, [&] { return t->sent() == 1; })) << t->lastError();
  // Without the password, or with a wrong one, the files are refused at start, saying which.
  for (const char* password : {"", "wrong"}) {
    for (const CotTlsFiles& files : {CotTlsFiles{pki.path("ca.pem"), pki.path("user.p12"), "", password},
                                     CotTlsFiles{pki.path("truststore-root.p12"), pki.path("client.pem"),
                                                 pki.path("client.key"), password},
                                     CotTlsFiles{pki.path("ca.pem"), pki.path("client.pem"), pki.path("user.key"), password}}) {
      try {
        CotTransport refused(to, 1.0, files);
        ADD_FAILURE() << "taken with password '" << password << "': " << files.ca << " " << files.cert;
      } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("password"), std::string::npos) << e.what();
      }
    }
  }
  EXPECT_THROW(CotTransport(to, 1.0, {pki.path("ca.pem"), pki.path("user.p12"), pki.path("client.key"), "atakatak"}),
               std::invalid_argument) << "a .p12 holds its own key";
}

TEST(CotTls, MissingOrWrongFilesAreRefusedAtConstruction) {
  const Pki pki;
  const auto to = CotDestination::parse("tls://127.0.0.1:8089");
  EXPECT_THROW(CotTransport(to, 1.0, {}), std::invalid_argument);  // no files
  EXPECT_THROW(CotTransport(to, 1.0, {pki.path("none.pem"), pki.path("client.pem"), pki.path("client.key"), ""}),
               std::invalid_argument);
  // A key that is not the certificate's.
  writePem(pki.path("other.key"), nullptr, pki.other_key.get());
  try {
    CotTransport(to, 1.0, {pki.path("ca.pem"), pki.path("client.pem"), pki.path("other.key"), ""});
    ADD_FAILURE() << "a key that is not the certificate's was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("key " + pki.path("other.key")), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(CotTransport(to, 1.0, pki.clientFiles()));
  EXPECT_EQ(to.describe(), "tls://127.0.0.1:8089");
}

}  // namespace
}  // namespace sea_target_geolocation
