#include "sea_target_geolocation/ros/live_geolocator.h"

#include "sea_target_geolocation/io/klv_streams.h"

#include <sensor_msgs/NavSatFix.h>
#include <tf2_eigen/tf2_eigen.h>

#include <algorithm>
#include <cmath>

#include "sea_target_geolocation/geometry/map_shapes.h"
#include "sea_target_geolocation/bag/conversions.h"
#include "sea_target_geolocation/ros/frame_chain.h"
#include "sea_target_geolocation/ros/markers.h"
#include "sea_target_geolocation/core/numbers.h"
#include "sea_target_geolocation/geometry/surface.h"
#include "sea_target_geolocation/io/config_yaml.h"
#include "sea_target_geolocation/io/geoid_files.h"

namespace sea_target_geolocation {

Config loadNodeConfig(const ros::NodeHandle& pnh, const std::string& name) {
  std::vector<std::string> files;
  pnh.getParam("config_files", files);
  Config config = loadConfig(files);
  // Fed by a KlvBridge (geolocation.launch's klv_url): MISB ST 0601's conventions, for
  // every job of the graph alike — found up the namespace (the launch sets it once).
  std::string key;
  bool klv = false;
  if (pnh.searchParam("klv_conventions", key)) pnh.getParam(key, klv);
  if (klv) applyKlvConventions(config);
  ROS_INFO_NAMED(name, "%s: configuration from %zu file(s)%s%s", name.c_str(), files.size(),
                 files.empty() ? " (the reference hardware's defaults)" : "", klv ? ", MISB ST 0601's conventions" : "");
  return config;
}

LiveGeolocator::LiveGeolocator(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name)
    : name_(name),
      config_(loadNodeConfig(pnh, name)),
      locator_(config_, loadGeoidGrids(config_)),
      clock_(clock_tolerance::detections(config_.tracking.reorder_s)),
      listener_(tf_),
      timeline_(config_, PoseTimeline::LineOfSight::None),
      nh_(nh),
      memory_(pnh),
      fixes_(nh, pnh, "targets"),
      markers_(nh, pnh, locator_, tf_),
      updater_(nh, pnh),
      detections_in_("detections", 1.0),
      ins_in_("ins", 1.0),
      pod_in_("pod", 1.0),
      los_in_("line_of_sight", 1.0),
      results_out_("geolocations", 1.0) {
  pnh.param("use_filter", use_filter_, config_.filter.enabled);
  // With the filter, the line of sight is the AttitudeFilter's (line_of_sight topic).
  timeline_ = PoseTimeline(config_, use_filter_ ? PoseTimeline::LineOfSight::Received : PoseTimeline::LineOfSight::None);
  pnh.param("wait_s", wait_s_, 0.5);
  pnh.param("every_frame", every_frame_, true);
  pnh.param("pixel_id", pixel_id_, pixel_id_);
  if (const auto kept = memory_.recall(kLastFrameKey); kept && kept->size() == 1) {
    // Restarted inside the same graph: the images published meanwhile are counted.
    frames_.resumeAfter(static_cast<std::int64_t>((*kept)[0]));
    resumed_ = true;
  }
  double stale_s = 1.0;
  pnh.param("stale_s", stale_s, stale_s);
  for (StreamMonitor* m : {&detections_in_, &ins_in_, &pod_in_, &los_in_, &results_out_}) m->setStaleAfter(stale_s);

  // Large queues: a replay at full speed must not drop what a live feed never would.
  results_pub_ = nh.advertise<TargetGeolocationArray>("geolocations", 100);
  detections_sub_ = nh.subscribe("detections", 1000, &LiveGeolocator::onDetections, this);
  pixel_pub_ = nh.advertise<TargetGeolocationArray>("pixel_geolocations", 10);
  pixel_sub_ = nh.subscribe("clicked_pixel", 10, &LiveGeolocator::onPixel, this);
  locate_srv_ = nh.advertiseService("locate_pixel", &LiveGeolocator::onLocatePixel, this);
  bool camera_info = false;
  pnh.param("camera_info", camera_info, camera_info);
  if (camera_info) camera_info_sub_ = nh.subscribe("camera_info", 10, &LiveGeolocator::onCameraInfo, this);
  ins_sub_ = nh.subscribe("ins", 1000, &LiveGeolocator::onIns, this);
  pod_sub_ = nh.subscribe("pod", 1000, &LiveGeolocator::onPod, this);
  if (use_filter_) los_sub_ = nh.subscribe("line_of_sight", 1000, &LiveGeolocator::onLineOfSight, this);
  timer_ = nh.createWallTimer(ros::WallDuration(0.02), &LiveGeolocator::onTimer, this);
  double marker_scale = 1.0;
  pnh.param("marker_scale", marker_scale, marker_scale);
  coverage_ = std::make_unique<LiveCoverage>(nh, locator_, tf_, marker_scale);

  // The geoid grid loads on first use: here, not on the first detection (≈0.5 s).
  const ros::WallTime warm = ros::WallTime::now();
  locator_.surface().undulation(0.0, 0.0);
  ROS_DEBUG_NAMED(name_, "%s: surface model ready in %.3f s", name_.c_str(), (ros::WallTime::now() - warm).toSec());

  // Last: its service may be called at once, and answers from the timeline.
  pointing_.emplace(
      nh, name, tf_, [this](double t, double lat, double lon, std::optional<double> h) { return pointFor(t, lat, lon, h); },
      [this]() { return newest_ins_ ? std::optional<double>(newest_ins_->stamp) : std::nullopt; });
  updater_.setHardwareID("sea_target_geolocation");
  updater_.add(name_ + " geolocator", this, &LiveGeolocator::diagnose);
  diagnostics_timer_ = diagnosticsTimer(nh, updater_);
  ROS_INFO_NAMED(name_, "%s: attitude from %s, waits up to %.2f s for the streams", name_.c_str(),
                 use_filter_ ? "the line-of-sight filter" : "the INS, installation and gimbal (as seageo process)",
                 wait_s_);
}

void LiveGeolocator::restartIfTimeWentBack(const ros::Time& stamp, Input input) {
  if (!clock_.jumpedBack(seconds(stamp), static_cast<std::size_t>(input))) return;
  // A looped bag, a restarted simulator: what was waiting is answered with what there
  // was, then every history starts again from the new time.
  drain(true);
  timeline_ = PoseTimeline(config_, use_filter_ ? PoseTimeline::LineOfSight::Received : PoseTimeline::LineOfSight::None);
  newest_ins_.reset();
  newest_pod_.reset();
  markers_.clearTrack();
  coverage_->reset();
  pose_units_ = PoseUnitCheck();
  pixels_ = PixelExtent();
  ROS_WARN_NAMED(name_, "%s: ROS time went back %.3f s: histories reset", name_.c_str(), clock_.lastJumpSeconds());
}

void LiveGeolocator::onIns(const InsSolution::ConstPtr& msg) {
  ins_in_.tick();
  restartIfTimeWentBack(msg->header.stamp, Input::Ins);
  ++ins_in_period_;
  newest_ins_ = insSample(*msg);
  pose_units_.addIns(*newest_ins_);
  timeline_.addIns(*newest_ins_);  // (a refused sample closes its brackets, as offline)
  drain();
  coverage_->update(timeline_, newest_ins_->stamp + config_.time_matching.ins_offset_s);
}

void LiveGeolocator::onPod(const PodState::ConstPtr& msg) {
  pod_in_.tick();
  restartIfTimeWentBack(msg->header.stamp, Input::Pod);
  stamps_.pod.add(seconds(msg->header.stamp));
  newest_pod_ = podSample(*msg);
  pose_units_.addPod(*newest_pod_);
  timeline_.addPod(*newest_pod_);
  drain();
}

void LiveGeolocator::onLineOfSight(const LineOfSight::ConstPtr& msg) {
  los_in_.tick();
  restartIfTimeWentBack(msg->header.stamp, Input::LineOfSight);
  timeline_.addLineOfSight({seconds(msg->header.stamp), {msg->heading_deg, msg->pitch_deg, msg->roll_deg}});
  drain();
}

LiveGeolocator::~LiveGeolocator() {
  if (ros::ok()) keepLastFrame();
}

void LiveGeolocator::keepLastFrame() {
  const auto last = frames_.last();
  if (!last || last == kept_frame_) return;
  memory_.keep(kLastFrameKey, {static_cast<double>(*last)});
  kept_frame_ = last;
}

void LiveGeolocator::onPixel(const geometry_msgs::PointStamped::ConstPtr& msg) {
  auto image = boost::make_shared<DetectionArray>();
  image->header = msg->header;
  image->frame = -1;
  TargetDetection d;
  d.target_id = pixel_id_;
  d.u_px = msg->point.x;
  d.v_px = msg->point.y;
  image->detections.push_back(d);
  pending_.push_back({image, ros::WallTime::now(), true});
  drain();
}

void LiveGeolocator::onCameraInfo(const sensor_msgs::CameraInfo::ConstPtr& msg) {
  Intrinsics k;
  k.width_px = static_cast<int>(msg->width);
  k.height_px = static_cast<int>(msg->height);
  k.fx_px = msg->K[0];
  k.fy_px = msg->K[4];
  k.cx_px = msg->K[2];
  k.cy_px = msg->K[5];
  const bool plumb_bob = msg->distortion_model == "plumb_bob" && msg->D.size() == 5;
  if (!plumb_bob && !msg->D.empty()) {
    ++camera_info_refused_;
    camera_info_problem_ = "distortion model '" + msg->distortion_model + "' with " + std::to_string(msg->D.size()) +
                           " coefficients: only plumb_bob (5) is modelled";
    return;
  }
  if (plumb_bob) std::copy(msg->D.begin(), msg->D.end(), k.distortion.begin());
  if (intrinsics_ && intrinsics_->fx_px == k.fx_px && intrinsics_->fy_px == k.fy_px &&
      intrinsics_->cx_px == k.cx_px && intrinsics_->cy_px == k.cy_px && intrinsics_->distortion == k.distortion &&
      intrinsics_->width_px == k.width_px && intrinsics_->height_px == k.height_px) {
    return;  // the same camera (drivers repeat it with every image)
  }
  try {
    Config config = config_;
    double focal = 0.0;
    config.camera = cameraFromIntrinsics(k, config_.camera.pixel_pitch_mm[0], focal);
    locator_ = Geolocator(config, locator_.grids());
    intrinsics_ = k;
    camera_info_focal_mm_ = focal;
    ++camera_info_changes_;
    ROS_INFO_NAMED(name_, "%s: camera from camera_info: %dx%d, fx %.1f fy %.1f px (focal %.2f mm), c (%.1f, %.1f)",
                   name_.c_str(), k.width_px, k.height_px, k.fx_px, k.fy_px, focal, k.cx_px, k.cy_px);
  } catch (const ConfigError& e) {
    ++camera_info_refused_;
    camera_info_problem_ = e.what();
  }
}

ImagePose LiveGeolocator::withCameraFocal(ImagePose image) const {
  if (intrinsics_) image.pod.focal_mm = camera_info_focal_mm_;
  return image;
}

bool LiveGeolocator::onLocatePixel(LocatePixel::Request& request, LocatePixel::Response& response) {
  double t = seconds(request.stamp);
  const Pixel pixel{request.u_px, request.v_px};
  ImagePose image;
  // 0: the newest time both streams have passed (on the image clock), located with what
  // they brought: final, as at the end of a recording.
  const bool newest = t <= 0;
  if (newest && newest_ins_ && newest_pod_) {
    t = std::min(newest_ins_->stamp + config_.time_matching.ins_offset_s,
                 newest_pod_->stamp + config_.time_matching.pod_offset_s);
  }
  if (t > 0) image = timeline_.at(t, newest);
  if (t > 0 && !image.final) {
    Geolocation g;
    g.status = Status::NoPose;
    g.detail = "the INS/pod streams have not passed this stamp yet (publish on clicked_pixel to wait)";
    response.result = geolocationMessage(pixel_id_, pixel, g);
    return true;
  }
  response.result =
      geolocationMessage(pixel_id_, pixel, locator_.locate(poseGeometryAt(rosTime(t), withCameraFocal(image)), pixel));
  ++pixels_located_;
  return true;
}

Pointing LiveGeolocator::pointFor(double t, double lat_deg, double lon_deg, std::optional<double> height_m) const {
  std::optional<InsPose> ins;
  if (t > 0) {
    ins = timeline_.at(t, false).platform;
  } else if (newest_ins_) {
    ins = newest_ins_->pose;
  }
  Pointing p;
  if (!ins || !newest_pod_) {
    p.status = Status::NoPose;
    p.detail = !ins ? "no INS pose at that stamp" : "no pod message yet (its focal length)";
    return p;
  }
  return pointAt(locator_, *ins, intrinsics_ ? camera_info_focal_mm_ : newest_pod_->pod.focal_mm, lat_deg, lon_deg,
                 height_m);
}

void LiveGeolocator::onDetections(const DetectionArray::ConstPtr& msg) {
  last_detections_ = msg.get();
  detections_in_.tick();
  restartIfTimeWentBack(msg->header.stamp, Input::Detections);
  stamps_.detections.add(seconds(msg->header.stamp));
  for (const TargetDetection& d : msg->detections) {
    if (std::isfinite(d.u_px) && std::isfinite(d.v_px)) pixels_.add({d.u_px, d.v_px});
  }
  frames_.add(msg->frame);
  if (resumed_ && frames_.images() == 1) {
    skipped_at_resume_ = frames_.skipped();
    if (skipped_at_resume_ > 0) {
      ROS_WARN_NAMED(name_, "%s: %llu images were published while this Geolocator was not running (frame numbers)",
                     name_.c_str(), static_cast<unsigned long long>(skipped_at_resume_));
    }
  }
  pending_.push_back({msg, ros::WallTime::now()});
  drain();
}

void LiveGeolocator::onTimer(const ros::WallTimerEvent&) {
  drain();
}

void LiveGeolocator::drain(bool all) {
  const ros::WallTime now = ros::WallTime::now();
  while (!pending_.empty()) {
    const Pending& p = pending_.front();
    const bool waited = all || (now - p.arrived).toSec() >= wait_s_;
    const double t = seconds(p.msg->header.stamp);
    // The pose rule of `seageo process`: final, or the image waits for later samples
    // (at most wait_s, then as if the recording had ended there).
    const ImagePose pose = t > 0 ? timeline_.at(t, waited) : ImagePose();
    if (!pose.final) break;  // keep arrival order
    if (waited) ++timed_out_;
    const DetectionArray::ConstPtr msg = p.msg;
    const bool pixel = p.pixel;
    pending_.pop_front();
    locateImage(*msg, pose, pixel);
  }
  timeline_.forgetOld();  // a bounded history: what no waiting image can need any more
}

PoseGeometry LiveGeolocator::poseGeometryAt(const ros::Time& stamp, const ImagePose& image) const {
  if (!(seconds(stamp) > 0)) {
    PoseGeometry pose;
    pose.status = Status::InvalidInput;
    pose.detail = "image stamp not positive";
    return pose;
  }
  // The camera pose of `seageo process`: the timeline's (max_gap_s and every rule of
  // time matching hold), composed once. TF is the same chain, published for the others.
  return poseGeometry(locator_, image);
}

void LiveGeolocator::locateImage(const DetectionArray& msg, const ImagePose& image, bool pixel) {
  const PoseGeometry pose = poseGeometryAt(msg.header.stamp, withCameraFocal(image));
  auto out = boost::make_shared<TargetGeolocationArray>();
  out->header.stamp = msg.header.stamp;
  out->header.frame_id = frames::kEarth;
  out->frame = msg.frame;
  out->targets.reserve(msg.detections.size());
  for (const TargetDetection& d : msg.detections) {
    const Pixel p{d.u_px, d.v_px};
    // range_m 0: not ranged (a negative or NaN one is the locator's INVALID_INPUT).
    const Geolocation g = locator_.locate(pose, p, std::nullopt, LocateOptions(),
                                          d.range_m != 0.0 ? std::optional<double>(d.range_m) : std::nullopt);
    out->targets.push_back(geolocationMessage(d.target_id, p, g));
    if (pixel) continue;  // an operator's pixel is counted, tracked and drawn as no detection
    ++status_counts_[statusIndex(g.status)];
    if (g.ok()) fixes_.publish(d.target_id, navSatFixMessage(msg.header.stamp, g, config_.sigmas.surface_m));
  }
  if (pixel) {
    ++pixels_located_;
    pixel_pub_.publish(out);
    // The clicked point in rviz, at once (not on the marker timer).
    if (!out->targets.empty()) markers_.pixel(msg.header.stamp, out->targets.front());
    return;
  }
  last_result_ = out.get();
  results_pub_.publish(out);
  results_out_.tick();
  // Markers are drawn by their own timer from the newest image, so that building
  // them (≈7 µs a target) never delays a result.
  markers_.image(out, pose);
}

void LiveGeolocator::diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) {
  status.summary(diagnostic_msgs::DiagnosticStatus::OK, "locating");
  detections_in_.report(status);
  ins_in_.report(status);
  pod_in_.report(status);
  if (use_filter_) los_in_.report(status);
  results_out_.report(status);
  for (Status s : kStatuses) status.add(std::string("results ") + statusName(s), status_counts_[statusIndex(s)]);
  status.add("waiting images", pending_.size());
  status.add("area searched (km2)", fixed(coverage_->areaKm2(), 3));
  status.add("footprints of the area searched", coverage_->footprints());
  status.add("images located after waiting wait_s", timed_out_);
  status.add("INS messages refused", timeline_.ins().refused());
  status.add("pod messages refused", timeline_.pod().refused());
  status.add("ROS time jumps back (histories reset)", clock_.jumps());
  status.add("frame numbers skipped", frames_.skipped());
  if (resumed_) status.add("frame numbers skipped while restarting", skipped_at_resume_);
  status.add("frame numbering restarts", frames_.restarts());
  status.add("operator pixels located (clicked_pixel)", pixels_located_);
  if (camera_info_sub_) {
    status.add("camera from camera_info", intrinsics_ ? "yes" : "not yet (the configured camera)");
    status.add("camera_info changes used", camera_info_changes_);
    status.add("camera_info refused", camera_info_refused_);
    if (!camera_info_problem_.empty()) status.add("last camera_info problem", camera_info_problem_);
    if (camera_info_refused_ > 0) raise(status, diagnostic_msgs::DiagnosticStatus::WARN, "camera_info refused");
  }
  fixes_.report(status);
  if (!markers_.lastTfError().empty()) status.add("last TF error", markers_.lastTfError());
  // What went wrong since the last report (the totals are in the values).
  const std::uint64_t no_pose = status_counts_[statusIndex(Status::NoPose)];
  if (no_pose > no_pose_reported_) {
    raise(status, diagnostic_msgs::DiagnosticStatus::ERROR,
          std::to_string(no_pose - no_pose_reported_) + " detections without a pose (NO_POSE)");
  }
  if (clock_.jumps() > jumps_reported_) {
    raise(status, diagnostic_msgs::DiagnosticStatus::WARN,
          "ROS time went back " + fixed(clock_.lastJumpSeconds(), 3) + " s: every history reset");
  }
  if (every_frame_ && frames_.skipped() > skipped_reported_) {
    raise(status, diagnostic_msgs::DiagnosticStatus::WARN,
          std::to_string(frames_.skipped() - skipped_reported_) + " images never arrived (frame numbers skipped)");
  }
  if (frames_.restarts() > restarts_reported_) {
    raise(status, diagnostic_msgs::DiagnosticStatus::WARN, "the detector's frame numbering started again");
  }
  sayClockFaults(status);
  sayWrongUnits(status);
  no_pose_reported_ = no_pose;
  jumps_reported_ = clock_.jumps();
  skipped_reported_ = frames_.skipped();
  restarts_reported_ = frames_.restarts();
  keepLastFrame();  // (once a report: a restart counts at most a report's images too many)
}

