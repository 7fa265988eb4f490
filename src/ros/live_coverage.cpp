#include "sea_target_geolocation/ros/live_coverage.h"

#include <std_msgs/String.h>
#include <visualization_msgs/MarkerArray.h>

#include "sea_target_geolocation/bag/conversions.h"
#include "sea_target_geolocation/ros/frame_chain.h"
#include "sea_target_geolocation/ros/markers.h"

namespace sea_target_geolocation {

LiveCoverage::LiveCoverage(ros::NodeHandle& nh, const Geolocator& locator, const tf2_ros::Buffer& tf,
                           double marker_scale)
    : locator_(locator), tf_(tf), config_(locator.config().coverage), scale_(marker_scale) {
  if (!config_.enabled) return;
  accumulator_ = std::make_unique<CoverageAccumulator>(config_);
  geojson_pub_ = nh.advertise<std_msgs::String>("coverage", 1, true);
  markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>("coverage_markers", 1, true);
}

void LiveCoverage::reset() {
  if (!config_.enabled) return;
  accumulator_ = std::make_unique<CoverageAccumulator>(config_);
  next_.reset();
  published_ = 0;
}

void LiveCoverage::update(const PoseTimeline& timeline, double newest) {
  if (!accumulator_) return;
  // From the first INS sample back by max_gap_s (the timeline may extrapolate so far), as offline.
  if (!next_) next_ = firstCoverageSample(newest - locator_.config().time_matching.max_gap_s, config_);
  for (; coverageSampleTime(*next_, config_) <= newest; ++*next_) {
    const double t = coverageSampleTime(*next_, config_);
    const ImagePose pose = timeline.at(t);
    if (!pose.final) return;  // asked again with the next sample
    if (!pose.ok()) continue;
    const PoseGeometry geometry = poseGeometry(locator_, pose);
    if (!geometry.ok()) continue;
    if (accumulator_->footprints() == 0) surface_height_m_ = geometry.surface_height_nadir_m;
    accumulator_->add(t, cameraFootprint(locator_, geometry), {geometry.lat_deg, geometry.lon_deg, geometry.height_m});
    if (accumulator_->intervals().size() > published_) publish(rosTimeFromSeconds(t).value_or(ros::Time()));
  }
}

void LiveCoverage::publish(const ros::Time& stamp) {
  published_ = accumulator_->intervals().size();
  std_msgs::String document;
  document.data = coverageGeojson(*accumulator_);
  geojson_pub_.publish(document);
  const auto map_from_earth = latestMapFromEarth(tf_, last_tf_error_);
  if (!map_from_earth) return;  // no datum yet: drawn with the next interval
  markers_pub_.publish(coverageMarkers(stamp, *map_from_earth, accumulator_->total(),
                                       &accumulator_->intervals().back().area, surface_height_m_, scale_));
}

}  // namespace sea_target_geolocation
