// Shared by the live benchmarks: a simulated flight as a time-ordered list of INS, pod
// and image events (each image published a detector delay after its stamp), and the
// DetectionArray of N synthetic targets for an image.
#pragma once

#include <algorithm>
#include <vector>

#include "sea_target_geolocation/DetectionArray.h"
#include "sea_target_geolocation/bag/conversions.h"
#include "sea_target_geolocation/app/simulator.h"

namespace sea_target_geolocation::bench {

struct Event {
  enum Kind { kIns, kPod, kImage } kind;
  double t;           ///< when it is published (simulated seconds)
  std::size_t index;  ///< into sim.ins, sim.pod or the image stamps
};

struct Feed {
  std::vector<double> image_stamps;
  std::vector<Event> events;
};

inline Feed feedOf(const Simulation& sim, double detector_delay_s) {
  Feed f;
  for (const Detection& d : sim.detections) {
    if (f.image_stamps.empty() || d.stamp != f.image_stamps.back()) f.image_stamps.push_back(d.stamp);
  }
  for (std::size_t i = 0; i < sim.ins.size(); ++i) f.events.push_back({Event::kIns, sim.ins[i].stamp, i});
  for (std::size_t i = 0; i < sim.pod.size(); ++i) f.events.push_back({Event::kPod, sim.pod[i].stamp, i});
  for (std::size_t i = 0; i < f.image_stamps.size(); ++i) {
    f.events.push_back({Event::kImage, f.image_stamps[i] + detector_delay_s, i});
  }
  std::stable_sort(f.events.begin(), f.events.end(), [](const Event& a, const Event& b) { return a.t < b.t; });
  return f;
}

/// @p targets detections spread over the lower half of the image (below the
/// horizon), moving a little from frame to frame.
inline DetectionArray::Ptr syntheticImage(double stamp, std::size_t frame, int targets) {
  std::vector<Detection> image;
  for (int k = 0; k < targets; ++k) {
    image.push_back({stamp, static_cast<std::int64_t>(frame), k + 1,
                     {20 + (k % 10) * 60 + 0.1 * (frame % 10), 280.0 + (k / 10 % 10) * 22}});
  }
  return detectionArrayMessage(stamp, static_cast<std::int64_t>(frame), image.data(), image.size());
}

}  // namespace sea_target_geolocation::bench