void LiveGeolocator::sayClockFaults(diagnostic_updater::DiagnosticStatusWrapper& status) {
  // A stream on another clock than the INS (milliseconds, local time, GPS time): named by
  // the rule of `seageo process`, this period's stamps against the INS history kept.
  const InsMatcher& ins = timeline_.ins();
  const bool ins_speaks = ins_in_period_ >= 10;
  stamps_.ins = ins_speaks && ins.size() > 0 ? StampExtent{ins.size(), ins.firstStamp(), ins.newest()} : StampExtent{};
  stamps_.ins_source = ins_sub_.getTopic();
  stamps_.pod_source = pod_sub_.getTopic();
  stamps_.detections_source = detections_sub_.getTopic();
  const std::string said = sayErrors(status, stampUnitWarnings(stamps_), clock_warning_);
  status.add("streams on another clock than the INS",
             !ins_speaks ? "not judged (the INS is silent)" : said.empty() ? "none seen" : said);
  stamps_.pod = stamps_.detections = StampExtent{};
  ins_in_period_ = 0;
}

void LiveGeolocator::sayWrongUnits(diagnostic_updater::DiagnosticStatusWrapper& status) {
  // Located, but wrong by as much as the range: an ERROR, like no pose at all.
  std::vector<std::string> warnings = pose_units_.warnings(ins_sub_.getTopic(), pod_sub_.getTopic());
  CameraConfig camera = config_.camera;  // (its size, as camera_info gave it if it did)
  if (intrinsics_) camera.width_px = intrinsics_->width_px, camera.height_px = intrinsics_->height_px;
  std::string pixels = pixelUnitWarning(pixels_, camera, detections_sub_.getTopic());
  if (!pixels.empty()) warnings.push_back(std::move(pixels));
  const std::string said = sayErrors(status, warnings, units_warning_);
  status.add("inputs in a wrong unit or convention", said.empty() ? "none seen" : said);
}

std::string LiveGeolocator::sayErrors(diagnostic_updater::DiagnosticStatusWrapper& status,
                                      const std::vector<std::string>& errors, std::string& last_logged) const {
  std::string said;
  for (const std::string& error : errors) {
    raise(status, diagnostic_msgs::DiagnosticStatus::ERROR, error);
    said += (said.empty() ? "" : "; ") + error;
  }
  if (!said.empty() && said != last_logged) ROS_ERROR_NAMED(name_, "%s: %s", name_.c_str(), said.c_str());
  last_logged = said;
  return said;
}

}  // namespace sea_target_geolocation
