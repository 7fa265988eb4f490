#include "sea_target_geolocation/ros/klv_bridge.h"

#include <cmath>

#include <boost/make_shared.hpp>
#include <sensor_msgs/image_encodings.h>

#include "sea_target_geolocation/bag/conversions.h"
#include "sea_target_geolocation/core/validation.h"
#include "sea_target_geolocation/geometry/frame_chain.h"
#include "sea_target_geolocation/io/geoid_files.h"
#include "sea_target_geolocation/io/klv_streams.h"
#include "sea_target_geolocation/ros/live_geolocator.h"

namespace sea_target_geolocation {

std::string klvUrlWithTimeout(const std::string& url, double timeout_s) {
  if (url.rfind("udp://", 0) != 0 || url.find("timeout=") != std::string::npos) return url;
  const auto us = static_cast<long long>(std::llround(timeout_s * 1e6));
  return url + (url.find('?') == std::string::npos ? "?" : "&") + "timeout=" + std::to_string(us);
}

KlvBridge::KlvBridge(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name)
    : name_(name), config_(loadNodeConfig(pnh, name)), updater_(nh, pnh) {
  applyKlvConventions(config_);
  geoid_ = makeGeoidModel(config_.ins_geoid);
  if (!pnh.getParam("url", url_) || url_.empty()) throw ConfigError(name + ": the parameter url is required");
  pnh.param("timeout_s", timeout_s_, timeout_s_);
  pnh.param("retry_s", retry_s_, retry_s_);
  pnh.param("video", video_, video_);
  ins_pub_ = nh.advertise<InsSolution>("ins", 1000);
  pod_pub_ = nh.advertise<PodState>("pod", 1000);
  if (video_) image_pub_ = image_transport::ImageTransport(nh).advertise("image", 30);
  updater_.setHardwareID("sea_target_geolocation");
  updater_.add(name_ + " klv", this, &KlvBridge::diagnose);
  diagnostics_timer_ = diagnosticsTimer(nh, updater_);
  ROS_INFO_NAMED(name_, "%s: MISB ST 0601 from %s → ins, pod%s", name_.c_str(), url_.c_str(), video_ ? ", image" : "");
  thread_ = std::thread([this] { run(); });
}

KlvBridge::~KlvBridge() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();  // (a read returns within timeout_s)
}

void KlvBridge::run() {
  const std::string url = klvUrlWithTimeout(url_, timeout_s_);
  while (!stop_ && ros::ok()) {
    ++openings_;
    try {
      readOnce(url);
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(mutex_);
      last_problem_ = e.what();
    }
    // The stream ended or fell silent: open it again (an encoder that restarted).
    for (double waited = 0.0; waited < retry_s_ && !stop_; waited += 0.05) ros::WallDuration(0.05).sleep();
  }
}

void KlvBridge::readOnce(const std::string& url) {
  klv::TransportStreamReader reader(url, video_);
  std::vector<klv::ReadPacket> packets;
  std::uint64_t missing = 0, corrupt = 0, bad = 0;
  klv::VideoStats video;  // (this opening's counts so far)
  while (!stop_ && reader.next(packets)) {
    for (const klv::ReadPacket& p : packets) publish(p);
    for (klv::VideoFrame& f : reader.frames()) publish(f);
    reader.frames().clear();
    countVideo(reader.videoStats(), video);
    // (this opening's counts, added as they grow)
    missing_ += reader.missing() - missing;
    corrupt_ += reader.corrupt() - corrupt;
    bad_checksum_ += reader.stats().bad_checksum + reader.stats().malformed - bad;
    missing = reader.missing();
    corrupt = reader.corrupt();
    bad = reader.stats().bad_checksum + reader.stats().malformed;
  }
  for (klv::VideoFrame& f : reader.frames()) publish(f);  // (the decoder's last)
  countVideo(reader.videoStats(), video);
}

void KlvBridge::countVideo(const klv::VideoStats& now, klv::VideoStats& before) {
  frames_damaged_ += now.damaged - before.damaged;
  frames_unstamped_ += now.unstamped - before.unstamped;
  video_refused_ += now.refused - before.refused;
  if (now.problem != before.problem) {
    std::lock_guard<std::mutex> lock(mutex_);
    video_problem_ = now.problem;
  }
  before = now;
}

