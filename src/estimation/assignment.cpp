#include "sea_target_geolocation/estimation/assignment.h"

#include <dlib/optimization/max_cost_assignment.h>

#include <cmath>
#include <limits>
#include <numeric>

namespace sea_target_geolocation {

namespace {

// The integer costs dlib works in: the largest finite cost is this many units, and a
// forbidden pair costs kForbidden units (far more than any sum of allowed ones).
constexpr double kUnits = 1e12;
constexpr long long kForbidden = 1'000'000'000'000'000LL;

/// Detections (0..n-1) and tracks (n..n+m-1) joined by the finite pairs: the clusters,
/// each solvable alone.
std::vector<int> clusters(const Eigen::Ref<const Eigen::MatrixXd>& cost, const CandidatePairs& pairs) {
  const int n = static_cast<int>(cost.rows()), m = static_cast<int>(cost.cols());
  std::vector<int> parent(static_cast<std::size_t>(n + m));
  std::iota(parent.begin(), parent.end(), 0);
  const auto root = [&parent](int a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  for (const auto& [i, j] : pairs) {
    if (std::isfinite(cost(i, j))) parent[root(static_cast<int>(i))] = root(n + static_cast<int>(j));
  }
  for (int a = 0; a < n + m; ++a) parent[a] = root(a);
  return parent;
}

/// When no detection is in reach of two tracks and no track of two detections (the usual
/// image), each pair is its own cluster: decided directly into @p to. False otherwise.
bool decidedPairwise(const Eigen::Ref<const Eigen::MatrixXd>& cost, const Eigen::Ref<const Eigen::VectorXd>& unassigned,
                     const CandidatePairs& pairs, std::vector<int>& to) {
  std::vector<int> reach(static_cast<std::size_t>(cost.rows()), -1), reach_of_track(static_cast<std::size_t>(cost.cols()), -1);
  for (const auto& [i, j] : pairs) {
    if (!std::isfinite(cost(i, j))) continue;
    if (reach[i] >= 0 || reach_of_track[j] >= 0) return false;
    reach[i] = static_cast<int>(j);
    reach_of_track[j] = static_cast<int>(i);
  }
  for (std::size_t i = 0; i < reach.size(); ++i) {
    const int j = reach[i];
    to[i] = j >= 0 && cost(static_cast<Eigen::Index>(i), j) < unassigned(static_cast<Eigen::Index>(i)) ? j : kUnassigned;
  }
  return true;
}

/// The exact solution of one cluster: detections @p dets, tracks @p tracks.
void solveCluster(const Eigen::Ref<const Eigen::MatrixXd>& cost, const Eigen::Ref<const Eigen::VectorXd>& unassigned, const std::vector<int>& dets,
                  const std::vector<int>& tracks, std::vector<int>& to) {
  const int n = static_cast<int>(dets.size()), m = static_cast<int>(tracks.size());
  double largest = 0.0;
  for (int i : dets) {
    largest = std::max(largest, std::abs(unassigned(i)));
    for (int j : tracks) {
      if (std::isfinite(cost(i, j))) largest = std::max(largest, std::abs(cost(i, j)));
    }
  }
  const double scale = largest > 0.0 ? kUnits / largest : 1.0;
  const auto units = [scale](double c) { return -static_cast<long long>(std::llround(c * scale)); };
  // Rows: the detections, then one "misses" row per track; columns: the tracks, then one
  // "unassigned" column per detection (docs/tracking.md, "Assignment").
  dlib::matrix<long long> value(n + m, m + n);
  value = -kForbidden;
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < m; ++b) {
      if (std::isfinite(cost(dets[a], tracks[b]))) value(a, b) = units(cost(dets[a], tracks[b]));
    }
    value(a, m + a) = units(unassigned(dets[a]));
  }
  for (int b = 0; b < m; ++b) {
    value(n + b, b) = 0;
    for (int a = 0; a < n; ++a) value(n + b, m + a) = 0;
  }
  const std::vector<long> column = dlib::max_cost_assignment(value);
  for (int a = 0; a < n; ++a) to[dets[a]] = column[a] < m ? tracks[column[a]] : kUnassigned;
}

}  // namespace

std::vector<int> assignMinCost(const Eigen::Ref<const Eigen::MatrixXd>& cost, const Eigen::Ref<const Eigen::VectorXd>& unassigned) {
  CandidatePairs pairs;
  for (Eigen::Index i = 0; i < cost.rows(); ++i) {
    for (Eigen::Index j = 0; j < cost.cols(); ++j) {
      if (std::isfinite(cost(i, j))) pairs.emplace_back(i, j);
    }
  }
  return assignMinCost(cost, unassigned, pairs);
}

std::vector<int> assignMinCost(const Eigen::Ref<const Eigen::MatrixXd>& cost, const Eigen::Ref<const Eigen::VectorXd>& unassigned,
                               const CandidatePairs& pairs) {
  const int n = static_cast<int>(cost.rows()), m = static_cast<int>(cost.cols());
  std::vector<int> to(static_cast<std::size_t>(n), kUnassigned);
  if (n == 0 || m == 0) return to;
  if (decidedPairwise(cost, unassigned, pairs, to)) return to;
  to.assign(to.size(), kUnassigned);
  const std::vector<int> cluster = clusters(cost, pairs);
  std::vector<char> done(static_cast<std::size_t>(n + m), 0);
  std::vector<int> dets, tracks;
  for (int start = 0; start < n; ++start) {
    const int c = cluster[start];
    if (done[c]) continue;
    done[c] = 1;
    dets.clear();
    tracks.clear();
    for (int i = start; i < n; ++i) {
      if (cluster[i] == c) dets.push_back(i);
    }
    for (int j = 0; j < m; ++j) {
      if (cluster[n + j] == c) tracks.push_back(j);
    }
    if (tracks.empty()) continue;  // no track in reach: unassigned
    if (dets.size() == 1 && tracks.size() == 1) {
      const int i = dets[0], j = tracks[0];
      to[i] = cost(i, j) < unassigned(i) ? j : kUnassigned;
      continue;
    }
    solveCluster(cost, unassigned, dets, tracks, to);
  }
  return to;
}

double assignmentCost(const Eigen::Ref<const Eigen::MatrixXd>& cost, const Eigen::Ref<const Eigen::VectorXd>& unassigned, const std::vector<int>& to) {
  double total = 0.0;
  for (int i = 0; i < static_cast<int>(to.size()); ++i) total += to[i] == kUnassigned ? unassigned(i) : cost(i, to[i]);
  return total;
}

}  // namespace sea_target_geolocation
