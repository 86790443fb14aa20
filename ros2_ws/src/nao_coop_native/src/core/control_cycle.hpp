// One cycle of the controller's numerics (reference: nao_coop_dynamics.control.control
// computed_torque): the closure's rates at the measured state, the CLIDM of the commanded
// accelerations, the torques clamped at the peak. It works in the closure's workspace
// (closure_model.hpp), which it holds by reference. No Pinocchio in this header.
#pragma once

#include "types.hpp"

namespace nao_coop {

class ClosureModel;

// tau (zero on passive joints, clamped at the peak torque; zero when singular), which joints
// saturated, |q_ref - q| over the actuated joints (rad), the status and sigma of J_s,dep.
struct ControlOutcome {
  Vector10 tau = Vector10::Zero();
  JointMask saturated{};
  double tracking_error = 0.0;
  DynamicsStatus status = DynamicsStatus::kSingular;
  double sigma = 0.0;
};

class ControlCycle {
 public:
  explicit ControlCycle(ClosureModel & closure) : closure_(closure) {}

  // qdd_cmd = qdd_ref + kd (qd_ref - qd) + kp (q_ref - q) on the actuated joints; the measured
  // dependent rates are replaced by those the closure implies. gamma_extra is added to the
  // tree's torques before the projection (a friction feed-forward: a passive joint's share
  // reaches the motors through W^T).
  ControlOutcome cycle(const Vector10 & q, const Vector10 & qd, const Vector10 & q_ref, const Vector10 & qd_ref,
                       const Vector10 & qdd_ref, const Scheme & scheme, double kp, double kd, const Vector10 & peak,
                       double near_singular_sigma, const Vector10 & gamma_extra);

 private:
  ClosureModel & closure_;
};

}  // namespace nao_coop
