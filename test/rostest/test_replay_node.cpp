// Under rostest: a simulated bag replayed through the geolocation graph gives the same
// results as `seageo process` on the same bag (docs/ros.md): every detection once,
// the same status, positions within 1 mm; and the Tracker the same tracks as
// tracks.csv: every row once, positions within 1 mm, drifts within 0.1 mm/s,
// the same counts. Parameters (private): results_csv, tracks_csv (process output),
// tolerance_m, timeout_s.
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>

#include <signal.h>
#include <ros/network.h>
#include <xmlrpcpp/XmlRpcClient.h>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <std_msgs/String.h>

#include <algorithm>

#include "sea_target_geolocation/TargetGeolocationArray.h"
#include "sea_target_geolocation/TargetTrackArray.h"
#include "sea_target_geolocation/geometry/geolocator.h"
#include "sea_target_geolocation/bag/conversions.h"
#include "sea_target_geolocation/io/stream_csv.h"
#include "sea_target_geolocation/core/status.h"
#include "sea_target_geolocation/core/streams.h"
#include "cot_check.h"

namespace sea_target_geolocation {
namespace {

struct Row {
  std::string status;
  double lat = 0, lon = 0, h = 0, cep95 = 0;
};
using Key = std::pair<std::string, std::int64_t>;  // stamp as written, target id

/// Every field of a CSV line, the empty ones too (a row that is not OK ends in empty fields).
std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> f(1);
  for (const char c : line) {
    if (c == ',') {
      f.emplace_back();
    } else {
      f.back() += c;
    }
  }
  return f;
}

/// Column indices by name, from a CSV header line.
std::map<std::string, std::size_t> columnsOf(const std::string& header) {
  std::map<std::string, std::size_t> columns;
  const std::vector<std::string> names = fields(header);
  for (std::size_t i = 0; i < names.size(); ++i) columns[names[i]] = i;
  return columns;
}

/// The detector's id as results.csv and tracks.csv write it (empty: none, −1 in messages).
std::int64_t detectorId(const std::string& field) { return field.empty() ? -1 : std::stoll(field); }

std::map<Key, Row> readResults(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // stamp,frame,target_id[,track_id],u_px,v_px,status,lat_deg,...,cep95_m
  auto c = columnsOf(line);
  std::map<Key, Row> rows;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = fields(line);
    if (f.size() <= c["cep95_m"]) continue;
    Row r;
    r.status = f[c["status"]];
    if (r.status == "OK") {
      r.lat = std::stod(f[c["lat_deg"]]);
      r.lon = std::stod(f[c["lon_deg"]]);
      r.h = std::stod(f[c["height_m"]]);
      r.cep95 = std::stod(f[c["cep95_m"]]);
    }
    rows[{f[c["stamp"]], detectorId(f[c["target_id"]])}] = r;
  }
  return rows;
}

/// tracks.csv: by (stamp as written, target id), lat, lon, vel east, vel north, speed,
/// course, σ east, σ north, correlation, CEP95, detections, rejected, and the detector's
/// id (−1: none or no such column).
std::map<Key, std::vector<double>> readTracks(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // stamp,target_id[,detector_id],lat_deg,lon_deg,...,cep95_m,detections,rejected
  auto c = columnsOf(line);
  const bool with_detector = c.count("detector_id") != 0;
  std::map<Key, std::vector<double>> rows;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = fields(line);
    std::vector<double> values;
    const std::size_t first = c["lat_deg"];
    for (std::size_t i = first; i < first + 12 && i < f.size(); ++i) values.push_back(std::stod(f[i]));
    values.push_back(with_detector ? static_cast<double>(detectorId(f[c["detector_id"]])) : -2.0);
    rows[{f[c["stamp"]], std::stoll(f[c["target_id"]])}] = values;
  }
  return rows;
}

const char* statusOf(const TargetGeolocation& t) { return statusName(static_cast<Status>(t.status)); }

