#include "sea_target_geolocation/ros/live_tracker.h"

#include "sea_target_geolocation/io/landmarks.h"

#include <tf2_eigen/tf2_eigen.h>
#include <visualization_msgs/MarkerArray.h>

#include "sea_target_geolocation/reporting/map_writer.h"
#include "sea_target_geolocation/bag/conversions.h"
#include "sea_target_geolocation/ros/frame_chain.h"
#include "sea_target_geolocation/ros/live_geolocator.h"
#include "sea_target_geolocation/ros/markers.h"

namespace sea_target_geolocation {

LiveTracker::LiveTracker(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name)
    : name_(name),
      config_(loadNodeConfig(pnh, name)),
      tracker_(config_.tracking),
      health_(config_.tracking.health_window_s, config_.tracking.health_nis_limit),
      window_(config_.tracking.reorder_s),
      clock_(clock_tolerance::detections(config_.tracking.reorder_s)),
      listener_(tf_),
      nh_(nh),
      fixes_(nh, pnh, "tracks"),
      updater_(nh, pnh),
      in_("geolocations", 1.0),
      out_("tracks", 1.0) {
  pnh.param("history_s", history_s_, history_s_);
  // Landmarks in view for the calibration's health check (landmarks.csv; docs/ros.md).
  std::string landmarks;
  pnh.param("landmarks", landmarks, std::string());
  if (!landmarks.empty()) health_.setLandmarks(readLandmarksCsv(landmarks));
  pnh.param("markers", markers_, true);
  pnh.param("marker_scale", marker_scale_, 1.0);
  double stale_s = 1.0;
  pnh.param("stale_s", stale_s, stale_s);
  in_.setStaleAfter(stale_s);
  out_.setStaleAfter(std::max(stale_s, 2.0 * config_.tracking.output_interval_s));
  tracks_pub_ = nh.advertise<TargetTrackArray>("tracks", 100);
  markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>("track_markers", 10);
  sub_ = nh.subscribe("geolocations", 1000, &LiveTracker::onGeolocations, this);
  flush_ = nh.createWallTimer(ros::WallDuration(std::max(config_.tracking.reorder_s, 0.01)),
                              [this](const ros::WallTimerEvent&) {
                                window_.flush([this](const TargetGeolocationArray::ConstPtr& m) { track(*m); });
                              },
                              true, false);
  updater_.setHardwareID("sea_target_geolocation");
  updater_.add(name_ + " tracker", this, &LiveTracker::diagnose);
  updater_.add(name_ + " calibration", this, &LiveTracker::diagnoseCalibration);
  diagnostics_timer_ = diagnosticsTimer(nh, updater_);
  ROS_INFO_NAMED(name_, "%s: tracks%s, a row every %.2f s, dropped after %.0f s of silence", name_.c_str(),
                 config_.tracking.enabled ? "" : " OFF (tracking.enabled: false)", config_.tracking.output_interval_s,
                 config_.tracking.delete_after_s);
}

void LiveTracker::onGeolocations(const TargetGeolocationArray::ConstPtr& msg) {
  in_.tick();
  if (!config_.tracking.enabled) return;
  if (clock_.jumpedBack(seconds(msg->header.stamp))) {
    // A looped bag, a restarted simulator: the tracks of the old time end here.
    window_.flush([this](const TargetGeolocationArray::ConstPtr& m) { track(*m); });
    tracker_ = TargetTracker(config_.tracking);
    health_.restart();
    window_ = TimeOrderWindow<TargetGeolocationArray::ConstPtr>(config_.tracking.reorder_s);
    history_.clear();
    ROS_WARN_NAMED(name_, "%s: ROS time went back %.3f s: tracks reset", name_.c_str(), clock_.lastJumpSeconds());
  }
  // In time order as `process` takes them (the core's TimeOrderWindow, reorder_s).
  window_.add(seconds(msg->header.stamp), msg, [this](const TargetGeolocationArray::ConstPtr& m) { track(*m); });
  // What is left goes after reorder_s of silence (the end of a replay, a stopped detector).
  flush_.stop();
  if (window_.size() > 0) flush_.start();
}

void LiveTracker::track(const TargetGeolocationArray& msg) {
  const double stamp = seconds(msg.header.stamp);
  // The rows due up to this image, before its detections (as TrackLog::run does).
  tracker_.advanceTo(stamp, [this](const TrackState& s) {
    if (!rows_.empty() && rows_.front().stamp != s.stamp) publishRows(rosTime(rows_.front().stamp));
    rows_.push_back(s);
  });
  if (!rows_.empty()) publishRows(rosTime(rows_.front().stamp));
  // The image's located detections at once, as `process` gives them (TargetTracker::addImage).
  std::vector<TrackMeasurement> image;
  for (const TargetGeolocation& t : msg.targets) {
    if (t.status == TargetGeolocation::OK) image.push_back(trackMeasurement(stamp, t));
  }
  const std::vector<FedTrack> fed_tracks = tracker_.addImage(image);
  health_.add(stamp, fed_tracks);
  for (const FedTrack& fed : fed_tracks) {
    outliers_ += fed.update == TrackUpdate::Outlier;
    restarts_ += fed.update == TrackUpdate::Restarted;
    started_ += fed.update == TrackUpdate::Started;
    if (fed.row) rows_.push_back(*fed.row);  // (the rule of process's tracks.csv)
  }
  if (!rows_.empty()) publishRows(msg.header.stamp);
}

void LiveTracker::publishRows(const ros::Time& stamp) {
  auto out = boost::make_shared<TargetTrackArray>();
  out->header.stamp = stamp;
  out->header.frame_id = frames::kEarth;
  for (const TrackState& s : rows_) {
    out->tracks.push_back(trackMessage(s));
    auto& history = history_[s.target_id];
    history.emplace_back(s.stamp, s.position);
    fixes_.publish(s.target_id, navSatFixMessage(stamp, s, config_.sigmas.surface_m));
  }
  // Histories older than history_s go, those of targets gone included (memory stays
  // bounded however many ids come and go).
  const double oldest = seconds(stamp) - history_s_;
  for (auto it = history_.begin(); it != history_.end();) {
    while (!it->second.empty() && it->second.front().first < oldest) it->second.pop_front();
    it = it->second.empty() ? history_.erase(it) : std::next(it);
  }
  health_.addRows(rows_);
  rows_.clear();
  tracks_pub_.publish(out);
  out_.tick();
  publishCentre(*out);
  if (markers_ && markers_pub_.getNumSubscribers() > 0) publishMarkers(*out);
}

void LiveTracker::publishCentre(const TargetTrackArray& tracks) {
  if (tracks.tracks.empty()) return;  // (the view stays where the last tracks were)
  const auto map_from_earth = latestMapFromEarth(tf_, last_tf_error_);
  if (!map_from_earth) return;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const TargetTrack& t : tracks.tracks) {
    Eigen::Vector3d ecef;
    ecefFromEnu(t.lat_deg, t.lon_deg, t.height_m, ecef);
    centre += *map_from_earth * ecef / static_cast<double>(tracks.tracks.size());
  }
  geometry_msgs::TransformStamped tf;
  tf.header.stamp = tracks.header.stamp;
  tf.header.frame_id = frames::kMap;
  tf.child_frame_id = frames::kTracksCentre;
  tf.transform.translation.x = centre.x();
  tf.transform.translation.y = centre.y();
  tf.transform.translation.z = centre.z();
  tf.transform.rotation.w = 1.0;
  broadcaster_.sendTransform(tf);
}