void KlvBridge::publish(klv::VideoFrame& frame) {
  // A KLV clock that places the picture outside ROS time (tag 2 absent or out of range in
  // the packets around it): the picture has no time to be matched by.
  if (!(frame.stamp > 0.0 && frame.stamp < 4294967295.0)) {
    ++frames_unstamped_;
    return;
  }
  // (built in place and handed over whole: nodelets in the same manager take the pointer)
  boost::shared_ptr<sensor_msgs::Image> image = boost::make_shared<sensor_msgs::Image>();
  image->header.stamp = ros::Time(frame.stamp);
  image->header.frame_id = frames::kPodCameraOptical;
  image->width = static_cast<std::uint32_t>(frame.width);
  image->height = static_cast<std::uint32_t>(frame.height);
  image->encoding = sensor_msgs::image_encodings::BGR8;
  image->step = 3 * image->width;
  image->data = std::move(frame.bgr);
  image_pub_.publish(image);
  ++frames_;
}

void KlvBridge::publish(const klv::ReadPacket& read) {
  ++packets_;
  last_packet_wall_s_ = ros::WallTime::now().toSec();
  if (!read.packet.time_us) {
    ++ins_refused_;
    ++pod_refused_;
    std::lock_guard<std::mutex> lock(mutex_);
    last_problem_ = "no precision time stamp (tag 2)";
    return;
  }
  const double stamp = static_cast<double>(*read.packet.time_us) * 1e-6;
  const KlvSamples s = klvSamples(read.packet, stamp, config_.camera, *geoid_);
  const char* ins_problem = s.ins ? sampleProblem(*s.ins) : s.ins_missing;
  const char* pod_problem = s.pod ? sampleProblem(*s.pod) : s.pod_missing;
  if (!ins_problem) {
    ins_pub_.publish(insMessage(*s.ins));
    ++ins_;
  } else {
    ++ins_refused_;
  }
  if (!pod_problem) {
    pod_pub_.publish(podMessage(*s.pod));
    ++pod_;
  } else {
    ++pod_refused_;
  }
  if (ins_problem || pod_problem) {
    std::lock_guard<std::mutex> lock(mutex_);
    last_problem_ = ins_problem ? ins_problem : pod_problem;
  }
}

void KlvBridge::diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) {
  status.summary(diagnostic_msgs::DiagnosticStatus::OK, "reading " + url_);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!last_problem_.empty()) status.add("last problem", last_problem_);
  }
  const double last = last_packet_wall_s_.load();
  if (last == 0.0) {
    raise(status, diagnostic_msgs::DiagnosticStatus::WARN, "no ST 0601 packet yet");
  } else if (ros::WallTime::now().toSec() - last > timeout_s_) {
    raise(status, diagnostic_msgs::DiagnosticStatus::WARN, "silent for more than timeout_s: reopening");
  }
  status.add("ST 0601 packets", packets_.load());
  status.add("ins published", ins_.load());
  status.add("pod published", pod_.load());
  status.add("ins refused", ins_refused_.load());
  status.add("pod refused", pod_refused_.load());
  status.add("packets missing (time stamps)", missing_.load());
  status.add("PES packets corrupt", corrupt_.load());
  status.add("sets failing their checksum", bad_checksum_.load());
  status.add("openings (the stream ended or fell silent: opened again)", openings_.load());
  if (!video_) return;
  status.add("video frames published", frames_.load());
  status.add("video frames damaged (data lost, concealed)", frames_damaged_.load());
  status.add("video frames without a KLV time (dropped)", frames_unstamped_.load());
  status.add("video packets refused by the decoder", video_refused_.load());
  std::lock_guard<std::mutex> lock(mutex_);
  if (!video_problem_.empty()) {
    raise(status, diagnostic_msgs::DiagnosticStatus::WARN, "no video: " + video_problem_);
  } else if (frames_.load() == 0 && packets_.load() > 0) {
    raise(status, diagnostic_msgs::DiagnosticStatus::WARN, "no video frame yet");
  }
}

}  // namespace sea_target_geolocation
