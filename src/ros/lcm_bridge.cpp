#include "sea_target_geolocation/ros/lcm_bridge.h"

#include "sea_target_geolocation/DetectionArray.h"
#include "sea_target_geolocation/InsSolution.h"
#include "sea_target_geolocation/PodState.h"
#include "sea_target_geolocation/io/lcm_codec.h"
#include "sea_target_geolocation/bag/conversions.h"

namespace sea_target_geolocation {

LcmBridge::LcmBridge(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name)
    : name_(name), updater_(nh, pnh), ins_out_("ins", 1.0), pod_out_("pod", 1.0), images_out_("detections", 1.0) {
  std::string url;
  LcmChannels channels;
  pnh.param<std::string>("lcm_url", url, "");
  pnh.param("ins_channel", channels.ins, channels.ins);
  pnh.param("pod_channel", channels.pod, channels.pod);
  pnh.param("detections_channel", channels.detections, channels.detections);
  double stale_s = 1.0;
  pnh.param("stale_s", stale_s, stale_s);
  for (StreamMonitor* m : {&ins_out_, &pod_out_, &images_out_}) m->setStaleAfter(stale_s);

  ins_pub_ = nh.advertise<InsSolution>("ins", 1000);
  pod_pub_ = nh.advertise<PodState>("pod", 1000);
  detections_pub_ = nh.advertise<DetectionArray>("detections", 1000);

  // Called from the LCM thread; ros::Publisher::publish is thread-safe.
  LcmReceiver::Handlers handlers;
  handlers.ins = [this](const InsSample& s) {
    ins_pub_.publish(boost::make_shared<InsSolution>(insMessage(s)));
    ins_out_.tick();
  };
  handlers.pod = [this](const PodSample& s) {
    pod_pub_.publish(boost::make_shared<PodState>(podMessage(s)));
    pod_out_.tick();
  };
  handlers.detections = [this](DetectionImage&& image) {
    auto msg = detectionArrayMessage(image.stamp, image.frame, image.detections.data(), image.detections.size());
    if (!rosTimeFromSeconds(image.stamp)) {  // sent with stamp 0: the geolocator reports it
      std::lock_guard<std::mutex> lock(mutex_);
      ++invalid_stamps_;
    }
    last_detections_ = msg.get();
    detections_pub_.publish(msg);
    images_out_.tick();
  };
  handlers.rejected = [this](const std::string& channel, const std::string& why) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      last_rejection_ = channel + ": " + why;
    }
    ROS_WARN_THROTTLE_NAMED(5, name_, "%s: LCM message on %s rejected: %s", name_.c_str(), channel.c_str(),
                            why.c_str());
  };
  receiver_ = std::make_unique<LcmReceiver>(url, channels, std::move(handlers));

  updater_.setHardwareID("sea_target_geolocation");
  updater_.add(name_ + " LCM bridge", this, &LcmBridge::diagnose);
  timer_ = diagnosticsTimer(nh, updater_);
  receiver_->start();
  ROS_INFO_NAMED(name_, "%s: LCM '%s', channels %s %s %s", name_.c_str(), url.empty() ? "(default)" : url.c_str(),
                 channels.ins.c_str(), channels.pod.c_str(), channels.detections.c_str());
}

LcmBridge::~LcmBridge() {
  if (receiver_) receiver_->stop();  // no handler runs after this
}

void LcmBridge::diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) {
  status.summary(diagnostic_msgs::DiagnosticStatus::OK, "bridging");
  ins_out_.report(status);
  pod_out_.report(status);
  images_out_.report(status);
  const LcmCounts c = receiver_->counts();
  status.add("detections", c.detections);
  status.add("INS rejected", c.rejected_ins);
  status.add("pod rejected", c.rejected_pod);
  status.add("detections messages rejected", c.rejected_images);
  status.add("LCM handle errors", c.handle_errors);
  std::string last;
  std::uint64_t invalid_stamps;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    last = last_rejection_;
    invalid_stamps = invalid_stamps_;
  }
  status.add("detections with an invalid stamp", invalid_stamps);
  if (!last.empty()) status.add("last rejection", last);
  // WARN while rejections keep coming; the counts stay in the values.
  const std::uint64_t rejected = c.rejected_ins + c.rejected_pod + c.rejected_images;
  if (rejected > rejections_reported_) {
    raise(status, diagnostic_msgs::DiagnosticStatus::WARN,
          std::to_string(rejected - rejections_reported_) + " messages rejected (last: " + last + ")");
  }
  rejections_reported_ = rejected;
}

}  // namespace sea_target_geolocation