void LiveTracker::publishMarkers(const TargetTrackArray& tracks) {
  TrackScene scene;
  const auto map_from_earth = latestMapFromEarth(tf_, last_tf_error_);
  if (!map_from_earth) return;  // no datum yet: nothing to draw in
  scene.map_from_earth = *map_from_earth;
  std::map<std::int64_t, std::deque<GeodeticPoint>> history;
  for (const auto& [id, points] : history_) {
    for (const auto& [t, p] : points) history[id].push_back(p);
  }
  scene.stamp = tracks.header.stamp;
  scene.tracks = &tracks;
  scene.history = &history;
  scene.scale = marker_scale_;
  scene.drift_horizon_s = MapWriter::kDriftArrow_s;
  visualization_msgs::MarkerArray array = trackSceneMarkers(scene);
  const visualization_msgs::MarkerArray aids = viewAidMarkers(tracks.header.stamp, kOperatorViewHalfWidth_m, kOperatorViewHalfHeight_m, marker_scale_);
  array.markers.insert(array.markers.end(), aids.markers.begin(), aids.markers.end());
  markers_pub_.publish(array);
}

void LiveTracker::diagnoseCalibration(diagnostic_updater::DiagnosticStatusWrapper& status) {
  const CalibrationHealth h = health_.health();
  if (!config_.tracking.enabled) {
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, "not judged: tracking off");
  } else if (!h.enough && !h.landmarks_enough) {
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, "not judged yet: " + h.describe());
  } else if (h.warn) {
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN, "installation or latency has changed: " + h.describe());
  } else {
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, "consistent: " + h.describe());
  }
  status.add("mean NIS", h.mean_nis);
  status.add("NIS limit (tracking.health_nis_limit)", h.limit);
  status.add("track updates in the window", h.updates);
  status.add("window s", h.window_s);
  status.add("track rows on landmarks", h.landmark_rows);
  status.add("mean NIS on landmarks", h.landmark_mean_nis);
}

