// The false alarms per image that association assumes (clutter_estimate.h).
#include "sea_target_geolocation/estimation/clutter_estimate.h"

#include <algorithm>
#include <cmath>

namespace sea_target_geolocation {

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
