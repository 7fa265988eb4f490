/**
 * @file live_coverage.h
 * @brief The area searched, live (docs/ros.md, `coverage`): the Geolocator's pose
 * timeline sampled every coverage.sample_s of image time once its answer is final, each
 * footprint into the core's CoverageAccumulator (reporting/coverage.h, the rule of
 * `process`'s coverage.geojson, the same footprint times), and once an interval closes:
 * `coverage` (std_msgs/String, latched) — the coverage.geojson document of the closed
 * intervals so far, which a crew saves as a file (docs/ros.md) — and `coverage_markers`
 * (MarkerArray in `map`, latched): the flight's area outlined, the latest interval's new
 * sea beside it.
 */
#pragma once

#include <ros/ros.h>
#include <tf2_ros/buffer.h>

#include <memory>
#include <optional>
#include <string>

#include "sea_target_geolocation/estimation/pose_timeline.h"
#include "sea_target_geolocation/geometry/geolocator.h"
#include "sea_target_geolocation/reporting/coverage.h"

namespace sea_target_geolocation {

class LiveCoverage {
 public:
  LiveCoverage(ros::NodeHandle& nh, const Geolocator& locator, const tf2_ros::Buffer& tf, double marker_scale);
  /// Takes the footprints up to image time @p newest that @p timeline answers finally.
  void update(const PoseTimeline& timeline, double newest);
  /// ROS time went back (a replay that starts again): the area starts again too.
  void reset();
  double areaKm2() const { return accumulator_ ? accumulator_->totalKm2() : 0.0; }
  std::size_t footprints() const { return accumulator_ ? accumulator_->footprints() : 0; }

 private:
  void publish(const ros::Time& stamp);

  const Geolocator& locator_;
  const tf2_ros::Buffer& tf_;
  CoverageConfig config_;
  double scale_;
  std::unique_ptr<CoverageAccumulator> accumulator_;
  std::optional<long> next_;  ///< the next sample (coverageSampleTime)
  double surface_height_m_ = 0.0;  ///< the markers' height: the sea under the first footprint
  std::size_t published_ = 0;   ///< intervals published
  ros::Publisher geojson_pub_, markers_pub_;
  std::string last_tf_error_;
};

}  // namespace sea_target_geolocation