/// Everything the graph publishes: results by (stamp, id) and the geolocator's
/// diagnostics values.
class LiveResults {
 public:
  explicit LiveResults(ros::NodeHandle& nh) {
    results_ = nh.subscribe<TargetGeolocationArray>("/seageo/geolocations", 1000,
                                                    [this](const TargetGeolocationArray::ConstPtr& msg) {
                                                      std::string stamp;
                                                      appendStamp(stamp, seconds(msg->header.stamp));
                                                      std::lock_guard<std::mutex> lock(mutex);
                                                      for (const auto& t : msg->targets) {
                                                        got[{stamp, t.target_id}].push_back(t);
                                                        ++received;
                                                      }
                                                    });
    coverage_ = nh.subscribe<std_msgs::String>("/seageo/coverage", 10, [this](const std_msgs::String::ConstPtr& msg) {
      std::lock_guard<std::mutex> lock(mutex);
      coverage = msg->data;
    });
    tracks_ = nh.subscribe<TargetTrackArray>("/seageo/tracks", 1000, [this](const TargetTrackArray::ConstPtr& msg) {
      std::string stamp;
      appendStamp(stamp, seconds(msg->header.stamp));
      std::lock_guard<std::mutex> lock(mutex);
      for (const auto& t : msg->tracks) tracks[{stamp, t.target_id}].push_back(t);
    });
    diagnostics_ = nh.subscribe<diagnostic_msgs::DiagnosticArray>(
        "/diagnostics", 100, [this](const diagnostic_msgs::DiagnosticArray::ConstPtr& msg) {
          std::lock_guard<std::mutex> lock(mutex);
          for (const auto& st : msg->status) {
            if (st.name.find("calibration") != std::string::npos) {
              calibration_level = std::max(calibration_level, static_cast<int>(st.level));
              calibration_messages.push_back(st.message);
            }
            if (st.name.find(" cot") != std::string::npos) {
              cot_delay.clear();
              for (const auto& kv : st.values) {
                if (kv.key.find("detection to event") == 0) cot_delay += kv.key + " " + kv.value + "; ";
              }
            }
            if (st.name.size() > 8 && st.name.compare(st.name.size() - 8, 8, " tracker") == 0) {
              for (const auto& kv : st.values) tracker_diagnostics[kv.key] = kv.value;
              if (st.message.find("more false alarms than") != std::string::npos) clutter_warned = true;
            }
            if (st.name.find("line-of-sight filter") != std::string::npos) {
              for (const auto& kv : st.values) filter_diagnostics[kv.key] = kv.value;
            }
            if (st.name.find("geolocator") == std::string::npos) continue;
            for (const auto& kv : st.values) diagnostics[kv.key] = kv.value;
          }
        });
  }
  /// Waits until @p count detections came back (or the timeout), then a little more
  /// for anything published twice and for the next diagnostics.
  void waitFor(std::size_t count, double timeout_s) {
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout_s);
    while (ros::ok() && ros::WallTime::now() < deadline) {
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (received >= count) break;
      }
      ros::WallDuration(0.1).sleep();
    }
    ros::WallDuration(1.5).sleep();
  }
  /// Waits until nothing more has come for @p quiet_s (or the timeout).
  void waitQuiet(double quiet_s, double timeout_s) {
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout_s);
    std::size_t last = 0;
    ros::WallTime since = ros::WallTime::now();
    while (ros::ok() && ros::WallTime::now() < deadline) {
      std::size_t now;
      {
        std::lock_guard<std::mutex> lock(mutex);
        now = received;
      }
      if (now != last) last = now, since = ros::WallTime::now();
      if (now > 0 && (ros::WallTime::now() - since).toSec() > quiet_s) break;
      ros::WallDuration(0.1).sleep();
    }
  }

  std::mutex mutex;
  std::map<Key, std::vector<TargetGeolocation>> got;
  std::size_t received = 0;
  std::map<std::string, std::string> diagnostics;
  std::map<std::string, std::string> tracker_diagnostics;  ///< the Tracker's, latest of each key
  std::map<std::string, std::string> filter_diagnostics;   ///< the line-of-sight filter's, latest of each key
  bool clutter_warned = false;  ///< the Tracker warned that the detections showed more clutter than configured
  int calibration_level = -1;  ///< the highest level of the Tracker's `calibration` diagnostic (−1: none)
  std::vector<std::string> calibration_messages;
  std::map<Key, std::vector<TargetTrack>> tracks;
  std::string cot_delay;  ///< the CotSender's delay figures, from its latest diagnostics
  std::string coverage;   ///< the latest `coverage` document

 private:
  ros::Subscriber results_, tracks_, diagnostics_, coverage_;
};

