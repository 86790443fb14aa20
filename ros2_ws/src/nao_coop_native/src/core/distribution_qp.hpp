// The QP stage of the torque distribution (torque_distribution.hpp): ProxQP's dense solver
// behind an interface without proxsuite, so that only distribution_qp.cpp compiles its headers.
#pragma once

#include <memory>

#include <Eigen/Core>

#include "torque_distribution.hpp"

namespace nao_coop {

using Bound = Eigen::Ref<const Eigen::VectorXd>;

// ProxQP, dense, box constraints (reference: _solve_qp). A problem it calls infeasible is
// solved again with the infeasibility test off: ProxQP 0.8 calls some feasible ones so.
//
// Unlike the reference, one QP per number of equalities serves a whole batch: the next
// sample's problem is an update of it, warm-started from the last solution (neighbouring
// samples of a path have neighbouring solutions), keeping the last problem's Ruiz scaling (a third
// fewer iterations than rescaling, in a probe on a smooth family). The optimum is the same (unique for
// H = diag(w); for the first stage only its internal wrench is used, which is unique), to the
// solver's tolerance; a solve it fails is repeated cold, as the reference does it.
class QpSolver {
 public:
  QpSolver();
  ~QpSolver();
  QpSolver(const QpSolver &) = delete;
  QpSolver & operator=(const QpSolver &) = delete;

  // min x^T H x / 2 + g^T x, A x = b, lower <= x <= upper; false if not solved.
  bool solve(const Eigen::MatrixXd & hessian, const Eigen::VectorXd & gradient, const Eigen::MatrixXd & eq_matrix,
             const Eigen::VectorXd & eq_rhs, const Bound & lower, const Bound & upper, const DistributionSettings & s,
             Eigen::VectorXd & x);

  // Whether some x in the box meets A x = b (reference: _feasible): the box-constrained least
  // squares, which has no infeasibility verdict to trust, reaches zero; true if it fails.
  static bool feasible(const Eigen::MatrixXd & eq_matrix, const Eigen::VectorXd & eq_rhs, const Bound & lower,
                       const Bound & upper, const DistributionSettings & s);

 private:
  struct Slots;  // one warm-started problem per number of equalities
  std::unique_ptr<Slots> slots_;
};

}  // namespace nao_coop
