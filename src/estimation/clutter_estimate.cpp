// The false alarms per image that association assumes (clutter_estimate.h).
#include "sea_target_geolocation/estimation/clutter_estimate.h"

#include <algorithm>
#include <cmath>

#include "sea_target_geolocation/core/numbers.h"

namespace sea_target_geolocation {

std::string clutterSeenWords(double configured_per_image, double assumed_per_image) {
  return "more false alarms than tracking.clutter_per_image (" + fixed(configured_per_image, 2) +
         "): " + fixed(assumed_per_image, 1) + " an image seen";
}

void ClutterEstimate::nextImage() {
  current_ = (current_ + 1) % kWindow;
  sum_ -= counts_[current_];
  counts_[current_] = 0;
}

void ClutterEstimate::count(std::uint64_t detections) {
  counts_[current_] += detections;
  sum_ += detections;
}

double ClutterEstimate::perImage() const {
  const double seen = static_cast<double>(sum_);
  return std::max(configured_, (seen - kSigmas * std::sqrt(seen)) / static_cast<double>(kWindow));
}

}  // namespace sea_target_geolocation
