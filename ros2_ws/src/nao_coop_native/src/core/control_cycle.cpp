// See control_cycle.hpp; the reference is control.computed_torque.
#include "control_cycle.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>
#include <pinocchio/algorithm/rnea.hpp>

#include "closure_model.hpp"
#include "dynamics.hpp"

namespace nao_coop {

ControlOutcome ControlCycle::cycle(const Vector10 & q, const Vector10 & qd, const Vector10 & q_ref,
                                   const Vector10 & qd_ref, const Vector10 & qdd_ref, const Scheme & scheme, double kp,
                                   double kd, const Vector10 & peak, double near_singular_sigma,
                                   const Vector10 & gamma_extra) {
  ControlOutcome out;
  Vector4 error, qdd_cmd, qd_act;
  for (int i = 0; i < kActuated; ++i) {
    const int j = scheme.act[i];
    error(i) = q_ref(j) - q(j);
    qdd_cmd(i) = qdd_ref(j) + kd * (qd_ref(j) - qd(j)) + kp * error(i);
    qd_act(i) = qd(j);
  }
  out.tracking_error = error.norm();
  // one Jacobian, one LU and one sigma for the rates and the CLIDM (the reference takes three)
  const Matrix6x10 constraint = closure_.constraint_jacobian(q);
  out.sigma = closure_.dependent_sigma(constraint, scheme);
  Matrix6 dep;
  Matrix6x4 act;
  split(constraint, scheme, dep, act);
  Eigen::PartialPivLU<Matrix6> lu;
  if (out.sigma < closure_.singular_sigma() || !lu_factor(dep, lu)) {
    out.status = DynamicsStatus::kSingular;
    return out;
  }
  const Matrix6x4 w = -lu.solve(act);
  // measured dependent rates are replaced by those the closure implies (consistent state)
  Vector10 qd_closed, qdd;
  const Vector6 qd_dep = w * qd_act;
  for (int i = 0; i < kActuated; ++i) qd_closed(scheme.act[i]) = qd_act(i);
  for (int i = 0; i < kDependent; ++i) qd_closed(scheme.dep[i]) = qd_dep(i);
  const Vector6 qdd_dep = lu.solve(-(act * qdd_cmd + closure_.drift(q, qd_closed)));
  for (int i = 0; i < kActuated; ++i) qdd(scheme.act[i]) = qdd_cmd(i);
  for (int i = 0; i < kDependent; ++i) qdd(scheme.dep[i]) = qdd_dep(i);
  const Vector10 gamma =
      pinocchio::rnea(closure_.model(), closure_.data(), VectorRef(q), VectorRef(qd_closed), VectorRef(qdd)) +
      gamma_extra;
  Vector10 tau;
  closed_loop_torques(gamma, w, scheme, qd_closed, 0.0, 0.0, tau);
  for (int j = 0; j < kJoints; ++j) {
    out.saturated[j] = std::abs(tau(j)) > peak(j);
    out.tau(j) = std::min(std::max(tau(j), -peak(j)), peak(j));
  }
  out.status = out.sigma < near_singular_sigma ? DynamicsStatus::kNearSingular : DynamicsStatus::kOk;
  return out;
}

}  // namespace nao_coop
