// See pair_control.hpp. The routes are the study's (pair_model.hpp): six dependent joints take
// 6x6 LU solves and tau_A = Gamma_A + W^T Gamma_D, the same torques as the reference's
// orthonormal basis (tau does not depend on the basis); otherwise least squares and the SVD's
// basis, as the reference.
#include "pair_control.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "pair_model.hpp"

namespace nao_coop {

namespace {

void check(const Eigen::VectorXd & v, int n, const char * name) {
  if (v.size() != n) throw std::invalid_argument(std::string(name) + ": one value per joint expected");
}

}  // namespace

PairControlCycle::PairControlCycle(const std::string & model_text, const std::vector<int> & q_index,
                                   const std::vector<int> & v_index, int second_tip_frame, int grasp_frame,
                                   const Eigen::VectorXd & neutral, double length_scale, const Eigen::VectorXd & peak,
                                   double admissible_sigma, double near_singular_sigma)
    : n_(static_cast<int>(q_index.size())), length_scale_(length_scale), near_singular_sigma_(near_singular_sigma) {
  if (n_ < 2 || n_ > kMaxPairJoints) throw std::invalid_argument("a pair has 2 to 16 joints");
  if (static_cast<int>(v_index.size()) != n_) throw std::invalid_argument("q_index and v_index: different lengths");
  check(peak, n_, "peak");
  if (!(peak.array() >= 0.0).all() || !peak.allFinite()) throw std::invalid_argument("peak: finite, >= 0 expected");
  if (!(length_scale > 0.0) || !std::isfinite(length_scale)) throw std::invalid_argument("length_scale: > 0 expected");
  if (!(admissible_sigma > 0.0) || !(near_singular_sigma >= admissible_sigma)) {
    throw std::invalid_argument("admissible_sigma > 0 and near_singular_sigma >= it expected");
  }
  settings_.admissible_sigma = admissible_sigma;
  peak_ = peak;
  model_ = std::make_unique<PairModel>(model_text, q_index, v_index, second_tip_frame, grasp_frame, neutral);
}

PairControlCycle::~PairControlCycle() = default;

PairCommandOutcome PairControlCycle::command(const Eigen::VectorXd & q_in, const Eigen::VectorXd & qd_in,
                                             const Eigen::VectorXd & q_ref, const Eigen::VectorXd & qd_ref,
                                             const Eigen::VectorXd & qdd_ref, const std::vector<int> & actuated,
                                             double kp, double kd, const Eigen::VectorXd & accel_extra,
                                             const Eigen::VectorXd & gamma_extra) {
  check(q_in, n_, "q");
  check(qd_in, n_, "qd");
  check(q_ref, n_, "q_ref");
  check(qd_ref, n_, "qd_ref");
  check(qdd_ref, n_, "qdd_ref");
  check(accel_extra, n_, "accel_extra");
  check(gamma_extra, n_, "gamma_extra");
  const std::vector<int> dependent = dependent_joints(actuated, n_);
  const int m = static_cast<int>(actuated.size());
  PairCommandOutcome out;
  out.tau = PairVector::Zero(n_);
  out.clamped = PairMask::Constant(n_, false);
  out.status = DynamicsStatus::kSingular;
  double error = 0.0;  // the node's status carries it at every cycle: computed here, not in Python
  for (const int j : actuated) error += (q_ref(j) - q_in(j)) * (q_ref(j) - q_in(j));
  out.tracking_error = std::sqrt(error);
  PairModel & model = *model_;
  const PairVector q = q_in, qd = qd_in;
  PairVector qdd = PairVector::Zero(n_), qdd_act(m);
  for (int i = 0; i < m; ++i) {
    const int j = actuated[i];
    qdd_act(i) = qdd_ref(j) + kd * (qd_ref(j) - qd(j)) + kp * (q_ref(j) - q(j)) + accel_extra(j);
    qdd(j) = qdd_act(i);
  }
  model.update(q);
  const PairJacobian jacobian = model.constraint();
  const DependentBlock j_dep = columns(jacobian, dependent), j_act = columns(jacobian, actuated);
  const Vector6 rhs = -(j_act * qdd_act + model.drift(q, qd));
  PairVector tau;
  if (dependent.size() == 6) {
    Eigen::PartialPivLU<Matrix6> lu;
    if (!lu_factor(Matrix6(j_dep), lu)) return out;
    const DependentBlock w = -lu.solve(j_act);  // qd_D = W qd_A
    if (!w.allFinite()) return out;
    // N = [I; W] (I + W^T W)^-1/2 is orthonormal, so sigma_min(N_A) = 1 / sqrt(1 + sigma_max(W)^2)
    const double largest = Eigen::JacobiSVD<DependentBlock>(w).singularValues()(0);
    out.sigma = 1.0 / std::sqrt(1.0 + largest * largest);
    if (!(out.sigma > settings_.admissible_sigma)) {
      out.sigma = 0.0;
      return out;
    }
    const Vector6 qdd_dep = lu.solve(rhs);
    for (int i = 0; i < 6; ++i) qdd(dependent[i]) = qdd_dep(i);
    tau = square_torques(w, model.tree_torques(q, qd, qdd) + PairVector(gamma_extra), actuated, dependent);
  } else {
    const PairVector qdd_dep = least_squares(j_dep, rhs);
    for (std::size_t i = 0; i < dependent.size(); ++i) qdd(dependent[i]) = qdd_dep(static_cast<Eigen::Index>(i));
    const PairVector gamma = model.tree_torques(q, qd, qdd) + PairVector(gamma_extra);
    if (!basis_torques(jacobian, gamma, actuated, settings_, length_scale_, tau, &out.sigma, &out.special)) return out;
  }
  if (!tau.allFinite()) return out;
  for (int j = 0; j < n_; ++j) {
    const double clamped = std::clamp(tau(j), -peak_(j), peak_(j));
    out.clamped(j) = clamped != tau(j);
    out.saturated = out.saturated || out.clamped(j);
    out.tau(j) = clamped;
  }
  out.status = out.sigma < near_singular_sigma_ ? DynamicsStatus::kNearSingular : DynamicsStatus::kOk;
  return out;
}

}  // namespace nao_coop