/// How the live results differ from process's.
struct Comparison {
  std::size_t ok = 0, status_mismatch = 0, missing = 0, twice = 0;
  double worst_m = 0, worst_h_m = 0, worst_cep_m = 0;
};

void compareOne(const Key& key, const Row& row, const TargetGeolocation& t, Comparison& c);

/// Each detection should come @p copies times (once per loop of the bag); every copy
/// is compared.
Comparison compare(const std::map<Key, Row>& expected, const std::map<Key, std::vector<TargetGeolocation>>& got,
                   std::size_t copies = 1) {
  Comparison c;
  for (const auto& [key, row] : expected) {
    auto it = got.find(key);
    if (it == got.end()) {
      ++c.missing;
      continue;
    }
    // (a looped bag may have begun another loop by now: the first copies are compared)
    if (copies == 1 ? it->second.size() != 1 : it->second.size() < copies) ++c.twice;
    for (std::size_t k = 0; k < std::min(copies, it->second.size()); ++k) compareOne(key, row, it->second[k], c);
  }
  return c;
}

void compareOne(const Key& key, const Row& row, const TargetGeolocation& t, Comparison& c) {
  {
    if (row.status != statusOf(t)) {
      if (++c.status_mismatch < 5) ADD_FAILURE() << key.first << " id " << key.second << ": process " << row.status
                                                 << ", live " << statusOf(t) << " (" << t.detail << ")";
      return;
    }
    if (row.status != "OK") return;
    ++c.ok;
    EXPECT_TRUE(std::isfinite(t.lat_deg) && std::isfinite(t.lon_deg) && std::isfinite(t.cep95_m));
    const double north = (t.lat_deg - row.lat) * M_PI / 180.0 * 6.3567e6;
    const double east = (t.lon_deg - row.lon) * M_PI / 180.0 * 6.3781e6 * std::cos(row.lat * M_PI / 180.0);
    c.worst_m = std::max(c.worst_m, std::hypot(north, east));
    c.worst_h_m = std::max(c.worst_h_m, std::abs(t.height_m - row.h));
    c.worst_cep_m = std::max(c.worst_cep_m, std::abs(t.cep95_m - row.cep95));
  }
}

