#include "sea_target_geolocation/reporting/track_score.h"

#include <cmath>
#include <limits>

#include "sea_target_geolocation/estimation/assignment.h"
#include "sea_target_geolocation/geometry/geodesy.h"

namespace sea_target_geolocation {

Gospa gospa(const std::vector<Eigen::Vector2d>& estimates, const std::vector<Eigen::Vector2d>& truths, double cutoff_m,
            double order) {
  const double half = 0.5 * std::pow(cutoff_m, order);  // c^p / α, α = 2
  const auto n = static_cast<Eigen::Index>(estimates.size()), m = static_cast<Eigen::Index>(truths.size());
  // Every truth starts missed (c^p/2 each): a pair costs its d^p instead of the truth's
  // miss, an estimate left out costs c^p/2 (false). Pairs c or more apart never pay.
  Eigen::MatrixXd cost(n, m);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < m; ++j) {
      const double d = (estimates[i] - truths[j]).norm();
      cost(i, j) = d < cutoff_m ? std::pow(d, order) - half : std::numeric_limits<double>::infinity();
    }
  }
  Gospa g;
  g.truth_of = assignMinCost(cost, Eigen::VectorXd::Constant(n, half));
  Eigen::Index assigned = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (g.truth_of[i] == kUnassigned) continue;
    g.localisation_m2 += std::pow((estimates[i] - truths[g.truth_of[i]]).norm(), order);
    ++assigned;
  }
  g.missed_m2 = half * static_cast<double>(m - assigned);
  g.false_m2 = half * static_cast<double>(n - assigned);
  g.distance_m = std::pow(g.localisation_m2 + g.missed_m2 + g.false_m2, 1.0 / order);
  return g;
}

void TrackScore::seen(std::optional<std::int64_t> object, double stamp) {
  if (!next_time_) next_time_ = std::ceil(stamp / interval_s_) * interval_s_;
  if (!object) return;
  first_seen_.emplace(*object, stamp);
  last_seen_[*object] = stamp;
}

void TrackScore::tracked(std::optional<std::int64_t> object, double stamp) {
  if (!object || !first_tracked_.emplace(*object, stamp).second) return;
  const auto seen = first_seen_.find(*object);
  time_to_track_s.add(stamp - (seen != first_seen_.end() ? seen->second : stamp));
}

void TrackScore::row(const TrackState& state) { rows_.push_back(state); }

void TrackScore::advance(double now) {
  if (!next_time_) return;
  for (; *next_time_ <= now; *next_time_ += interval_s_) score(*next_time_);
  rows_.clear();
}

std::uint64_t TrackScore::targetsNeverTracked() const {
  std::uint64_t n = 0;
  for (const auto& [object, stamp] : first_seen_) n += first_tracked_.count(object) == 0;
  return n;
}

void TrackScore::score(double stamp) {
  // The truth in view: targets located within the interval before this time.
  std::vector<std::int64_t> objects;
  std::vector<GeodeticPoint> where;
  for (const auto& [object, last] : last_seen_) {
    if (last > stamp || stamp - last > interval_s_) continue;
    if (const auto at = truth_.at(object, stamp)) objects.push_back(object), where.push_back(*at);
  }
  const GeodeticPoint origin = where.empty() ? (rows_.empty() ? GeodeticPoint{} : rows_.front().position) : where.front();
  const TangentPlane plane(origin);
  const auto onPlane = [&plane](const GeodeticPoint& p) {
    double e, n, u;
    plane.forward(p.lat_deg, p.lon_deg, p.height_m, e, n, u);
    return Eigen::Vector2d(e, n);
  };
  std::vector<Eigen::Vector2d> estimates, truths;
  std::vector<const TrackState*> at;  // the rows of this time (the tracker writes them on the interval)
  for (const TrackState& s : rows_) {
    if (std::abs(s.stamp - stamp) > 1e-6) continue;
    estimates.push_back(onPlane(s.position));
    at.push_back(&s);
  }
  if (where.empty() && at.empty()) return;
  for (const GeodeticPoint& p : where) truths.push_back(onPlane(p));
  const Gospa g = gospa(estimates, truths);
  distance_m.add(g.distance_m);
  distance_sum_ += g.distance_m;
  localisation_m2 += g.localisation_m2;
  missed_m2 += g.missed_m2;
  false_m2 += g.false_m2;
  ++times;
  for (std::size_t i = 0; i < at.size(); ++i) {
    if (g.truth_of[i] == kUnassigned) {
      false_track_s += interval_s_;
      continue;
    }
    const std::int64_t object = objects[static_cast<std::size_t>(g.truth_of[i])];
    const std::int64_t track = at[i]->target_id;
    const auto previous = track_of_.find(object);
    if (previous != track_of_.end() && previous->second != track) ++id_switches;
    track_of_[object] = track;
  }
}

}  // namespace sea_target_geolocation
