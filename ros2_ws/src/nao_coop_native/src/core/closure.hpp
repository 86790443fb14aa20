// The loop closure of the two-arm chain in compiled code: positions (eq. 2), rates and
// accelerations (eq. 9-11), the singularity measure, and the closure along a whole path.
//
// It follows the Python reference (nao_coop_kinematics.closure.closure) step by step, so that
// both give the same numbers to rounding; tests/kinematics/test_closure_kernel.py holds them
// together. This header does not include Pinocchio: only the .cpp files that need it compile
// Pinocchio's headers (closure_model.hpp).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "types.hpp"

namespace nao_coop {

// A position solve: all 10 positions, the residual (norm of log6), the Newton / LM steps
// taken, the status and sigma (smallest singular value of J_s,dep) at the solution.
struct ClosureSolution {
  Vector10 q;
  double residual = 0.0;
  int iterations = 0;
  ClosureStatus status = ClosureStatus::kUnreachable;
  double sigma = 0.0;
};

// The kinematics node's cycle: a position solve, then all 10 rates (NaN unless ok).
struct ClosureState {
  ClosureSolution solution;
  Vector10 qd;
};

// All rates and accelerations by closure (eq. 9-11); ok false at a singularity of J_s,dep.
struct ClosureRates {
  bool ok = false;
  Vector10 qd, qdd;
  double sigma = 0.0;
};

// The closure along a path of actuated positions, one row per sample (reference.plan_path's
// loop without its checks): positions, and the rates when asked for.
struct PathClosure {
  RowMatrix q, qd, qdd;  // (samples, 10); qd, qdd only with rates (else empty), NaN after a failure
  Eigen::VectorXd residual, sigma;
  Eigen::VectorXi iterations;
  std::vector<ClosureStatus> status;
  int solved = 0;  // samples solved before the first failure (all when none)
};

// The interface; closure_model.hpp holds the implementation (Pinocchio's model and data).
class Closure {
 public:
  virtual ~Closure() = default;
  virtual Vector6 closure_error(const Vector10 & q) = 0;
  virtual Matrix6x10 constraint_jacobian(const Vector10 & q) = 0;
  virtual Vector6 drift(const Vector10 & q, const Vector10 & qd) = 0;
  virtual double dependent_sigma(const Matrix6x10 & constraint, const Scheme & scheme) const = 0;
  virtual ClosureSolution solve_positions(const Scheme & scheme, const Vector4 & q_act, const Vector10 & q_warm,
                                          double tol, int max_iterations) = 0;
  // q_act (samples, 4), and qd_act, qdd_act when with_rates, at a constant step dt. The warm
  // start of a sample is the last solution moved by its rates (q + qd dt + qdd dt^2 / 2, the
  // study's predictor) with rates, or extrapolated from the last two solutions without. The
  // path stops at the first sample that is not ok (unreachable; singular too with rates).
  virtual PathClosure solve_path(const Scheme & scheme, const RowMatrix & q_act, const RowMatrix & qd_act,
                                 const RowMatrix & qdd_act, bool with_rates, const Vector10 & q_start, double dt,
                                 double tol, int max_iterations) = 0;
  // eq. 9-11; not ok at a singularity of J_s,dep (sigma below singular_sigma)
  virtual ClosureRates rates(const Vector10 & q, const Scheme & scheme, const Vector4 & qd_act,
                             const Vector4 & qdd_act) = 0;
  // The kinematics node's cycle: dependent positions by closure, then all rates (NaN unless ok).
  virtual ClosureState closure_state(const Scheme & scheme, const Vector4 & q_act, const Vector4 & qd_act,
                                     const Vector10 & q_warm, double tol, int max_iterations) = 0;
};

// model_text: pin.Model.saveToString() of a grasped model (it has frames frame_10, frame_11).
std::unique_ptr<Closure> make_closure(const std::string & model_text, const std::string & frame_10,
                                      const std::string & frame_11, double length_scale, double singular_sigma);

}  // namespace nao_coop