/// The Tracker's rows against tracks.csv; returns the largest position difference (m).
double compareTracks(const std::map<Key, std::vector<double>>& expected, const std::map<Key, std::vector<TargetTrack>>& got,
                     std::size_t copies = 1) {
  EXPECT_EQ(got.size(), expected.size()) << "track rows published vs rows of tracks.csv";
  std::size_t missing = 0, twice = 0, counts = 0, detector_ids = 0;
  double worst_m = 0, worst_vel = 0, worst_cep = 0;
  for (const auto& [key, row] : expected) {
    const auto it = got.find(key);
    if (it == got.end()) {
      if (++missing < 5) ADD_FAILURE() << "no track row for " << key.first << " id " << key.second;
      continue;
    }
    twice += copies == 1 ? it->second.size() != 1 : it->second.size() < copies;
    const TargetTrack& t = it->second[std::min(copies, it->second.size()) - 1];  // (each loop starts again)
    const double north = (t.lat_deg - row[0]) * M_PI / 180.0 * 6.3567e6;
    const double east = (t.lon_deg - row[1]) * M_PI / 180.0 * 6.3781e6 * std::cos(row[0] * M_PI / 180.0);
    worst_m = std::max(worst_m, std::hypot(north, east));
    worst_vel = std::max({worst_vel, std::abs(t.vel_east_mps - row[2]), std::abs(t.vel_north_mps - row[3])});
    worst_cep = std::max(worst_cep, std::abs(t.cep95_m - row[9]));
    counts += t.detections != static_cast<std::uint64_t>(row[10]) || t.rejected != static_cast<std::uint64_t>(row[11]);
    // (−2: tracks.csv has no detector_id column, association by the detector's ids)
    detector_ids += row[12] != -2.0 && t.detector_id != static_cast<std::int64_t>(row[12]);
  }
  EXPECT_EQ(detector_ids, 0u) << "rows whose detector_id differs";
  EXPECT_EQ(missing, 0u);
  EXPECT_EQ(twice, 0u);
  EXPECT_EQ(counts, 0u) << "rows whose detections or rejected counts differ";
  // tracks.csv keeps 1e-9° (0.1 mm), 1e-4 m/s and 0.1 mm: the bounds are above its rounding.
  EXPECT_LT(worst_vel, 1e-4 + 1e-9);
  EXPECT_LT(worst_cep, 1e-3);
  std::printf("replay: %zu track rows; largest difference from tracks.csv: %.3g m, %.3g m/s, %.3g m CEP95\n",
              expected.size(), worst_m, worst_vel, worst_cep);
  return worst_m;
}

/// The whole of a text file (empty when it cannot be read).
std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/// The "not_located" counts ("STATUS: reason" → detections) of report.json's text @p j.
std::map<std::string, std::size_t> notLocated(const std::string& j) {
  std::map<std::string, std::size_t> counts;
  const std::size_t at = j.find("\"not_located\": {");
  if (at == std::string::npos) return counts;
  const std::size_t end = j.find('}', at);
  std::size_t i = j.find('{', at) + 1;
  while (i < end) {
    const std::size_t open = j.find('"', i);
    if (open == std::string::npos || open > end) break;
    const std::size_t close = j.find('"', open + 1);
    const std::size_t colon = j.find(':', close);
    counts[j.substr(open + 1, close - open - 1)] = std::stoul(j.substr(colon + 1));
    i = j.find_first_of(",}", colon);
    ++i;
  }
  return counts;
}

/// The same counts from what the graph published.
std::map<std::string, std::size_t> notLocated(const std::map<Key, std::vector<TargetGeolocation>>& got) {
  std::map<std::string, std::size_t> counts;
  for (const auto& [key, results] : got) {
    const TargetGeolocation& g = results.front();
    if (g.status == TargetGeolocation::OK) continue;
    const std::optional<Status> status = statusFromCode(g.status);
    ++counts[(status ? std::string(statusName(*status)) : "status " + std::to_string(g.status)) + ": " + g.detail];
  }
  return counts;
}

/// Sends SIGKILL to the process of the ROS node @p name (its pid from the node itself).
bool killNode(const std::string& name) {
  XmlRpc::XmlRpcValue request, response, payload;
  request[0] = ros::this_node::getName();
  request[1] = name;
  if (!ros::master::execute("lookupNode", request, response, payload, false)) return false;
  std::string host;
  std::uint32_t port = 0;
  if (!ros::network::splitURI(static_cast<std::string>(payload), host, port)) return false;
  XmlRpc::XmlRpcClient client(host.c_str(), static_cast<int>(port), "/");
  XmlRpc::XmlRpcValue args, result;
  args[0] = ros::this_node::getName();
  if (!client.execute("getPid", args, result) || result.size() < 3) return false;
  const int pid = static_cast<int>(result[2]);
  std::printf("replay: killing %s (pid %d)\n", name.c_str(), pid);
  return pid > 0 && ::kill(pid, SIGKILL) == 0;
}

