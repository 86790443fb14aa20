// Torque distribution over k >= 4 motors in compiled code, sample by sample over a batch:
// N_A^T tau_A = b, the internal wrench nearest a target, the least power, the motors' bounds.
//
// It follows the Python reference (nao_coop_dynamics.torque_distribution) step by step: the
// closed form where no bound binds, ProxQP's dense solver (proxsuite's C++ API, the library
// the reference calls from Python) where one does, with the same settings and the same two
// stages; tests/dynamics/test_torque_distribution_kernel.py holds both together. One
// exception: with k = 5 the solutions form a line, and each stage is solved exactly on it
// (solve_on_line), against the reference's ProxQP in the tests. No Pinocchio here: Eigen and
// proxsuite only.
#pragma once

#include <vector>

#include "types.hpp"

namespace nao_coop {

struct DistributionSettings {
  Eigen::VectorXd weights;        // (k,) positive: power loss tau^T diag(w) tau
  bool bounded = false;
  RowMatrix lower, upper;         // (n, k), when bounded: per sample
  bool internal = false;          // offset and map given
  bool target = false;            // a target internal wrench given (needs internal)
  bool stop_at_infeasible = false;
  Eigen::Index path_samples = 1;  // consecutive samples forming one path (stop_at_infeasible is per path)
  bool with_sigma = true;         // sigma of every sample (NaN otherwise)
  Vector6 wrench_scale;           // forces 1, moments 1 / length scale
  double qp_eps = 1e-10, qp_eps_infeasible = 1e-14, bound_tol = 1e-7, feasibility_tol = 1e-6;
  int qp_max_iter = 300;
};

// One row per sample; a (k, 4) or (6, k) matrix is a row of k*4 or 6*k values, row-major.
struct DistributionBatch {
  RowMatrix tau, tau_free;        // (n, k)
  std::vector<DistributionStatus> status;  // (n)
  Eigen::VectorXd sigma;          // (n) smallest singular value of N_A / sqrt(w), when asked for
  RowMatrix internal, missing;    // (n, 6); NaN without internal / target
};

// Where the batch takes N_A and E from rows of per-path arrays of all 10 joints instead: pair p
// (its path_samples consecutive samples) is path path_of[p] with the joints joints[p*k..], so
// the sets that share a path share its arrays (no copy per set). Views: the arrays outlive the call.
struct DistributionGather {
  const double * basis = nullptr;  // (paths * path_samples, 10*4): N of all 10 joints, row-major
  const double * map = nullptr;    // (paths * path_samples, 6*10): E of all 10 joints, with the internal model
  Eigen::Index paths = 0;
  std::vector<int> joints;   // (pairs * k) each pair's actuated joints
  std::vector<int> path_of;  // (pairs)
};

// n_act (n, k*4), force (n, 4); offset (n, 6), map (n, 6*k), target (n, 6) when the
// settings say so (otherwise ignored); with ``gather``, n_act and map are not read (N_A and E
// come from it) and n = pairs * path_samples. Throws std::invalid_argument on inconsistent sizes.
DistributionBatch distribute(const RowMatrix & n_act, const RowMatrix & force, const RowMatrix & offset,
                             const RowMatrix & map, const RowMatrix & target, const DistributionSettings & settings,
                             const DistributionGather * gather = nullptr);

}  // namespace nao_coop
