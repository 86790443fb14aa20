// The closed two-arm chain's dynamics in compiled code: CLIDM, direct dynamics, the study's
// per-path evaluation and the per-cycle functions of the nodes. It is a Closure
// (nao_coop_kinematics' src/closure.hpp: closure and rates), extended.
//
// It follows the Python reference (nao_coop_dynamics.clidm, direct, trajectory, control)
// step by step, so that both give the same numbers to rounding; tests/dynamics/test_kernel.py
// holds them together.
#pragma once

#include <array>
#include <limits>
#include <memory>
#include <string>

#include "closure.hpp"

namespace nao_coop {

// CLIDM / control status, as ClidmResult.status.
enum DynamicsStatus { kDynamicsOk = 0, kDynamicsNearSingular = 1, kDynamicsSingular = 2 };
// Path status, as PathResult.status.
enum PathStatus { kPathOk = 0, kPathClosureFailure = 1, kPathBranchJump = 2 };

struct BodyInertia {
  double mass = 0.0;
  Eigen::Vector3d lever = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotational = Eigen::Matrix3d::Zero();
};

// The redundant study's per-sample arrays on a minimal scheme's regular path (one row per
// sample, row-major matrices flattened): N = [I; W] (10x4) in the scheme's coordinates and,
// with the internal wrench, w_int = offset - P S_A^T tau (internal_wrench.internal_wrench_map,
// P the cut-to-left-hand map, 6x10).
struct RedundantPathArrays {
  RowMatrix basis;     // (n, 40)
  RowMatrix offset;    // (n, 6), when asked for
  RowMatrix left_map;  // (n, 60), when asked for
};

struct PathSettings {
  double t_final;
  int samples;
  double viscous = 0.0, coulomb = 0.0;
  double near_singular_sigma = 1e-3;
  double branch_jump = 0.2;
  Vector10 lower, upper, peak, nominal, speed;
  bool keep_samples = false;
  // also the redundant study's arrays (RedundantPathArrays) of this path, from the same
  // per-sample work (J_s, W, the RNEA); with the internal model when with_internal
  bool keep_redundant = false, with_internal = false;
  BodyInertia object;  // the grasped object (zero: massless), for the internal model
};

struct PathOutcome {
  int status = kPathOk;
  int failed_sample = -1;     // where a closure failure or a jump happened
  double jump = 0.0;          // its size (rad), for a jump
  bool end_on_other_branch = false;
  bool near_singular = false, out_of_range = false;
  double min_sigma = std::numeric_limits<double>::quiet_NaN();
  double eta = std::numeric_limits<double>::quiet_NaN();
  bool peak_exceeded = false, nominal_exceeded = false, speed_exceeded = false;
  double max_torque_ratio = std::numeric_limits<double>::quiet_NaN();
  Eigen::MatrixXd q, qd, qdd, tau;  // (samples, 10), filled when keep_samples
  RedundantPathArrays redundant;    // filled when keep_redundant
};

struct ControlOutcome {
  Vector10 tau;
  std::array<bool, kJoints> saturated;
  double tracking_error;
  int status;
  double sigma;
};

// A rigid body's inertia: mass, centre of mass and rotational inertia about it (pin.Inertia's).
struct KktOutcome {
  Vector10 qdd;
  Vector6 constraint_force;
};

// The interface; chain.cpp holds the implementation, on closure_impl.hpp's.
class Chain : public virtual Closure {
 public:
  virtual int nv() const = 0;
  virtual int nframes() const = 0;
  virtual void inertia(int joint, double & mass, Eigen::Vector3d & lever, Eigen::Matrix3d & rotational) const = 0;

  // ---- CLIDM (eq. 44-47) at a closed state of all 10 joints
  virtual int clidm(const Vector10 & q, const Vector10 & qd, const Vector10 & qdd, const Scheme & scheme,
                    double viscous, double coulomb, double near_singular_sigma, Vector10 & tau, Vector10 & gamma,
                    double & sigma) = 0;

  // ---- the study's per-path evaluation (reference: trajectory.PathEvaluator.evaluate)
  virtual PathOutcome evaluate_path(const Vector10 & q_start, const Vector10 & q_end, const Scheme & scheme,
                                    const PathSettings & settings) = 0;

  // ---- the redundant study's arrays (reference: redundant_study.path_arrays). object: the
  // grasped object's inertia in the frame of frame_11's joint; nullptr: massless.
  virtual RedundantPathArrays redundant_path_arrays(const RowMatrix & q, const RowMatrix & qd, const RowMatrix & qdd,
                                                    const Scheme & scheme, bool with_internal,
                                                    const BodyInertia * object) = 0;

  // ---- one control cycle (reference: control.computed_torque)
  virtual ControlOutcome control_cycle(const Vector10 & q, const Vector10 & qd, const Vector10 & q_ref,
                                       const Vector10 & qd_ref, const Vector10 & qdd_ref, const Scheme & scheme,
                                       double kp, double kd, const Vector10 & peak, double near_singular_sigma) = 0;

  // ---- direct dynamics (reference: direct.ClosedChainDynamics)
  virtual KktOutcome kkt(const Vector10 & q, const Vector10 & qd, const Vector10 & tau,
                         const std::array<bool, kJoints> & passive, double viscous, double coulomb) = 0;
  // The same accelerations by Pinocchio's closed-loop algorithm (constraintDynamics with a 6-D
  // rigid constraint frame 10 = frame 11, proximal iterations to convergence): the KKT's to
  // rounding at a closed state; measured against it in bench/bench_kernel.py.
  virtual Vector10 constrained_accelerations(const Vector10 & q, const Vector10 & qd, const Vector10 & tau,
                                             const std::array<bool, kJoints> & passive, double viscous,
                                             double coulomb) = 0;
  virtual void project(Vector10 & q, Vector10 & qd, double & residual, double tol, int max_iterations) = 0;
  virtual double step(Vector10 & q, Vector10 & qd, const Vector10 & tau, double dt,
                      const std::array<bool, kJoints> & passive, double viscous, double coulomb) = 0;

  // For the agreement tests of the two models.
  virtual Vector10 rnea(const Vector10 & q, const Vector10 & qd, const Vector10 & qdd) = 0;
  virtual Eigen::Matrix4d frame_placement(const Vector10 & q, const std::string & frame) = 0;
};

// model_text: pin.Model.saveToString() of a grasped model (it has frames frame_10, frame_11).
std::unique_ptr<Chain> make_chain(const std::string & model_text, const std::string & frame_10,
                                  const std::string & frame_11, double length_scale, double singular_sigma);

}  // namespace nao_coop
