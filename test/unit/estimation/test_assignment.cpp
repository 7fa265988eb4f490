// The optimal assignment against brute force, and the cases it must decide directly.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "sea_target_geolocation/estimation/assignment.h"

namespace sea_target_geolocation {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// The least cost over every assignment (each detection to a free track in reach, or none).
double bruteForce(const Eigen::MatrixXd& cost, const Eigen::VectorXd& unassigned, int i, std::vector<bool>& taken) {
  if (i == cost.rows()) return 0.0;
  double best = unassigned(i) + bruteForce(cost, unassigned, i + 1, taken);
  for (int j = 0; j < cost.cols(); ++j) {
    if (taken[j] || !std::isfinite(cost(i, j))) continue;
    taken[j] = true;
    best = std::min(best, cost(i, j) + bruteForce(cost, unassigned, i + 1, taken));
    taken[j] = false;
  }
  return best;
}

/// A valid assignment: each track at most once, only pairs in reach.
void expectValid(const Eigen::MatrixXd& cost, const std::vector<int>& to) {
  std::vector<int> uses(static_cast<std::size_t>(cost.cols()), 0);
  for (int i = 0; i < static_cast<int>(to.size()); ++i) {
    if (to[i] == kUnassigned) continue;
    ASSERT_GE(to[i], 0);
    ASSERT_LT(to[i], cost.cols());
    EXPECT_TRUE(std::isfinite(cost(i, to[i])));
    EXPECT_EQ(++uses[to[i]], 1) << "track " << to[i] << " taken twice";
  }
}

/// A random problem of up to 6 × 6, from nearly every pair in reach to nearly none.
struct Problem {
  Eigen::MatrixXd cost;
  Eigen::VectorXd unassigned;
};
Problem randomProblem(std::mt19937_64& rng) {
  std::uniform_int_distribution<int> size(0, 6);
  std::uniform_real_distribution<double> value(-5.0, 20.0), reach(0.0, 1.0);
  const int n = size(rng), m = size(rng);
  Problem p{Eigen::MatrixXd(n, m), Eigen::VectorXd(n)};
  const double sparse = reach(rng);
  for (int i = 0; i < n; ++i) {
    p.unassigned(i) = value(rng);
    for (int j = 0; j < m; ++j) p.cost(i, j) = reach(rng) < sparse ? kInf : value(rng);
  }
  return p;
}

double bruteForce(const Problem& p) {
  std::vector<bool> taken(static_cast<std::size_t>(p.cost.cols()), false);
  return bruteForce(p.cost, p.unassigned, 0, taken);
}

TEST(Assignment, IsOptimalOnRandomSmallProblems) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 3000; ++trial) {
    const Problem p = randomProblem(rng);
    const std::vector<int> to = assignMinCost(p.cost, p.unassigned);
    ASSERT_EQ(to.size(), static_cast<std::size_t>(p.cost.rows()));
    expectValid(p.cost, to);
    // The costs are rounded to 1e-12 of the largest before solving: 1e-9 covers that.
    EXPECT_NEAR(assignmentCost(p.cost, p.unassigned, to), bruteForce(p), 1e-9)
        << "trial " << trial << " (" << p.cost.rows() << " x " << p.cost.cols() << ")";
  }
}

TEST(Assignment, GivenTheCandidatePairsGivesTheSameAnswer) {
  // The tracker lists the pairs in its gate (some of them made +∞ later): every finite pair
  // listed, with infinite ones among them, in any order, must give the answer of the
  // whole matrix, which is the optimum.
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 3000; ++trial) {
    const Problem p = randomProblem(rng);
    CandidatePairs pairs;
    for (Eigen::Index i = 0; i < p.cost.rows(); ++i) {
      for (Eigen::Index j = 0; j < p.cost.cols(); ++j) {
        if (std::isfinite(p.cost(i, j)) || u(rng) < 0.3) pairs.emplace_back(i, j);
      }
    }
    std::shuffle(pairs.begin(), pairs.end(), rng);
    const std::vector<int> to = assignMinCost(p.cost, p.unassigned, pairs);
    EXPECT_EQ(to, assignMinCost(p.cost, p.unassigned)) << "trial " << trial;
    EXPECT_NEAR(assignmentCost(p.cost, p.unassigned, to), bruteForce(p), 1e-9) << "trial " << trial;
  }
}

TEST(Assignment, GivesTheTrackToTheDetectionThatNeedsItMost) {
  // Detection 0 is closer to track 0, but detection 1 has nowhere else to go: the optimum
  // gives track 0 to detection 1 and track 1 to detection 0 (greedy would not).
  Eigen::MatrixXd cost(2, 2);
  cost << 1.0, 2.0, 1.5, kInf;
  const Eigen::VectorXd unassigned = Eigen::VectorXd::Constant(2, 10.0);
  EXPECT_EQ(assignMinCost(cost, unassigned), (std::vector<int>{1, 0}));
}

TEST(Assignment, LeavesADetectionUnassignedWhenThatCostsLess) {
  Eigen::MatrixXd cost(1, 1);
  cost << 5.0;
  EXPECT_EQ(assignMinCost(cost, Eigen::VectorXd::Constant(1, 4.0)), (std::vector<int>{kUnassigned}));
  EXPECT_EQ(assignMinCost(cost, Eigen::VectorXd::Constant(1, 6.0)), (std::vector<int>{0}));
  EXPECT_EQ(assignMinCost(Eigen::MatrixXd(3, 0), Eigen::VectorXd::Zero(3)), (std::vector<int>(3, kUnassigned)));
}

TEST(Assignment, SolvesALargeImageOfSeparateClusters) {
  // 300 detections, each in reach of its own track only: 300 clusters of one pair.
  const int n = 300;
  Eigen::MatrixXd cost = Eigen::MatrixXd::Constant(n, n, kInf);
  for (int i = 0; i < n; ++i) cost(i, n - 1 - i) = 1.0;
  const std::vector<int> to = assignMinCost(cost, Eigen::VectorXd::Constant(n, 2.0));
  for (int i = 0; i < n; ++i) EXPECT_EQ(to[i], n - 1 - i);
}

}  // namespace
}  // namespace sea_target_geolocation
