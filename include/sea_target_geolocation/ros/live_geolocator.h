/**
 * @file live_geolocator.h
 * @brief The Geolocator job (docs/ros.md): each DetectionArray is located at its image
 * stamp and published as a TargetGeolocationArray, a sensor_msgs/NavSatFix per
 * located target (`targets/<id>/fix`) and rviz markers in `map`.
 *
 * Whether an image has a pose, and which, is `seageo process`'s own rule: the job
 * feeds the INS, pod (and filtered line-of-sight) messages into a PoseTimeline and asks
 * it for each image; the answer is final once the streams have brought the samples it
 * depends on (or, past max_gap_s of the other streams going on without one, NO_POSE as
 * at the edge of a gap offline). A detection waits for that (at most `wait_s`, wall
 * clock, then is answered as if the recording had ended there). The camera attitude of
 * a located image is the one the timeline's INS and pod compose, as offline: the
 * FrameChain publishes the same chain as TF for rviz and other nodes, but TF's
 * interpolation does not know max_gap_s, so no pose is taken from it. With the
 * line-of-sight filter on, the attitude is the AttitudeFilter's. Every detection that
 * arrives is published once, in arrival order, with a status. A stamp older than the
 * newest seen by more than max(1 s, tracking.reorder_s) (a looped bag, a restarted
 * simulator) resets the histories (LiveClock).
 *
 * The frame numbers of the DetectionArrays tell images that never arrived: the
 * diagnostics count the numbers skipped (and warn, unless `every_frame` is false for a
 * detector that sends nothing for an image without targets) and the restarts of the
 * numbering. The last number seen is kept for the life of the graph (GraphMemory,
 * `last_frame`, written once a diagnostics report and at shutdown), so that a Geolocator
 * restarted inside the same launch counts the images published while it was down (too
 * many by at most one report's worth when it was killed without shutting down).
 *
 * A pixel to locate (an operator's click: geometry_msgs/PointStamped on `clicked_pixel`,
 * x = u, y = v, header.stamp = the image time — the convention of rqt_image_view's mouse
 * topic) waits and is located by the same rule as a detection, and its result goes out
 * on `pixel_geolocations` (a TargetGeolocationArray with one target, id `pixel_id`,
 * default -1), apart from the detector's results: it is counted, tracked and drawn as
 * none of them. The service `locate_pixel` (LocatePixel.srv) answers the same at once,
 * NO_POSE when the streams have not yet passed the stamp.
 *
 * With `camera_info` true, the camera is the one sensor_msgs/CameraInfo on `camera_info`
 * describes (K, plumb-bob D; cameraFromIntrinsics): its size, principal point and
 * distortion replace the configuration's, and the focal length K implies replaces the
 * pod's. Until the first one arrives the configured camera is used; a CameraInfo that
 * is no camera (K all zero, another distortion model) is refused and counted.
 *
 * Its two other jobs have their own classes: the rviz markers (geolocator_markers.h) and
 * the reverse question, where to point the pod (pod_pointing.h), for which it gives the
 * INS pose and the focal length.
 */
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <array>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "sea_target_geolocation/DetectionArray.h"
#include "sea_target_geolocation/InsSolution.h"
#include "sea_target_geolocation/LocatePixel.h"
#include "sea_target_geolocation/PointPod.h"
#include "sea_target_geolocation/LineOfSight.h"
#include "sea_target_geolocation/PodState.h"
#include "sea_target_geolocation/TargetGeolocationArray.h"
#include "sea_target_geolocation/estimation/attitude_filter.h"
#include "sea_target_geolocation/core/config.h"
#include "sea_target_geolocation/core/frame_sequence.h"
#include "sea_target_geolocation/geometry/geolocator.h"
#include "sea_target_geolocation/geometry/pointing.h"
#include "sea_target_geolocation/estimation/pose_timeline.h"
#include "sea_target_geolocation/core/stream_clock.h"
#include <geometry_msgs/PointStamped.h>
#include <sensor_msgs/CameraInfo.h>

#include "sea_target_geolocation/ros/fix_topics.h"
#include "sea_target_geolocation/ros/geolocator_markers.h"
#include "sea_target_geolocation/ros/live_coverage.h"
#include "sea_target_geolocation/ros/pod_pointing.h"
#include "sea_target_geolocation/ros/graph_memory.h"
#include "sea_target_geolocation/ros/stream_monitor.h"
#include "sea_target_geolocation/estimation/time_matching.h"
#include "sea_target_geolocation/estimation/unit_checks.h"

namespace sea_target_geolocation {

/// Loads the configuration from the private parameter `config_files` (a list of YAML
/// paths applied in order, like repeated --config) and names it in a log line.
Config loadNodeConfig(const ros::NodeHandle& pnh, const std::string& name);

class LiveGeolocator {
 public:
  /// Subscribes `detections`, `ins`, `pod` (and `line_of_sight` with the filter) on
  /// @p nh; publishes `geolocations`, `markers`, `targets/<id>/fix`. Throws ConfigError
  /// on a bad configuration.
  LiveGeolocator(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name);
  ~LiveGeolocator();
  LiveGeolocator(const LiveGeolocator&) = delete;
  LiveGeolocator& operator=(const LiveGeolocator&) = delete;

  /// Addresses of the last DetectionArray received and the last result published:
  /// the zero-copy test compares them with what the other side saw.
  const void* lastDetectionsAddress() const { return last_detections_; }
  const void* lastResultAddress() const { return last_result_; }
  const StatusCounts& statusCounts() const { return status_counts_; }
  const FrameSequence& frames() const { return frames_; }
  std::uint64_t skippedWhileRestarting() const { return skipped_at_resume_; }
  static constexpr const char* kLastFrameKey = "last_frame";

