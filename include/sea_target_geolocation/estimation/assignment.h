/**
 * @file assignment.h
 * @brief The optimal assignment of detections to tracks in one image (global nearest
 * neighbour, docs/tracking.md): each detection goes to at most one track and each track
 * takes at most one detection, so that the sum of the costs is least, where a detection
 * may stay unassigned (a false alarm or a new target) and a track may miss.
 */
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <utility>
#include <vector>

namespace sea_target_geolocation {

/// What one detection got: the index of its track, or kUnassigned.
constexpr int kUnassigned = -1;

/**
 * @brief The least-cost assignment: @p cost (detections × tracks) is the cost of a pair,
 * +infinity where the pair is outside the gate; @p unassigned[i] the cost of leaving
 * detection i without a track; a track that takes none costs 0 (put a track's miss cost
 * into its pairs' costs as a difference). Returns, per detection, its track or kUnassigned.
 * Exact (dlib's Hungarian method on the augmented square matrix, the costs rounded to
 * 1e-9 of the largest finite one); 1 × 1 and pairs without rivals are decided directly.
 */
std::vector<int> assignMinCost(const Eigen::Ref<const Eigen::MatrixXd>& cost, const Eigen::Ref<const Eigen::VectorXd>& unassigned);

/// (detection, track) index pairs.
using CandidatePairs = std::vector<std::pair<std::size_t, std::size_t>>;

/**
 * @brief assignMinCost() when the caller knows where the finite costs can be: every pair
 * of @p cost not in @p pairs must be +infinity (pairs listed may be +infinity too, each
 * listed once, all inside @p cost). The same answer, without a look at every pair.
 */
std::vector<int> assignMinCost(const Eigen::Ref<const Eigen::MatrixXd>& cost, const Eigen::Ref<const Eigen::VectorXd>& unassigned,
                               const CandidatePairs& pairs);

/// The total cost of an assignment as assignMinCost() counts it (for tests and benches).
double assignmentCost(const Eigen::Ref<const Eigen::MatrixXd>& cost, const Eigen::Ref<const Eigen::VectorXd>& unassigned, const std::vector<int>& to);

}  // namespace sea_target_geolocation
