#include "sea_target_geolocation/estimation/calibration_health.h"

#include "sea_target_geolocation/core/numbers.h"

namespace sea_target_geolocation {

std::string CalibrationHealth::describe() const {
  // (warn: what the crew reads in the diagnostic)
  if (!enough) {
    return std::to_string(updates) + " track updates over " + fixed(window_s, 0) + " s: too few to judge";
  }
  return "NIS " + fixed(mean_nis, 2) + " over " + fixed(window_s, 0) + " s, expected 2 (limit " + fixed(limit, 2) +
         "; " + std::to_string(updates) + " track updates)";
}

void CalibrationMonitor::add(double stamp, const Eigen::Vector2d& whitened) {
  if (!whitened.allFinite()) return;
  window_.push_back({stamp, whitened.squaredNorm()});
  nis_sum_ += window_.back().nis;
  while (window_.front().stamp < stamp - window_s_) {
    nis_sum_ -= window_.front().nis;
    window_.pop_front();
  }
}

void CalibrationMonitor::add(double stamp, const std::vector<FedTrack>& fed) {
  for (const FedTrack& f : fed) {
    if (f.was_confirmed && f.update == TrackUpdate::Updated && f.whitened_innovation) add(stamp, *f.whitened_innovation);
  }
}

CalibrationHealth CalibrationMonitor::health() const {
  CalibrationHealth h;
  h.limit = limit_;
  h.updates = window_.size();
  if (window_.empty()) return h;
  h.window_s = window_.back().stamp - window_.front().stamp;
  h.mean_nis = nis_sum_ / static_cast<double>(h.updates);
  h.enough = h.updates >= kMinUpdates;
  h.warn = h.enough && h.mean_nis > limit_;
  return h;
}

}  // namespace sea_target_geolocation