/// After a job was killed and respawned: whatever was published equals process, and
/// results came again after the restart. With @p loses (the Geolocator itself was
/// killed) the images of its down time are missing, counted by the respawned one.
void checkAfterKill(const std::map<Key, Row>& expected, const LiveResults& live, double tolerance_m, bool loses) {
  // The images the graph did not publish (its down time), and the second after them:
  // a job restarted has the history of a recording that begins there (extrapolation
  // before its first samples, as at the start of a bag), process a longer one.
  double gap_end = -1;
  for (const auto& [key, row] : expected) {
    if (!live.got.count(key)) gap_end = std::max(gap_end, std::stod(key.first));
  }
  Comparison c;
  std::string last_stamp;
  std::size_t seam = 0;
  for (const auto& [key, results] : live.got) {
    const auto row = expected.find(key);
    ASSERT_NE(row, expected.end()) << key.first << " " << key.second << " was not in the bag";
    c.twice += results.size() != 1;
    last_stamp = std::max(last_stamp, key.first);
    const double t = std::stod(key.first);
    if (t > gap_end && t < gap_end + 1.0) {
      ++seam;
      continue;
    }
    for (const TargetGeolocation& r : results) compareOne(key, row->second, r, c);
  }
  const std::string expected_last = expected.rbegin()->first.first;
  EXPECT_EQ(c.status_mismatch, 0u);
  EXPECT_EQ(c.twice, 0u);
  EXPECT_LT(c.worst_m, tolerance_m);
  EXPECT_LT(c.worst_cep_m, tolerance_m);
  EXPECT_GT(std::stod(last_stamp), std::stod(expected_last) - 1.0) << "results came again after the restart";
  if (loses) {
    EXPECT_LT(live.received, expected.size()) << "the Geolocator's down time should lose images";
    EXPECT_GT(live.received, expected.size() / 2);
    auto& d = const_cast<LiveResults&>(live).diagnostics;
    EXPECT_GT(std::stol(d["frame numbers skipped while restarting"]), 0) << "the respawned Geolocator counts its loss";
  } else {
    EXPECT_EQ(live.received, expected.size()) << "a FrameChain restart must lose nothing";
  }
  EXPECT_LT(seam, live.received / 5) << "the seam after the restart is a second";
  std::printf("replay after a kill: %zu of %zu detections (%zu in the second after the down time not compared), "
              "largest difference from seageo process %.3g m\n", live.received, expected.size(), seam, c.worst_m);
}

/// NO_POSE as published live (the statuses are compared one by one elsewhere); with
/// outages (@p min_no_pose > 0) there must be many.
std::size_t countNoPose(const std::map<Key, std::vector<TargetGeolocation>>& got, int min_no_pose) {
  std::size_t no_pose = 0;
  for (const auto& [key, results] : got) no_pose += results.front().status == TargetGeolocation::NO_POSE;
  if (min_no_pose > 0) {
    EXPECT_GE(no_pose, static_cast<std::size_t>(min_no_pose)) << "the outages should leave images without a pose";
  }
  return no_pose;
}

/// Each detection not located has the same reason live as in process's report
/// (@p report_json, its text @p j).
void checkReasons(const std::string& report_json, const std::string& j,
                  const std::map<Key, std::vector<TargetGeolocation>>& got) {
  const auto offline = notLocated(j), published = notLocated(got);
  EXPECT_EQ(published, offline) << "reasons for the detections not located, live vs " << report_json;
  for (const auto& [reason, n] : published) std::printf("replay: %zu x %s\n", n, reason.c_str());
}

