#include "sea_target_geolocation/ros/standard_inputs.h"

#include <algorithm>
#include <cmath>

#include "sea_target_geolocation/geometry/camera.h"
#include "sea_target_geolocation/core/config.h"
#include "sea_target_geolocation/geometry/frame_chain.h"
#include "sea_target_geolocation/bag/conversions.h"
#include "sea_target_geolocation/ros/live_geolocator.h"

namespace sea_target_geolocation {

namespace {
double sign(const ros::NodeHandle& pnh, const std::string& key) {
  double s = 1.0;
  pnh.param(key, s, s);
  if (s != 1.0 && s != -1.0) throw ConfigError("parameter " + key + " must be 1 or -1, not " + std::to_string(s));
  return s;
}
}  // namespace

void checkStandardInputs(const ros::NodeHandle& pnh, const Config& config) {
  if (config.ins_height_reference != HeightReference::Ellipsoid) {
    throw ConfigError("NavSatFix altitudes are above the WGS-84 ellipsoid: the configuration must say "
                      "ins.height_reference: ellipsoid for the standard inputs");
  }
  for (const char* key : {"pan_sign", "tilt_sign", "roll_sign"}) sign(pnh, key);
  bool gimbal = true;
  double focal_mm = 0.0;
  pnh.param("gimbal", gimbal, gimbal);
  pnh.param("focal_mm", focal_mm, focal_mm);
  if (gimbal && !(focal_mm > 0.0 && focal_mm <= 10000.0)) {
    throw ConfigError("parameter focal_mm (the lens focal length for joint_states) must be in (0, 10000] mm, not " +
                      std::to_string(focal_mm));
  }
  if (gimbal) {
    if (const char* why = CameraModel(config.camera).focalProblem(focal_mm)) {
      throw ConfigError("parameter focal_mm " + std::to_string(focal_mm) + ": " + why);
    }
  }
}

StandardInputs::StandardInputs(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name)
    : name_(name),
      updater_(nh, pnh),
      fix_in_("fix", 1.0),
      imu_in_("imu", 1.0),
      joints_in_("joint_states", 1.0),
      ins_out_("ins", 1.0),
      pod_out_("pod", 1.0) {
  const Config config = loadNodeConfig(pnh, name);
  checkStandardInputs(pnh, config);
  matching_ = config.time_matching;
  attitudes_ = OrientationMatcher(0.0, matching_);
  pnh.param("gimbal", gimbal_, gimbal_);
  pnh.param("pan_joint", pan_joint_, pan_joint_);
  pnh.param("tilt_joint", tilt_joint_, tilt_joint_);
  pnh.param("roll_joint", roll_joint_, roll_joint_);  // a three-axis gimbal's; empty: none
  pan_sign_ = sign(pnh, "pan_sign");
  tilt_sign_ = sign(pnh, "tilt_sign");
  roll_sign_ = sign(pnh, "roll_sign");
  pnh.param("focal_mm", focal_mm_, focal_mm_);
  pnh.param("wait_s", wait_s_, wait_s_);
  double stale_s = 1.0;
  pnh.param("stale_s", stale_s, stale_s);
  for (StreamMonitor* m : {&fix_in_, &imu_in_, &joints_in_, &ins_out_, &pod_out_}) m->setStaleAfter(stale_s);
  ins_pub_ = nh.advertise<InsSolution>("ins", 1000);
  fix_sub_ = nh.subscribe("fix", 1000, &StandardInputs::onFix, this);
  imu_sub_ = nh.subscribe("imu", 1000, &StandardInputs::onImu, this);
  if (gimbal_) {
    pod_pub_ = nh.advertise<PodState>("pod", 1000);
    joints_sub_ = nh.subscribe("joint_states", 1000, &StandardInputs::onJoints, this);
  }
  timer_ = nh.createWallTimer(ros::WallDuration(0.02), &StandardInputs::onTimer, this);
  updater_.setHardwareID("sea_target_geolocation");
  updater_.add(name_ + " standard inputs", this, &StandardInputs::diagnose);
  diagnostics_timer_ = diagnosticsTimer(nh, updater_);
  ROS_INFO_NAMED(name_, "%s: NavSatFix + Imu → ins%s", name_.c_str(),
                 gimbal_ ? (", JointState (" + pan_joint_ + ", " + tilt_joint_ + ") → pod").c_str() : "");
}

void StandardInputs::restartIfTimeWentBack(double t, Input input) {
  if (!clock_.jumpedBack(t, static_cast<std::size_t>(input))) return;
  // A looped bag: orientations of the old time would be slerped into fixes of the new.
  no_attitude_ += waiting_.size();
  waiting_.clear();
  attitudes_ = OrientationMatcher(0.0, matching_);
  newest_fix_ = -INFINITY;
}

void StandardInputs::onImu(const sensor_msgs::Imu::ConstPtr& msg) {
  imu_in_.tick();
  restartIfTimeWentBack(msg->header.stamp.toSec(), Input::Imu);
  const auto& o = msg->orientation;
  const Eigen::Quaterniond q(o.w, o.x, o.y, o.z);
  // covariance[0] = -1 says "no orientation" (sensor_msgs/Imu).
  if (msg->orientation_covariance[0] == -1.0 || !std::isfinite(q.norm()) || std::abs(q.norm() - 1.0) > 1e-3) {
    ++imu_refused_;
    last_problem_ = "Imu without a unit orientation quaternion";
    return;
  }
  const double t = msg->header.stamp.toSec();
  attitudes_.add({t, q.normalized()});
  if (attitudes_.size() > 2) attitudes_.forgetBefore(attitudes_.newest() - keep_s_);
  release(false);
}

void StandardInputs::onFix(const sensor_msgs::NavSatFix::ConstPtr& msg) {
  fix_in_.tick();
  restartIfTimeWentBack(msg->header.stamp.toSec(), Input::Fix);
  if (msg->status.status < sensor_msgs::NavSatStatus::STATUS_FIX) {
    ++no_fix_;
    last_problem_ = "NavSatFix without a fix (status NO_FIX)";
    return;
  }
  waiting_.push_back({msg, ros::WallTime::now()});
  newest_fix_ = std::max(newest_fix_, msg->header.stamp.toSec());
  release(false);
}

void StandardInputs::onTimer(const ros::WallTimerEvent&) {
  release(true);
}

void StandardInputs::release(bool timed_out) {
  const ros::WallTime now = ros::WallTime::now();
  while (!waiting_.empty()) {
    const sensor_msgs::NavSatFix& fix = *waiting_.front().fix;
    const double t = fix.header.stamp.toSec();
    // The orientation at the fix by the time-matching rule of the whole package (slerp
    // within max_gap_s); the fixes are the evidence that a silent Imu is in an outage.
    const Matched<Eigen::Quaterniond> q = attitudes_.at(t, Horizon{false, newest_fix_});
    if (!q.final) {  // the Imu message after the fix has not come yet
      if (!(timed_out && (now - waiting_.front().arrived).toSec() >= wait_s_)) return;
      ++no_attitude_;
      last_problem_ = "no Imu message after the fix within wait_s";
      waiting_.pop_front();
      continue;
    }
    if (!q.ok) {
      ++no_attitude_;
      last_problem_ = std::string("no Imu orientation at the fix: ") + q.why;
      waiting_.pop_front();
      continue;
    }
    const HeadingPitchRoll a = insAttitudeFromEnuOrientation(q.value);
    auto ins = boost::make_shared<InsSolution>();
    ins->header.stamp = fix.header.stamp;
    ins->header.frame_id = frames::kBaseLink;
    ins->lat_deg = fix.latitude;
    ins->lon_deg = fix.longitude;
    ins->height_m = fix.altitude;
    ins->heading_deg = rad2deg(a.heading_rad);
    ins->pitch_deg = rad2deg(a.pitch_rad);
    ins->roll_deg = rad2deg(a.roll_rad);
    ins_pub_.publish(ins);
    ins_out_.tick();
    waiting_.pop_front();
  }
}

void StandardInputs::onJoints(const sensor_msgs::JointState::ConstPtr& msg) {
  joints_in_.tick();
  restartIfTimeWentBack(msg->header.stamp.toSec(), Input::Joints);
  double pan = NAN, tilt = NAN, roll = roll_joint_.empty() ? 0.0 : NAN;
  for (std::size_t i = 0; i < msg->name.size() && i < msg->position.size(); ++i) {
    if (msg->name[i] == pan_joint_) pan = msg->position[i];
    if (msg->name[i] == tilt_joint_) tilt = msg->position[i];
    if (!roll_joint_.empty() && msg->name[i] == roll_joint_) roll = msg->position[i];
  }
  if (!std::isfinite(roll)) {
    ++joints_refused_;
    last_problem_ = "JointState without a finite position of the roll joint " + roll_joint_;
    return;
  }
  if (!std::isfinite(pan) || !std::isfinite(tilt)) {
    ++joints_refused_;
    last_problem_ = "JointState without finite positions of " + pan_joint_ + " and " + tilt_joint_;
    return;
  }
  auto pod = boost::make_shared<PodState>();
  pod->header.stamp = msg->header.stamp;
  pod->header.frame_id = frames::kPodBase;
  pod->pan_deg = rad2deg(pan_sign_ * pan);
  pod->tilt_deg = rad2deg(tilt_sign_ * tilt);
  pod->roll_deg = rad2deg(roll_sign_ * roll);
  pod->focal_mm = focal_mm_;
  pod_pub_.publish(pod);
  pod_out_.tick();
}

void StandardInputs::diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) {
  status.summary(diagnostic_msgs::DiagnosticStatus::OK, "converting");
  fix_in_.report(status);
  imu_in_.report(status);
  ins_out_.report(status);
  if (gimbal_) {
    joints_in_.report(status);
    pod_out_.report(status);
  }
  status.add("fixes without a fix status", no_fix_);
  status.add("fixes without an Imu attitude around them", no_attitude_);
  status.add("Imu messages refused", imu_refused_);
  status.add("JointState messages refused", joints_refused_);
  status.add("fixes waiting for the next Imu message", waiting_.size());
  status.add("ROS time jumps back (histories reset)", clock_.jumps());
  if (!last_problem_.empty()) status.add("last problem", last_problem_);
  if (no_attitude_ + imu_refused_ + joints_refused_ > 0) {
    raise(status, diagnostic_msgs::DiagnosticStatus::WARN, "messages not converted (see the counts)");
  }
}

}  // namespace sea_target_geolocation
