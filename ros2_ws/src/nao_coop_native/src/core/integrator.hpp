// The direct-dynamics integrator (reference: nao_coop_dynamics.model.direct
// ClosedChainDynamics.step and project): RK4 under constant torques on the KKT accelerations,
// each step projected back onto the closure. No Pinocchio in this header.
#pragma once

#include "types.hpp"

namespace nao_coop {

class ClosureModel;
class Dynamics;

// A state on the closure: positions, rates and the closure residual (norm of log6) at q.
struct ProjectedState {
  Vector10 q, qd;
  double residual = 0.0;
};

class Integrator {
 public:
  Integrator(ClosureModel & closure, Dynamics & dynamics) : closure_(closure), dynamics_(dynamics) {}

  // The closest closed state: Gauss-Newton on the positions (until the error is below tol, at
  // most max_iterations steps), then the rates projected on the constraint's null space.
  ProjectedState project(const Vector10 & q, const Vector10 & qd, double tol, int max_iterations);
  // ``steps`` RK4 steps of length dt under constant tau, each projected (tol 1e-13, 10 steps).
  ProjectedState step(const Vector10 & q, const Vector10 & qd, const Vector10 & tau, double dt, int steps,
                      const JointMask & passive, double viscous, double coulomb);

 private:
  ClosureModel & closure_;
  Dynamics & dynamics_;
};

}  // namespace nao_coop