/// The Geolocator's diagnostics: its OK count, and one ROS-time jump per loop of the bag;
/// when a status differs from process's, every figure of the Geolocator and the filter.
void checkDiagnostics(LiveResults& live, const Comparison& c, std::size_t loops) {
  auto& diagnostics = live.diagnostics;
  if (c.status_mismatch > 0) {  // (what the jobs said, to tell why a status differs)
    for (const auto& [key, value] : diagnostics) std::printf("replay: geolocator: %s = %s\n", key.c_str(), value.c_str());
    for (const auto& [key, value] : live.filter_diagnostics) {
      std::printf("replay: line-of-sight filter: %s = %s\n", key.c_str(), value.c_str());
    }
  }
  ASSERT_TRUE(diagnostics.count("results OK")) << "no geolocator diagnostics";
  if (loops == 1) {
    EXPECT_EQ(diagnostics["results OK"], std::to_string(c.ok));
  } else {
    EXPECT_GE(std::stoul(diagnostics["results OK"]), c.ok);  // (a third loop may have begun)
  }
  EXPECT_GE(std::stoul(diagnostics["ROS time jumps back (histories reset)"]), loops - 1)
      << "each loop of the bag is one jump back";
  if (loops == 1) {
    EXPECT_EQ(diagnostics["ROS time jumps back (histories reset)"], "0");
  }
}

/// The Tracker's `calibration` diagnostic is published, and where process's report
/// never warned (report.json's text @p j: `calibration_health.warning_s` 0) it never warns live.
void checkCalibrationHealth(const std::string& j, const LiveResults& live) {
  const std::size_t at = j.find("\"calibration_health\": {");
  if (at == std::string::npos) return;  // (tracking off)
  ASSERT_GE(live.calibration_level, 0) << "no calibration diagnostic";
  const std::size_t w = j.find("\"warning_s\": ", at);
  ASSERT_NE(w, std::string::npos);
  const long warnings = std::stol(j.substr(w + 13));
  if (warnings == 0) {
    EXPECT_EQ(live.calibration_level, diagnostic_msgs::DiagnosticStatus::OK)
        << "offline never warned; live said: " << live.calibration_messages.back();
  }
  std::printf("replay: calibration health offline warned %ld s; live, last: %s\n", warnings,
              live.calibration_messages.back().c_str());
}

/// The Tracker assumed more false alarms than configured (and warned) where process did,
/// and only there (docs/tracking.md, "Clutter seen").
void checkClutterSeen(const std::string& j, const LiveResults& live) {
  const std::string key = "\"clutter_raised_images\": ";
  const std::size_t at = j.find(key);
  if (at == std::string::npos) return;  // (tracking off, or by the detector's ids)
  const long offline = std::stol(j.substr(at + key.size()));
  const auto found = live.tracker_diagnostics.find("images that assumed more false alarms than tracking.clutter_per_image");
  ASSERT_NE(found, live.tracker_diagnostics.end()) << "no Tracker diagnostics of the clutter seen";
  const long published = std::stol(found->second);
  EXPECT_EQ(published > 0, offline > 0) << "images with the clutter raised: live " << published << ", offline " << offline;
  EXPECT_EQ(live.clutter_warned, offline > 0);
  std::printf("replay: images with the clutter seen raised, offline %ld, live %ld\n", offline, published);
}

/// What process's report says of the flight, said live too.
void checkAgainstReport(const std::string& report_json, const LiveResults& live) {
  const std::string j = readText(report_json);
  checkReasons(report_json, j, live.got);
  checkCalibrationHealth(j, live);
  checkClutterSeen(j, live);
}

/// The CotSender's datagrams against `convert --cot` (cot_check.h), and its delay figures.
void checkCotSender(ros::NodeHandle& pnh, CotListener& cot, const LiveResults& live) {
  checkCot(cot.events(), pnh.param("cot_offline", std::string()), pnh.param("cot_schema", std::string()),
           pnh.param("work_dir", std::string("/tmp")), 1.0);
  checkCoverage(live.coverage, pnh.param("coverage_offline", std::string()));
  std::printf("replay: CotSender %s\n", live.cot_delay.c_str());
}

