// The controller's cycle of any described pair, compiled at run-time sizes (reference:
// nao_coop_dynamics.control.pair_computed_torque.PairComputedTorque.command): the commanded
// accelerations of the actuated joints, the dependent ones by closure at the measured state, and
// the CLIDM's torques there, clamped at the peaks. One call per cycle; its workspace has a fixed
// maximum size (the binding's conversions of the call's arrays and the joint lists allocate).
// No Pinocchio in this header.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "pair_types.hpp"

namespace nao_coop {

struct PairCommandOutcome {
  PairVector tau;  // every joint's torque [N m], zero off the actuated set, clamped; zero unless finite
  bool saturated = false;  // a clamp acted
  PairMask clamped;  // which joints the clamp cut
  double tracking_error = 0.0;  // |q_ref - q| over the actuated joints [rad], whatever the outcome
  DynamicsStatus status = DynamicsStatus::kOk;  // kSingular: N_A (or J_c,D) singular, tau zero
  bool special = false;  // J_c's rank is not N - m here (the general route): tau zero, status kSingular
  double sigma = 0.0;  // N_A's smallest singular value (an orthonormal basis'), 0 where singular
};

class PairModel;

class PairControlCycle {
 public:
  // The arguments as PairPath's (pair_path.hpp), each joint's peak torque, and the CLIDM's sigma
  // levels (the Python cores': pair_census.ADMISSIBLE_SIGMA, clidm.NEAR_SINGULAR_SIGMA).
  PairControlCycle(const std::string & model_text, const std::vector<int> & q_index, const std::vector<int> & v_index,
                   int second_tip_frame, int grasp_frame, const Eigen::VectorXd & neutral, double length_scale,
                   const Eigen::VectorXd & peak, double admissible_sigma, double near_singular_sigma);
  ~PairControlCycle();

  int joints() const { return n_; }
  // qdd_A = qdd_ref,A + kd (qd_ref,A - qd_A) + kp (q_ref,A - q_A) + accel_extra_A (an integral's
  // Ki z); J_c,D qdd_D = -(J_c,A qdd_A + Jdot qd) at the measured (q, qd); tau from the CLIDM with
  // Gamma + gamma_extra (the friction fed forward). ``actuated``: an m-joint scheme, increasing.
  PairCommandOutcome command(const Eigen::VectorXd & q, const Eigen::VectorXd & qd, const Eigen::VectorXd & q_ref,
                             const Eigen::VectorXd & qd_ref, const Eigen::VectorXd & qdd_ref,
                             const std::vector<int> & actuated, double kp, double kd, const Eigen::VectorXd & accel_extra,
                             const Eigen::VectorXd & gamma_extra);

 private:
  int n_;
  double length_scale_, near_singular_sigma_;
  PairVector peak_;
  PairClidmSettings settings_;
  std::unique_ptr<PairModel> model_;
};

}  // namespace nao_coop
