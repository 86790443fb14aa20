// See torque_distribution.hpp; the reference is nao_coop_dynamics/torque_distribution.py.
#include "torque_distribution.hpp"

#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <proxsuite/proxqp/dense/dense.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace nao_coop {

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kInternalMax = kJoints - kActuated;
using MotorsBy4 = Eigen::Matrix<double, Eigen::Dynamic, kActuated, 0, kJoints, kActuated>;
using MotorsSquare = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kJoints, kJoints>;
using MotorVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kJoints, 1>;
using WrenchByMotors = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kJoints>;
using WrenchByInternal = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kInternalMax>;
using InternalVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kInternalMax, 1>;

using Bound = Eigen::Ref<const VectorXd>;

bool within(const Bound & tau, const Bound & lower, const Bound & upper, double tol) {
  for (Eigen::Index j = 0; j < tau.size(); ++j) {
    const double slack = tol * std::max(1.0, std::max(std::abs(lower(j)), std::abs(upper(j))));
    if (!(tau(j) >= lower(j) - slack && tau(j) <= upper(j) + slack)) return false;
  }
  return true;
}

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
  bool solve(const MatrixXd & hessian, const VectorXd & gradient, const MatrixXd & eq_matrix, const VectorXd & eq_rhs,
             const Bound & lower, const Bound & upper, const DistributionSettings & s, VectorXd & x) {
    const Eigen::Index n_eq = eq_matrix.rows();
    if (n_eq >= static_cast<Eigen::Index>(slots_.size())) slots_.resize(n_eq + 1);
    Slot & slot = slots_[n_eq];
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

  // Whether some x in the box meets A x = b (reference: _feasible): the box-constrained least
  // squares, which has no infeasibility verdict to trust, reaches zero; true if it fails.
  static bool feasible(const MatrixXd & eq_matrix, const VectorXd & eq_rhs, const Bound & lower, const Bound & upper,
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

 private:
  using Qp = proxsuite::proxqp::dense::QP<double>;
  using InitialGuess = proxsuite::proxqp::InitialGuessStatus;
  struct Slot {
    std::unique_ptr<Qp> qp;
    bool warm = false;
  };
  static void configure(Qp & qp, const DistributionSettings & s, double infeasibility_tolerance) {
    qp.settings.eps_abs = s.qp_eps;
    qp.settings.eps_primal_inf = infeasibility_tolerance;
    qp.settings.eps_dual_inf = infeasibility_tolerance;
    qp.settings.max_iter = s.qp_max_iter;
  }
  static bool solved(const Qp & qp) {
    return qp.results.info.status == proxsuite::proxqp::QPSolverOutput::PROXQP_SOLVED;
  }
  std::vector<Slot> slots_;
};

void check(const RowMatrix & m, Eigen::Index rows, Eigen::Index cols, const char * name) {
  if (m.rows() != rows || m.cols() != cols) {
    throw std::invalid_argument(std::string(name) + ": expected (" + std::to_string(rows) + ", " +
                                std::to_string(cols) + ")");
  }
}

}  // namespace

