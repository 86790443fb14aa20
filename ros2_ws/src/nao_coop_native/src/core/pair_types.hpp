// The sizes and Eigen types of any described pair's compiled code (pair_path, pair_control):
// run-time sizes under a fixed maximum, so that nothing allocates after set-up. No Pinocchio.
#pragma once

#include "types.hpp"

namespace nao_coop {

constexpr int kMaxPairJoints = 16;

using PairVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxPairJoints, 1>;
using PairMask = Eigen::Matrix<bool, Eigen::Dynamic, 1, 0, kMaxPairJoints, 1>;
using PairJacobian = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxPairJoints>;
using DependentBlock = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxPairJoints>;
using SquareBlock = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxPairJoints, kMaxPairJoints>;

// The CLIDM's settings that the path and the cycle share.
struct PairClidmSettings {
  double admissible_sigma = 1e-6;  // N_A below this is singular (the CLIDM)
  double rank_tolerance = 1e-9, rank_gap = 1e6;  // pair_census.numeric_rank
};

}  // namespace nao_coop