void LiveTracker::diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) {
  status.summary(diagnostic_msgs::DiagnosticStatus::OK, config_.tracking.enabled ? "tracking" : "tracking off");
  in_.report(status);
  if (config_.tracking.enabled) out_.report(status);
  status.add("live tracks", tracker_.size());
  status.add("tracks started", started_);
  status.add("outliers (gated)", outliers_);
  status.add("restarts after outliers in a row", restarts_);
  status.add("detections too late to use", tracker_.late());
  status.add("tracks never confirmed", tracker_.unconfirmedTracks());
  status.add("association", associationName(config_.tracking.association));
  const AssociationCounts& a = tracker_.associationCounts();
  if (config_.tracking.association == Association::Position) {
    status.add("detections that fed a track", a.assigned);
    status.add("detections that began a tentative track", a.seeded);
    status.add("tracks merged into another of the same target", a.merged);
    status.add("tracks dropped when their sigma passed max_sigma_m", a.vague_dropped);
    status.add("detections too vague to track (sigma past max_sigma_m)", a.vague_detections);
    status.add("detections beyond max_detections_per_image (not tracked)", a.capped);
    if (a.capped > capped_reported_) {
      raise(status, diagnostic_msgs::DiagnosticStatus::WARN,
            std::to_string(a.capped) + " detections beyond tracking.max_detections_per_image: not tracked");
    }
    capped_reported_ = a.capped;
    const double assumed = tracker_.clutterPerImage(), configured = config_.tracking.clutter_per_image;
    status.add("false alarms per image assumed (tracking.clutter_per_image, or more when seen)", assumed);
    status.add("images that assumed more false alarms than tracking.clutter_per_image", a.clutter_raised_images);
    if (assumed > configured) {
      raise(status, diagnostic_msgs::DiagnosticStatus::WARN, clutterSeenWords(configured, assumed) + ", assumed instead");
    }
  } else {
    status.add("detections without a detector id (not tracked)", a.no_id);
  }
  status.add("ROS time jumps back (tracks reset)", clock_.jumps());
  if (clock_.jumps() > jumps_reported_) {
    raise(status, diagnostic_msgs::DiagnosticStatus::WARN,
          "ROS time went back " + std::to_string(clock_.lastJumpSeconds()) + " s: tracks reset");
  }
  jumps_reported_ = clock_.jumps();
  status.add("arrays waiting to be put in time order", window_.size());
  fixes_.report(status);
  if (!last_tf_error_.empty()) status.add("last TF error", last_tf_error_);
}

}  // namespace sea_target_geolocation