 private:
  struct Pending {
    DetectionArray::ConstPtr msg;
    ros::WallTime arrived;
    bool pixel = false;  ///< an operator's pixel (clicked_pixel), not the detector's
  };
  void onDetections(const DetectionArray::ConstPtr& msg);
  void onIns(const InsSolution::ConstPtr& msg);
  void onPod(const PodState::ConstPtr& msg);
  void onLineOfSight(const LineOfSight::ConstPtr& msg);
  void onPixel(const geometry_msgs::PointStamped::ConstPtr& msg);
  bool onLocatePixel(LocatePixel::Request& request, LocatePixel::Response& response);
  void onCameraInfo(const sensor_msgs::CameraInfo::ConstPtr& msg);
  /// @p image with the focal length of the CameraInfo, when one is used.
  ImagePose withCameraFocal(ImagePose image) const;
  /// pointAt for the INS pose at @p t (≤ 0: the newest INS message) and the newest focal length.
  Pointing pointFor(double t, double lat_deg, double lon_deg, std::optional<double> height_m) const;
  void onTimer(const ros::WallTimerEvent&);
  /// Locates the waiting images whose pose is final (or waited long enough; with @p all
  /// every one), in order.
  void drain(bool all = false);
  /// On a stamp of @p input older than that input's newest by more than the clock's
  /// tolerance (and not the input joining a restart the others made): resets.
  enum class Input : std::size_t { Ins, Pod, LineOfSight, Detections };  ///< LiveClock's inputs
  void restartIfTimeWentBack(const ros::Time& stamp, Input input);
  void locateImage(const DetectionArray& msg, const ImagePose& image, bool pixel);
  /// The image's geometry from the timeline's pose.
  PoseGeometry poseGeometryAt(const ros::Time& stamp, const ImagePose& image) const;
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& status);
  /// Names a stream on another clock than the INS (diagnostics, and the log when new).
  void sayClockFaults(diagnostic_updater::DiagnosticStatusWrapper& status);
  /// Names an INS or pod stream, or pixels, in a wrong unit or convention, by the rule of
  /// `process`.
  void sayWrongUnits(diagnostic_updater::DiagnosticStatusWrapper& status);
  /// Raises each of @p errors as an ERROR and logs them when they differ from
  /// @p last_logged (then updated); returns them joined by "; " (empty: none).
  std::string sayErrors(diagnostic_updater::DiagnosticStatusWrapper& status, const std::vector<std::string>& errors,
                        std::string& last_logged) const;
  void keepLastFrame();

  std::string name_;
  Config config_;
  Geolocator locator_;
  LiveClock clock_;  ///< each input's stamps: a jump back resets the histories
  /// The pod's and the detections' stamps since the last diagnostics, for a stream on
  /// another clock (stampUnitWarnings); the INS's are the timeline's, judged against
  /// only while the INS speaks (an INS outage is not a clock: its stream goes stale).
  StreamStamps stamps_;
  std::uint64_t ins_in_period_ = 0;
  std::string clock_warning_;  ///< the last one said on the log
  /// The INS and pod, and the detections' pixels, since the histories last started: for
  /// a wrong unit or convention (unit_checks.h).
  PoseUnitCheck pose_units_;
  PixelExtent pixels_;
  std::string units_warning_;  ///< the last one said on the log
  bool use_filter_ = false;
  double wait_s_ = 0.5;

  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener listener_;
  PoseTimeline timeline_;
  std::deque<Pending> pending_;
  std::unique_ptr<LiveCoverage> coverage_;  ///< the area searched (live_coverage.h)

  ros::NodeHandle nh_;
  GraphMemory memory_;
  FrameSequence frames_;
  bool every_frame_ = true;
  bool resumed_ = false;  ///< frames_ continues from the last frame of an earlier instance
  std::uint64_t skipped_at_resume_ = 0;
  std::optional<std::int64_t> kept_frame_;
  ros::Subscriber detections_sub_, ins_sub_, pod_sub_, los_sub_, pixel_sub_;
  ros::Publisher results_pub_, pixel_pub_;
  ros::ServiceServer locate_srv_;
  ros::Subscriber camera_info_sub_;
  std::optional<Intrinsics> intrinsics_;  ///< the CameraInfo's, once one was used
  double camera_info_focal_mm_ = 0.0;
  std::uint64_t camera_info_changes_ = 0, camera_info_refused_ = 0;
  std::string camera_info_problem_;
  std::optional<InsSample> newest_ins_;
  std::optional<PodSample> newest_pod_;
  int pixel_id_ = -1;
  std::uint64_t pixels_located_ = 0;
  FixTopics fixes_;
  ros::WallTimer timer_;
  GeolocatorMarkers markers_;
  std::optional<PodPointing> pointing_;  ///< made last in the constructor

  diagnostic_updater::Updater updater_;
  ros::WallTimer diagnostics_timer_;  ///< publishes the diagnostics (wall clock)
  StreamMonitor detections_in_, ins_in_, pod_in_, los_in_, results_out_;
  StatusCounts status_counts_{};
  std::uint64_t timed_out_ = 0;
  std::uint64_t no_pose_reported_ = 0, jumps_reported_ = 0, skipped_reported_ = 0, restarts_reported_ = 0;
  const void* last_detections_ = nullptr;
  const void* last_result_ = nullptr;
};

}  // namespace sea_target_geolocation
