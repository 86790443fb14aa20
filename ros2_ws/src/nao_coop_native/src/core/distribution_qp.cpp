// See distribution_qp.hpp; the reference is torque_distribution._solve_qp and _feasible.
#include "distribution_qp.hpp"

#include <algorithm>
#include <memory>
#include <vector>

#include <proxsuite/proxqp/dense/dense.hpp>

namespace nao_coop {

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using Qp = proxsuite::proxqp::dense::QP<double>;
using InitialGuess = proxsuite::proxqp::InitialGuessStatus;

void configure(Qp & qp, const DistributionSettings & s, double infeasibility_tolerance) {
  qp.settings.eps_abs = s.qp_eps;
  qp.settings.eps_primal_inf = infeasibility_tolerance;
  qp.settings.eps_dual_inf = infeasibility_tolerance;
  qp.settings.max_iter = s.qp_max_iter;
}

bool solved(const Qp & qp) { return qp.results.info.status == proxsuite::proxqp::QPSolverOutput::PROXQP_SOLVED; }

struct Slot {
  std::unique_ptr<Qp> qp;
  bool warm = false;
};

}  // namespace

struct QpSolver::Slots {
  std::vector<Slot> slots;
};

QpSolver::QpSolver() : slots_(std::make_unique<Slots>()) {}

QpSolver::~QpSolver() = default;

bool QpSolver::solve(const MatrixXd & hessian, const VectorXd & gradient, const MatrixXd & eq_matrix,
                     const VectorXd & eq_rhs, const Bound & lower, const Bound & upper, const DistributionSettings & s,
                     VectorXd & x) {
  std::vector<Slot> & slots = slots_->slots;
  const Eigen::Index n_eq = eq_matrix.rows();
  if (n_eq >= static_cast<Eigen::Index>(slots.size())) slots.resize(n_eq + 1);
  Slot & slot = slots[n_eq];
  if (slot.qp && slot.qp->model.dim == hessian.rows()) {
    configure(*slot.qp, s, s.qp_eps_infeasible);
    slot.qp->settings.initial_guess = slot.warm ? InitialGuess::WARM_START_WITH_PREVIOUS_RESULT
                                                : InitialGuess::EQUALITY_CONSTRAINED_INITIAL_GUESS;
    slot.qp->update(hessian, gradient, eq_matrix, eq_rhs, proxsuite::nullopt, proxsuite::nullopt,
                    proxsuite::nullopt, lower, upper, false);  // the last scaling: neighbouring problems
    slot.qp->solve();
    x = slot.qp->results.x;
    slot.warm = solved(*slot.qp);
    if (slot.warm) return true;
  }
  // cold, as the reference: a fresh problem; if not solved, and feasible, without the
  // infeasibility test
  for (const double infeasibility_tolerance : {s.qp_eps_infeasible, 0.0}) {
    if (infeasibility_tolerance == 0.0 && !feasible(eq_matrix, eq_rhs, lower, upper, s)) return false;
    auto qp = std::make_unique<Qp>(hessian.rows(), n_eq, 0, true);
    configure(*qp, s, infeasibility_tolerance);
    qp->init(hessian, gradient, eq_matrix, eq_rhs, proxsuite::nullopt, proxsuite::nullopt, proxsuite::nullopt,
             lower, upper);
    qp->solve();
    x = qp->results.x;
    if (solved(*qp)) {
      if (infeasibility_tolerance == s.qp_eps_infeasible) {
        slot.qp = std::move(qp);  // the next sample updates this one
        slot.warm = true;
      }
      return true;
    }
  }
  return false;
}

bool QpSolver::feasible(const MatrixXd & eq_matrix, const VectorXd & eq_rhs, const Bound & lower, const Bound & upper,
                        const DistributionSettings & s) {
  Qp qp(eq_matrix.cols(), 0, 0, true);
  configure(qp, s, s.qp_eps_infeasible);
  const MatrixXd hessian = eq_matrix.transpose() * eq_matrix;
  const VectorXd gradient = -eq_matrix.transpose() * eq_rhs;
  qp.init(hessian, gradient, proxsuite::nullopt, proxsuite::nullopt, proxsuite::nullopt, proxsuite::nullopt,
          proxsuite::nullopt, lower, upper);
  qp.solve();
  if (!solved(qp)) return true;
  return (eq_matrix * qp.results.x - eq_rhs).norm() <= s.feasibility_tol * std::max(1.0, eq_rhs.norm());
}

}  // namespace nao_coop
