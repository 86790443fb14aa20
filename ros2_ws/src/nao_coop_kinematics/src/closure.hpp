// The loop closure of the two-arm chain in compiled code: positions (eq. 2), rates and
// accelerations (eq. 9-11), the singularity measure, and the closure along a whole path.
//
// It follows the Python reference (nao_coop_kinematics.closure) step by step, so that both
// give the same numbers to rounding; tests/kinematics/test_closure_kernel.py holds them
// together. This header does not include Pinocchio: only the .cpp files that need it
// compile Pinocchio's headers (closure_impl.hpp). nao_coop_dynamics builds its own kernel
// on this one (it compiles closure.cpp too, from this package's installed share/ folder).
#pragma once

#include <array>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace nao_coop {

constexpr int kJoints = 10;
constexpr int kActuated = 4;
constexpr int kDependent = 6;

using Vector10 = Eigen::Matrix<double, kJoints, 1>;
using Vector6 = Eigen::Matrix<double, 6, 1>;
using Vector4 = Eigen::Matrix<double, kActuated, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Matrix6x10 = Eigen::Matrix<double, 6, kJoints>;
using Matrix6x4 = Eigen::Matrix<double, 6, kActuated>;
using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Closure status, as closure.ClosureStatus.
enum ClosureStatus { kClosureOk = 0, kClosureSingular = 1, kClosureUnreachable = 2 };

// An actuation scheme: the 4 actuated and the 6 dependent joints, 0-based, increasing.
struct Scheme {
  std::array<int, kActuated> act;
  std::array<int, kDependent> dep;
};

Scheme make_scheme(const std::vector<int> & actuated);

struct ClosureSolution {
  Vector10 q;
  double residual;
  int iterations;
  int status;
  double sigma;
};

// The closure along a path of actuated positions, one row per sample (reference.plan_path's
// loop without its checks): positions, and the rates when asked for.
struct PathClosure {
  RowMatrix q, qd, qdd;          // (samples, 10); qd, qdd only with rates, NaN after a failure
  Eigen::VectorXd residual, sigma;
  Eigen::VectorXi iterations, status;
  int solved = 0;                // samples solved before the first failure (all when none)
};

// The interface; closure_impl.hpp holds the implementation (Pinocchio's model and data).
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
  // eq. 9-11; false at a singularity of J_s,dep (sigma below singular_sigma)
  virtual bool rates(const Vector10 & q, const Scheme & scheme, const Vector4 & qd_act, const Vector4 & qdd_act,
                     Vector10 & qd, Vector10 & qdd, double & sigma) = 0;
  // The kinematics node's cycle: dependent positions by closure, then all rates (NaN unless ok).
  virtual ClosureSolution closure_state(const Scheme & scheme, const Vector4 & q_act, const Vector4 & qd_act,
                                        const Vector10 & q_warm, double tol, int max_iterations,
                                        Vector10 & qd) = 0;
};

// model_text: pin.Model.saveToString() of a grasped model (it has frames frame_10, frame_11).
std::unique_ptr<Closure> make_closure(const std::string & model_text, const std::string & frame_10,
                                      const std::string & frame_11, double length_scale, double singular_sigma);

}  // namespace nao_coop
