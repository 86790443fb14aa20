// The closed chain's inverse and direct dynamics (reference: nao_coop_dynamics.model.clidm and
// .direct): CLIDM (eq. 44-47), the KKT direct dynamics and the tree's RNEA for the agreement
// tests. Pinocchio's constraintDynamics is not compiled here: its instantiation alone cost 57 s
// of CPU in this unit; bench/bench_kernel.py calls it from Python instead. It works in the closure's
// workspace (closure_model.hpp), which it holds by reference. No Pinocchio in this header.
#pragma once

#include <string>

#include "types.hpp"

namespace nao_coop {

class ClosureModel;

// CLIDM at one state: the actuated torques (NaN when singular), the tree's Gamma, status, sigma.
struct ClidmOutcome {
  Vector10 tau, gamma;
  DynamicsStatus status = DynamicsStatus::kSingular;
  double sigma = 0.0;
};

// The CLIDM at every sample of a path: one row (or entry) per sample.
struct ClidmPath {
  RowMatrix tau;  // (samples, 10)
  std::vector<DynamicsStatus> status;
  Eigen::VectorXd sigma;
};

// The KKT direct dynamics: the 10 accelerations and the constraint wrench on frame 10 (world axes).
struct KktOutcome {
  Vector10 qdd;
  Vector6 constraint_force;
};

// tau_act = Gamma_act + W^T (Gamma_dep + f(qd_dep)) (clidm.closed_loop_torques); zero elsewhere.
void closed_loop_torques(const Vector10 & gamma, const Matrix6x4 & w, const Scheme & scheme, const Vector10 & qd,
                         double viscous, double coulomb, Vector10 & tau);

class Dynamics {
 public:
  explicit Dynamics(ClosureModel & closure);
  Dynamics(const Dynamics &) = delete;
  Dynamics & operator=(const Dynamics &) = delete;

  int nv() const;
  int nframes() const;
  BodyInertia inertia(int joint) const;

  // CLIDM (eq. 44-47) at a closed state of all 10 joints (ClosedLoopDynamics.inverse).
  ClidmOutcome clidm(const Vector10 & q, const Vector10 & qd, const Vector10 & qdd, const Scheme & scheme,
                     double viscous, double coulomb, double near_singular_sigma);
  // The direct dynamics (direct.ClosedChainDynamics.accelerations), passive joints with friction.
  KktOutcome kkt(const Vector10 & q, const Vector10 & qd, const Vector10 & tau, const JointMask & passive,
                 double viscous, double coulomb);
  // For the agreement tests of the two models.
  Vector10 rnea(const Vector10 & q, const Vector10 & qd, const Vector10 & qdd);
  Eigen::Matrix4d frame_placement(const Vector10 & q, const std::string & frame);

 private:
  ClosureModel & closure_;
};

}  // namespace nao_coop