TEST(Replay, LiveResultsEqualTheOfflinePipeline) {
  ros::NodeHandle nh, pnh("~");
  std::string path;
  ASSERT_TRUE(pnh.getParam("results_csv", path));
  const double tolerance_m = pnh.param("tolerance_m", 0.001);
  const std::map<Key, Row> expected = readResults(path);
  ASSERT_GT(expected.size(), 100u) << path;

  LiveResults live(nh);
  // The CotSender's datagrams on 127.0.0.1 (unbound: none arrive, and checkCot fails).
  const int cot_port = pnh.param("cot_port", 0);
  const auto cot = cot_port > 0 ? std::make_unique<CotListener>(cot_port) : nullptr;
  const auto loops = static_cast<std::size_t>(pnh.param("loops", 1));
  const std::string kill = pnh.param("kill_node", std::string());
  if (!kill.empty()) {
    // Kill a job (SIGKILL, as a crash) a third of the way through; it is respawned.
    live.waitFor(expected.size() / 3, pnh.param("timeout_s", 90.0));
    ASSERT_TRUE(killNode(kill)) << "could not kill " << kill;
    live.waitQuiet(6.0, pnh.param("timeout_s", 90.0));
  } else {
    live.waitFor(loops * expected.size(), pnh.param("timeout_s", 90.0));
  }
  std::lock_guard<std::mutex> lock(live.mutex);
  if (!kill.empty()) {
    checkAfterKill(expected, live, tolerance_m, pnh.param("kill_loses", true));
    return;
  }
  if (loops == 1) {
    ASSERT_EQ(live.received, expected.size()) << "detections published by the graph vs rows of " << path;
  } else {
    ASSERT_GE(live.received, loops * expected.size()) << "detections published over " << loops << " loops of the bag";
  }
  const Comparison c = compare(expected, live.got, loops);

  checkDiagnostics(live, c, loops);
  EXPECT_EQ(c.missing, 0u);
  EXPECT_EQ(c.twice, 0u);
  EXPECT_EQ(c.status_mismatch, 0u);
  EXPECT_GT(c.ok, expected.size() / 2);
  const std::size_t no_pose = countNoPose(live.got, pnh.param("min_no_pose", 0));
  // Each detection not located, for the same reason live as in process's report.
  std::string report_json;
  if (loops == 1 && pnh.getParam("report_json", report_json) && !report_json.empty()) {
    checkAgainstReport(report_json, live);
  }
  // results.csv keeps 1e-9° (0.1 mm) and 0.1 mm heights: 1 mm is above its rounding.
  EXPECT_LT(c.worst_m, tolerance_m);
  EXPECT_LT(c.worst_h_m, tolerance_m);
  EXPECT_LT(c.worst_cep_m, tolerance_m);
  std::printf("replay: %zu detections, %zu OK, %zu NO_POSE; largest difference from seageo process: %.3g m horizontal, "
              "%.3g m height, %.3g m CEP95\n", expected.size(), c.ok, no_pose, c.worst_m, c.worst_h_m, c.worst_cep_m);
  std::string tracks_csv;
  if (pnh.getParam("tracks_csv", tracks_csv)) {
    const auto tracks = readTracks(tracks_csv);
    ASSERT_GT(tracks.size(), 10u) << tracks_csv;
    EXPECT_LT(compareTracks(tracks, live.tracks, loops), tolerance_m);
  }
  if (cot) checkCotSender(pnh, *cot, live);
}

}  // namespace
}  // namespace sea_target_geolocation

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_replay_node");
  ros::AsyncSpinner spinner(1);
  spinner.start();
  return RUN_ALL_TESTS();
}
