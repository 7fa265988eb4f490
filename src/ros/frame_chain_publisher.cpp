#include "sea_target_geolocation/ros/frame_chain_publisher.h"

#include <cmath>
#include <vector>

#include "sea_target_geolocation/bag/conversions.h"
#include "sea_target_geolocation/geometry/surface.h"
#include "sea_target_geolocation/core/validation.h"
#include "sea_target_geolocation/io/config_yaml.h"
#include "sea_target_geolocation/io/geoid_files.h"

namespace sea_target_geolocation {

FrameChainPublisher::FrameChainPublisher(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name)
    : name_(name), memory_(pnh), updater_(nh, pnh) {
  std::vector<std::string> files;
  pnh.getParam("config_files", files);
  config_ = loadConfig(files);
  clock_ = LiveClock(clock_tolerance::detections(config_.tracking.reorder_s));
  ins_heights_ = std::make_unique<InsHeightModel>(config_, loadGeoidGrids(config_).ins);
  double lat = 0, lon = 0, h = 0;
  if (pnh.getParam("datum_lat_deg", lat) && pnh.getParam("datum_lon_deg", lon)) {
    pnh.param("datum_height_m", h, 0.0);
    datum_ = GeodeticPoint{lat, lon, h};
    datum_source_ = "configured";
  } else if (const auto kept = memory_.recall(kDatumKey); kept && kept->size() == 3) {
    // Restarted inside the same graph: map stays where the first fix put it.
    datum_ = GeodeticPoint{(*kept)[0], (*kept)[1], (*kept)[2]};
    datum_source_ = "this graph's first fix, kept across a restart (" + memory_.describe() + ")";
  }
  ROS_INFO_NAMED(name_, "%s: %zu configuration file(s), installation %.4f/%.4f/%.4f deg", name_.c_str(), files.size(),
                 config_.install.heading_deg, config_.install.pitch_deg, config_.install.roll_deg);
  if (datum_) {
    ROS_INFO_NAMED(name_, "%s: datum (map) %.7f %.7f %.2f, %s", name_.c_str(), datum_->lat_deg, datum_->lon_deg,
                   datum_->height_m, datum_source_.c_str());
  } else {
    ROS_INFO_NAMED(name_, "%s: datum (map) at the first INS fix, then kept in %s while %s lasts", name_.c_str(),
                   memory_.parameterName(kDatumKey).c_str(), memory_.describe().c_str());
  }
  double stale_s = 1.0;
  pnh.param("stale_s", stale_s, stale_s);
  ins_in_.setStaleAfter(stale_s);
  pod_in_.setStaleAfter(stale_s);
  ins_sub_ = nh.subscribe("ins", 1000, &FrameChainPublisher::onIns, this);
  pod_sub_ = nh.subscribe("pod", 1000, &FrameChainPublisher::onPod, this);
  updater_.setHardwareID("sea_target_geolocation");
  updater_.add(name_ + " frame chain", this, &FrameChainPublisher::diagnose);
  timer_ = diagnosticsTimer(nh, updater_);
}

void FrameChainPublisher::onPod(const PodState::ConstPtr& msg) {
  pod_in_.tick();
  clock_.jumpedBack(seconds(msg->header.stamp), static_cast<std::size_t>(Input::Pod));  // (TF's listeners clear their buffers on a jump: counted here)
  const PodAngles pod{msg->pan_deg, msg->tilt_deg, msg->focal_mm, msg->roll_deg};
  if (const char* why = invalidPod(pod)) return reject("pod state", why);
  const auto on_image_clock = rosTimeFromSeconds(seconds(msg->header.stamp) + config_.time_matching.pod_offset_s);
  if (!on_image_clock) return reject("pod state", "stamp not representable as a ROS time");
  const ros::Time stamp = *on_image_clock;
  last_pod_ = pod;
  // The gimbal transforms need no INS: published at the pod's own stamp, on the
  // image clock (stamp + pod offset).
  Eigen::Isometry3d pan, tilt;
  gimbalTransforms(config_, pod, pan, tilt);
  broadcaster_.sendTransform({transformMessage(pan, frames::kPodBase, frames::kPodPan, stamp),
                              transformMessage(tilt, frames::kPodPan, frames::kPodCamera, stamp)});
}

void FrameChainPublisher::onIns(const InsSolution::ConstPtr& msg) {
  ins_in_.tick();
  clock_.jumpedBack(seconds(msg->header.stamp), static_cast<std::size_t>(Input::Ins));
  InsPose ins{msg->lat_deg, msg->lon_deg, msg->height_m, msg->heading_deg, msg->pitch_deg, msg->roll_deg};
  if (const char* why = invalidIns(ins)) return reject("INS solution", why);
  ins.height_m = ins_heights_->ellipsoidal(ins.lat_deg, ins.lon_deg, ins.height_m);
  const auto on_image_clock = rosTimeFromSeconds(seconds(msg->header.stamp) + config_.time_matching.ins_offset_s);
  if (!on_image_clock) return reject("INS solution", "stamp not representable as a ROS time");
  const ros::Time stamp = *on_image_clock;
  try {
    if (!datum_) {
      datum_ = GeodeticPoint{ins.lat_deg, ins.lon_deg, 0.0};
      datum_source_ = "this graph's first fix (" + memory_.describe() + ")";
      memory_.keep(kDatumKey, {datum_->lat_deg, datum_->lon_deg, datum_->height_m});
      ROS_INFO_NAMED(name_, "%s: datum (map) at the first INS fix %.7f %.7f, kept in %s", name_.c_str(), datum_->lat_deg,
                     datum_->lon_deg, memory_.parameterName(kDatumKey).c_str());
    }
    const FrameChain chain = frameChain(config_, *datum_, ins, last_pod_.value_or(PodAngles{0, 0, 50}));
    if (!static_sent_) {
      static_broadcaster_.sendTransform(staticTransforms(chain));
      static_sent_ = true;
    }
    broadcaster_.sendTransform(movingTransforms(chain, stamp)[0]);  // map→base_link, image clock
  } catch (const std::invalid_argument& e) {
    reject("INS solution", e.what());
  }
}

void FrameChainPublisher::reject(const char* what, const char* why) {
  ++rejected_;
  ROS_WARN_THROTTLE_NAMED(5, name_, "%s: %s rejected: %s", name_.c_str(), what, why);
}

}  // namespace sea_target_geolocation

namespace sea_target_geolocation {

void FrameChainPublisher::diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) {
  status.summary(diagnostic_msgs::DiagnosticStatus::OK, "publishing TF");
  ins_in_.report(status);
  pod_in_.report(status);
  status.add("messages rejected", rejected_);
  status.add("ROS time jumps back", clock_.jumps());
  status.add("datum", datum_ ? std::to_string(datum_->lat_deg) + " " + std::to_string(datum_->lon_deg) + " " +
                                   std::to_string(datum_->height_m)
                             : std::string("waiting for the first INS fix"));
  status.add("datum from", datum_ ? datum_source_ : std::string("-"));
  status.add("graph", memory_.describe());
  if (rejected_ > rejected_reported_) {
    raise(status, diagnostic_msgs::DiagnosticStatus::WARN,
          std::to_string(rejected_ - rejected_reported_) + " INS/pod messages rejected");
  }
  rejected_reported_ = rejected_;
}

}  // namespace sea_target_geolocation
