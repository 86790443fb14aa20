// See integrator.hpp; the reference is direct.ClosedChainDynamics.
#include "integrator.hpp"

#include <Eigen/LU>

#include "closure_model.hpp"
#include "dynamics.hpp"

namespace nao_coop {

ProjectedState Integrator::project(const Vector10 & q_in, const Vector10 & qd_in, double tol, int max_iterations) {
  ProjectedState out{q_in, qd_in, 0.0};
  Vector10 & q = out.q;
  for (int i = 0; i < max_iterations; ++i) {
    const Vector6 e = closure_.closure_error(q);
    if (e.norm() < tol) break;
    const Matrix6x10 constraint = closure_.constraint_at_current();
    q -= constraint.transpose() * (constraint * constraint.transpose()).partialPivLu().solve(closure_.world_error());
  }
  out.residual = closure_.closure_error(q).norm();
  const Matrix6x10 constraint = closure_.constraint_at_current();
  out.qd -= constraint.transpose() * (constraint * constraint.transpose()).partialPivLu().solve(constraint * out.qd);
  return out;
}

ProjectedState Integrator::step(const Vector10 & q_in, const Vector10 & qd_in, const Vector10 & tau, double dt,
                                int steps, const JointMask & passive, double viscous, double coulomb) {
  // The KKT, not constraintDynamics: both agree to rounding on the closed manifold and cost the
  // same here (bench/bench_kernel.py), but RK4's inner stages are off it by O(dt^2), where
  // Pinocchio's 6-D contact (relative acceleration in frame 10's axes) and the KKT's
  // J_s qdd + drift = 0 (world axes) differ; the KKT is the reference's (direct.py).
  auto acceleration = [&](const Vector10 & qk, const Vector10 & vk) {
    return dynamics_.kkt(qk, vk, tau, passive, viscous, coulomb).qdd;
  };
  ProjectedState state{q_in, qd_in, 0.0};
  for (int i = 0; i < steps; ++i) {
    const Vector10 & q = state.q;
    const Vector10 & qd = state.qd;
    const Vector10 k1q = qd, k1v = acceleration(q, qd);
    const Vector10 k2q = qd + 0.5 * dt * k1v, k2v = acceleration(q + 0.5 * dt * k1q, k2q);
    const Vector10 k3q = qd + 0.5 * dt * k2v, k3v = acceleration(q + 0.5 * dt * k2q, k3q);
    const Vector10 k4q = qd + dt * k3v, k4v = acceleration(q + dt * k3q, k4q);
    state = project(q + dt / 6.0 * (k1q + 2 * k2q + 2 * k3q + k4q), qd + dt / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v),
                    1e-13, 10);
  }
  return state;
}

}  // namespace nao_coop
