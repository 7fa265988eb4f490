#include "sea_target_geolocation/ros/bag_io.h"

#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <cmath>
#include <stdexcept>

#include "sea_target_geolocation/DetectionArray.h"
#include "sea_target_geolocation/InsSolution.h"
#include "sea_target_geolocation/PodState.h"
#include "sea_target_geolocation/lcm_log.h"
#include "sea_target_geolocation/ros/conversions.h"

namespace sea_target_geolocation {


RecordedStreams readBag(const std::string& path, const BagTopics& topics) {
  rosbag::Bag bag;
  try {
    bag.open(path, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    throw std::runtime_error(path + ": cannot open bag: " + e.what());
  }
  RecordedStreams streams;
  streams.detections_source = path;
  streams.position_name = "message";
  rosbag::View view(bag, rosbag::TopicQuery({topics.ins, topics.pod, topics.detections}));
  std::uint64_t index = 0;
  for (const rosbag::MessageInstance& m : view) {
    const std::uint64_t position = index++;
    const std::string where = path + ": message " + std::to_string(position) + " (" + m.getTopic() + ")";
    try {
      if (m.getTopic() == topics.ins) {
        const auto msg = m.instantiate<InsSolution>();
        if (!msg) {
          streams.rejected_ins.push_back({where, "not a sea_target_geolocation/InsSolution"});
          continue;
        }
        streams.ins.push_back(insSample(*msg));
      } else if (m.getTopic() == topics.pod) {
        const auto msg = m.instantiate<PodState>();
        if (!msg) {
          streams.rejected_pod.push_back({where, "not a sea_target_geolocation/PodState"});
          continue;
        }
        streams.pod.push_back(podSample(*msg));
      } else {
        const auto msg = m.instantiate<DetectionArray>();
        if (!msg) {
          streams.detections.push_back(failedDetection(position, "not a sea_target_geolocation/DetectionArray"));
          continue;
        }
        for (const auto& d : msg->detections) {
          DetectionRecord r;
          r.position = position;
          r.detection = {seconds(msg->header.stamp), msg->frame, d.target_id, {d.u_px, d.v_px}};
          streams.detections.push_back(std::move(r));
        }
      }
    } catch (const ros::Exception& e) {  // a truncated or corrupt message
      streams.rejected_ins.push_back({where, std::string("does not deserialize: ") + e.what()});
    }
  }
  return streams;
}

void writeBag(const std::string& path, const std::vector<InsSample>& ins, const std::vector<PodSample>& pod,
              const std::vector<Detection>& detections, const BagTopics& topics) {
  rosbag::Bag bag;
  try {
    bag.open(path, rosbag::bagmode::Write);
  } catch (const rosbag::BagException& e) {
    throw std::runtime_error(path + ": cannot write bag: " + e.what());
  }
  for (const auto& s : ins) {
    const InsSolution m = insMessage(s);
    bag.write(topics.ins, m.header.stamp, m);
  }
  for (const auto& s : pod) {
    const PodState m = podMessage(s);
    bag.write(topics.pod, m.header.stamp, m);
  }
  forEachImage(detections, [&](std::size_t first, std::size_t last) {
    DetectionArray m;
    m.header.stamp = rosTime(detections[first].stamp);
    m.header.frame_id = kDetectionsFrameId;
    m.frame = detections[first].frame;
    for (std::size_t k = first; k < last; ++k) {
      TargetDetection d;
      d.target_id = detections[k].target_id;
      d.u_px = detections[k].pixel.u;
      d.v_px = detections[k].pixel.v;
      m.detections.push_back(d);
    }
    bag.write(topics.detections, m.header.stamp, m);
  });
  bag.close();
}

}  // namespace sea_target_geolocation
