// The CotSender's datagrams during a replay (to 127.0.0.1 only), checked against the
// events `seageo convert --cot` writes for the same bag: each valid by the schema of
// test/data/cot/event.xsd, the same positions and ce for the same uid and time, the rate
// limit kept, the platform and its sensor sent.
#pragma once

#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <fstream>
#include <iterator>
#include <map>
#include <mutex>
#include <regex>
#include <string>
#include <thread>
#include <vector>

namespace sea_target_geolocation {

/// Receives datagrams on 127.0.0.1:port in a thread of its own.
class CotListener {
 public:
  explicit CotListener(int port) {
    fd_ = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    bound_ = ::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
    thread_ = std::thread([this] {
      char buffer[65536];
      while (!stop_) {
        pollfd p{fd_, POLLIN, 0};
        if (::poll(&p, 1, 100) <= 0) continue;
        const ssize_t n = ::recv(fd_, buffer, sizeof buffer, 0);
        if (n <= 0) continue;
        std::lock_guard<std::mutex> lock(mutex_);
        events_.emplace_back(buffer, static_cast<std::size_t>(n));
      }
    });
  }
  ~CotListener() {
    stop_ = true;
    thread_.join();
    ::close(fd_);
  }
  bool bound() const { return bound_; }
  std::vector<std::string> events() {
    std::lock_guard<std::mutex> lock(mutex_);
    return events_;
  }

 private:
  int fd_ = -1;
  bool bound_ = false;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  std::mutex mutex_;
  std::vector<std::string> events_;
};

/// Runs @p argv (no shell), its stderr to @p stderr_path; its exit code, or −1.
inline int runQuietly(const std::vector<std::string>& argv, const std::string& stderr_path) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 2, stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return -1;
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

struct CotFacts {
  std::string uid, time;
  double lat = 0, lon = 0, ce = 0;
  bool sensor = false;
};

inline CotFacts cotFacts(const std::string& xml) {
  auto attr = [&xml](const char* element, const char* name) {
    std::smatch m;
    const std::regex pattern(std::string("<") + element + "\\b[^>]*\\s" + name + "=\"([^\"]*)\"");
    return std::regex_search(xml, m, pattern) ? m[1].str() : std::string();
  };
  CotFacts f;
  f.uid = attr("event", "uid");
  f.time = attr("event", "time");
  f.lat = std::atof(attr("point", "lat").c_str());
  f.lon = std::atof(attr("point", "lon").c_str());
  f.ce = std::atof(attr("point", "ce").c_str());
  f.sensor = xml.find("<sensor ") != std::string::npos;
  return f;
}

/// The live events against the offline ones (one event per line of @p offline_path).
inline void checkCot(const std::vector<std::string>& live, const std::string& offline_path, const std::string& schema,
                     const std::string& work_dir, double min_interval_s) {
  ASSERT_FALSE(live.empty()) << "no CoT datagram arrived";
  // Every datagram a whole event, valid by the schema.
  const std::string all = work_dir + "/live_cot.xml";
  {
    std::ofstream out(all);
    out << "<events>\n";
    for (const std::string& e : live) out << e;
    out << "</events>\n";
  }
  EXPECT_EQ(runQuietly({"xmllint", "--noout", "--schema", schema, all}, work_dir + "/xmllint.txt"), 0)
      << "see " << work_dir << "/xmllint.txt";
  std::map<std::pair<std::string, std::string>, CotFacts> offline;
  std::ifstream in(offline_path);
  std::size_t offline_tracks = 0;
  for (std::string line; std::getline(in, line);) {
    const CotFacts f = cotFacts(line);
    if (f.uid.find(".T") == std::string::npos) continue;
    offline[{f.uid, f.time}] = f;
    ++offline_tracks;
  }
  ASSERT_GT(offline_tracks, 10u) << offline_path;
  std::size_t matched = 0, platform = 0, with_sensor = 0;
  double worst_deg = 0, worst_ce = 0;
  std::map<std::string, double> last_time;
  for (const std::string& e : live) {
    const CotFacts f = cotFacts(e);
    if (f.uid.find(".T") == std::string::npos) {
      ++platform;
      with_sensor += f.sensor;
      continue;
    }
    // The rate limit: event times of one uid at least min_interval_s apart.
    const double t = std::stod(f.time.substr(17, 6)) + 60.0 * std::stod(f.time.substr(14, 2));
    if (last_time.count(f.uid)) {
      EXPECT_GE(t - last_time[f.uid], min_interval_s - 1e-3) << f.uid << " " << f.time;
    }
    last_time[f.uid] = t;
    const auto it = offline.find({f.uid, f.time});
    if (it == offline.end()) continue;
    ++matched;
    worst_deg = std::max({worst_deg, std::abs(f.lat - it->second.lat), std::abs(f.lon - it->second.lon)});
    worst_ce = std::max(worst_ce, std::abs(f.ce - it->second.ce));
  }
  // The live tracks equal tracks.csv (checked above); their events the offline ones.
  EXPECT_GE(matched, offline_tracks * 9 / 10) << "live track events found offline, of " << offline_tracks;
  EXPECT_LT(worst_deg, 1e-7);  // 1 cm: both print 1e-8°
  EXPECT_LE(worst_ce, 0.11);   // both print 0.1 m
  EXPECT_GE(platform, 5u);
  EXPECT_EQ(with_sensor, platform);
  std::printf("replay: %zu CoT datagrams, %zu track events matched offline (of %zu), %zu platform events; largest "
              "difference %.2g deg, ce %.2g m\n", live.size(), matched, offline_tracks, platform, worst_deg, worst_ce);
}

/// The intervals (start, area_km2) of a coverage.geojson document, in order.
inline std::vector<std::pair<std::string, double>> coverageIntervals(const std::string& geojson) {
  std::vector<std::pair<std::string, double>> out;
  static const std::regex pattern(R"re("kind":"interval","start":"([^"]+)","end":"[^"]+","area_km2":([0-9.]+))re");
  for (auto it = std::sregex_iterator(geojson.begin(), geojson.end(), pattern); it != std::sregex_iterator(); ++it) {
    out.emplace_back((*it)[1].str(), std::stod((*it)[2].str()));
  }
  return out;
}

/// The live `coverage` document against process's coverage.geojson: every interval the
/// live side has closed the same, to the 1e-4 km² both print. Offline the end of the
/// recording closes the last one or two (a sample past the end's final answer never
/// comes live).
inline void checkCoverage(const std::string& live_document, const std::string& offline_path) {
  std::ifstream in(offline_path);
  const std::string offline((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto expected = coverageIntervals(offline), got = coverageIntervals(live_document);
  ASSERT_GE(expected.size(), 3u) << offline_path;
  ASSERT_GE(got.size() + 2, expected.size()) << "live intervals closed, of " << expected.size();
  ASSERT_LE(got.size(), expected.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].first, expected[i].first);
    EXPECT_NEAR(got[i].second, expected[i].second, 1.1e-4) << "interval from " << expected[i].first;
    worst = std::max(worst, std::abs(got[i].second - expected[i].second));
  }
  EXPECT_LE(worst, 1.1e-4);
  std::printf("replay: area searched live %zu intervals closed, offline %zu; largest difference %.2g km2\n", got.size(),
              expected.size(), worst);
}

}  // namespace sea_target_geolocation