DistributionBatch distribute(const RowMatrix & n_act, const RowMatrix & force, const RowMatrix & offset,
                             const RowMatrix & map, const RowMatrix & target, const DistributionSettings & s) {
  const Eigen::Index k = s.weights.size(), n = force.rows(), m = k - kActuated;
  if (k < kActuated || k > kJoints) throw std::invalid_argument("weights: 4 to 10 motors");
  check(n_act, n, k * kActuated, "n_act");
  check(force, n, kActuated, "force");
  if (s.bounded) {
    check(s.lower, n, k, "lower");
    check(s.upper, n, k, "upper");
  }
  if (s.path_samples < 1) throw std::invalid_argument("path_samples: at least 1");
  if (s.target && !s.internal) throw std::invalid_argument("a target needs the internal wrench model");
  if (s.internal) {
    check(offset, n, 6, "offset");
    check(map, n, 6 * k, "map");
  }
  if (s.target) check(target, n, 6, "target");

  DistributionBatch out;
  out.tau.resize(n, k);
  out.tau_free.resize(n, k);
  out.status = Eigen::VectorXi::Constant(n, kDistributionFree);
  out.sigma = Eigen::VectorXd::Constant(n, kNaN);
  out.internal = RowMatrix::Constant(n, 6, kNaN);
  out.missing = RowMatrix::Constant(n, 6, kNaN);
  const VectorXd scale = s.weights.cwiseSqrt().cwiseInverse();
  const auto wrench_scale = s.wrench_scale.asDiagonal();
  bool stopped = false;
  QpSolver internal_stage, power_stage;  // one each: each warm-starts from its own last solution
  // fixed-capacity matrices (k <= 10): no heap allocation per sample
  Eigen::HouseholderQR<MotorsBy4> qr(k, kActuated);
  Eigen::JacobiSVD<Eigen::Matrix4d> svd_r;
  Eigen::CompleteOrthogonalDecomposition<WrenchByInternal> pinv_f(6, m);
  MotorsSquare q_full(k, k);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, kActuated, Eigen::RowMajor>> na(n_act.row(i).data(),
                                                                                                 k, kActuated);
    const Vector4 b = force.row(i).transpose();
    // u = sqrt(w) tau, B = N_A / sqrt(w) = Q [R; 0]: the least-norm solution of B^T u = b is
    // u_p = Q_1 R^-T b and Q_2 = Q[:, 4:] spans the internal directions (orthonormal), as the
    // reference's U_4 S^-1 V^T b and U[:, 4:]; R has B's singular values.
    qr.compute(scale.asDiagonal() * na);
    q_full.setIdentity(k, k);
    q_full.applyOnTheLeft(qr.householderQ());
    const Eigen::Matrix4d r = qr.matrixQR().topRows<kActuated>().triangularView<Eigen::Upper>();
    if (s.with_sigma) {
      svd_r.compute(r);  // the costliest step of a free sample (2 us of 3): on request only
      out.sigma(i) = svd_r.singularValues()(kActuated - 1);
    }
    const Vector4 y = r.transpose().triangularView<Eigen::Lower>().solve(b);
    const MotorVector u_p = q_full.leftCols<kActuated>() * y;
    const auto basis = q_full.rightCols(m);
    InternalVector z = InternalVector::Zero(m);
    WrenchByInternal f_mat(6, m);
    Eigen::Map<const Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor>> e(
        s.internal ? map.row(i).data() : nullptr, 6, s.internal ? k : 0);
    if (s.internal) {
      const WrenchByMotors e_scaled = wrench_scale * e * scale.asDiagonal();
      f_mat = e_scaled * basis;
      if (s.target && m) {
        const Vector6 reached_p = wrench_scale * offset.row(i).transpose() - e_scaled * u_p;
        // numpy.linalg.pinv(F) @ residual: the least-squares z of least norm
        pinv_f.setThreshold(std::max<Eigen::Index>(6, m) * std::numeric_limits<double>::epsilon());
        pinv_f.compute(f_mat);
        z = pinv_f.solve(reached_p - wrench_scale * target.row(i).transpose());
      }
    }
    MotorVector tau = (u_p + basis * z).cwiseProduct(scale);
    out.tau_free.row(i) = tau.transpose();
    if (i % s.path_samples == 0) stopped = false;  // a new path
    MotorVector lower, upper;
    if (s.bounded) {
      lower = s.lower.row(i).transpose();
      upper = s.upper.row(i).transpose();
    }
    if (s.bounded && !within(tau, lower, upper, s.bound_tol)) {
      if (stopped) {
        out.status(i) = kDistributionSkipped;
      } else if (m == 0) {
        out.status(i) = kDistributionInfeasible;
        stopped = s.stop_at_infeasible;
      } else {
        // in tau: least tau^T diag(w) tau, N_A^T tau = b, lower <= tau <= upper
        MatrixXd eq_matrix = na.transpose();
        VectorXd eq_rhs = b;
        bool ok = true;
        VectorXd tau_1;
        if (s.target) {
          const MatrixXd e_i = wrench_scale * e;
          const Vector6 miss = wrench_scale * (offset.row(i) - target.row(i)).transpose();
          ok = internal_stage.solve(e_i.transpose() * e_i, -e_i.transpose() * miss, eq_matrix, eq_rhs, lower, upper, s,
                                    tau_1);
          if (ok) {
            // keep the internal wrench reached (its part the internal directions move)
            Eigen::JacobiSVD<MatrixXd> svd_f(f_mat, Eigen::ComputeThinV);
            const VectorXd & s_f = svd_f.singularValues();
            const double cut = 1e-10 * std::max(1.0, s_f.size() ? s_f.maxCoeff() : 0.0);
            Eigen::Index kept = 0;
            while (kept < s_f.size() && s_f(kept) > cut) ++kept;  // decreasing order
            if (kept) {
              const MatrixXd rows =
                  (basis * svd_f.matrixV().leftCols(kept)).transpose() * scale.cwiseInverse().asDiagonal();
              MatrixXd stacked(eq_matrix.rows() + kept, k);
              stacked << eq_matrix, rows;
              VectorXd rhs(eq_rhs.size() + kept);
              rhs << eq_rhs, rows * tau_1;
              eq_matrix.swap(stacked);
              eq_rhs.swap(rhs);
            }
          }
        }
        VectorXd candidate;
        if (ok && eq_matrix.rows() == k) {
          candidate = tau_1;  // the equalities leave one point: the first stage's (the reference's rule)
        } else if (ok) {
          ok = power_stage.solve(s.weights.asDiagonal().toDenseMatrix(), VectorXd::Zero(k), eq_matrix, eq_rhs, lower,
                                 upper, s, candidate);
        }
        if (ok && within(candidate, lower, upper, s.bound_tol)) {
          tau = candidate;
          out.status(i) = kDistributionBounded;
        } else {
          out.status(i) = kDistributionInfeasible;
          stopped = s.stop_at_infeasible;
        }
      }
    }
    out.tau.row(i) = tau.transpose();
    if (s.internal) {
      const Vector6 reached = offset.row(i).transpose() - e * tau;
      out.internal.row(i) = reached.transpose();
      if (s.target) out.missing.row(i) = target.row(i) - reached.transpose();
    }
  }
  return out;
}

}  // namespace nao_coop
