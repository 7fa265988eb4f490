#include "sea_target_geolocation/estimation/calibration_health.h"

#include <Eigen/Cholesky>

#include <cmath>

#include "sea_target_geolocation/core/numbers.h"
#include "sea_target_geolocation/geometry/geodesy.h"

namespace sea_target_geolocation {

std::string CalibrationHealth::describe() const {
  // (what the crew reads in the diagnostic and the report)
  std::string text = enough ? "NIS " + fixed(mean_nis, 2) + " over " + fixed(window_s, 0) + " s, expected 2 (limit " +
                                  fixed(limit, 2) + "; " + std::to_string(updates) + " track updates)"
                            : std::to_string(updates) + " track updates over " + fixed(window_s, 0) +
                                  " s: too few to judge";
  if (landmarks_enough) {
    text += "; on landmarks NIS " + fixed(landmark_mean_nis, 2) + " (" + std::to_string(landmark_rows) + " track rows)";
  }
  return text;
}

namespace {

/// The row's offset from @p l at its time (east, north, m).
Eigen::Vector2d offsetFrom(const FlightLandmark& l, const TrackState& row) {
  const GeodeticPoint at = landmarkPosition(l, row.stamp);
  const TangentPlane plane(at);
  double e, n, u;
  plane.forward(row.position.lat_deg, row.position.lon_deg, row.position.height_m, e, n, u);
  return {e, n};
}

}  // namespace

void CalibrationMonitor::NisWindow::add(double stamp, double nis, double window_s) {
  values.emplace_back(stamp, nis);
  sum += nis;
  while (values.front().first < stamp - window_s) {
    sum -= values.front().second;
    values.pop_front();
  }
}

void CalibrationMonitor::addRows(const std::vector<TrackState>& rows) {
  for (const FlightLandmark& l : landmarks_) {
    const TrackState* on = nullptr;
    Eigen::Vector2d offset = Eigen::Vector2d::Zero();
    int within = 0;
    for (const TrackState& row : rows) {
      const Eigen::Vector2d d = offsetFrom(l, row);
      if (l.target_id && (*l.target_id == row.detector_id || *l.target_id == row.target_id)) {
        on = &row, offset = d, within = 1;
        break;
      }
      if (!l.target_id && d.norm() <= kLandmarkReach_m) on = &row, offset = d, ++within;
    }
    if (!on || within != 1) continue;
    const double nis = offset.dot(on->position_covariance.ldlt().solve(offset));
    if (!std::isfinite(nis)) continue;
    landmark_window_.add(on->stamp, nis, window_s_);
  }
}

void CalibrationMonitor::add(double stamp, const Eigen::Vector2d& whitened) {
  if (!whitened.allFinite()) return;
  window_.add(stamp, whitened.squaredNorm(), window_s_);
}

void CalibrationMonitor::add(double stamp, const std::vector<FedTrack>& fed) {
  for (const FedTrack& f : fed) {
    if (f.was_confirmed && f.update == TrackUpdate::Updated && f.whitened_innovation) add(stamp, *f.whitened_innovation);
  }
}

CalibrationHealth CalibrationMonitor::health() const {
  CalibrationHealth h;
  h.limit = limit_;
  h.updates = window_.values.size();
  if (h.updates > 0) {
    h.window_s = window_.values.back().first - window_.values.front().first;
    h.mean_nis = window_.mean();
    h.enough = h.updates >= kMinUpdates;
  }
  h.landmark_rows = landmark_window_.values.size();
  h.landmark_mean_nis = landmark_window_.mean();
  h.landmarks_enough = h.landmark_rows >= kMinLandmarkRows;
  h.warn = (h.enough && h.mean_nis > limit_) || (h.landmarks_enough && h.landmark_mean_nis > limit_);
  return h;
}

}  // namespace sea_target_geolocation
