// The study's per-path evaluation (reference: nao_coop_dynamics.study.trajectory
// PathEvaluator.evaluate_reference): the quintic of the actuated joints, the closure and rates
// at every sample, the CLIDM, eta (eq. 48) and the limits; and the redundant study's arrays
// (reference: redundant_study.path_arrays_reference). It works in the closure's workspace
// (closure_model.hpp), which it holds by reference. No Pinocchio in this header.
#pragma once

#include <limits>

#include "types.hpp"

namespace nao_coop {

class ClosureModel;

// The redundant study's per-sample arrays on a minimal scheme's regular path (one row per
// sample, row-major matrices flattened): N = [I; W] (10x4) in the scheme's coordinates and,
// with the internal wrench, w_int = offset - P S_A^T tau (internal_wrench.internal_wrench_map,
// P the cut-to-left-hand map, 6x10).
struct RedundantPathArrays {
  RowMatrix basis;     // (n, 40)
  RowMatrix offset;    // (n, 6), with the internal model (else empty)
  RowMatrix left_map;  // (n, 60), with the internal model (else empty)
};

struct PathSettings {
  double t_final = 1.0;
  int samples = 3;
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
  PathStatus status = PathStatus::kOk;
  int failed_sample = -1;  // where a closure failure or a jump happened
  double jump = 0.0;       // its size (rad), for a jump
  bool end_on_other_branch = false;
  bool near_singular = false, out_of_range = false;
  double min_sigma = std::numeric_limits<double>::quiet_NaN();
  double eta = std::numeric_limits<double>::quiet_NaN();
  bool peak_exceeded = false, nominal_exceeded = false, speed_exceeded = false;
  double max_torque_ratio = std::numeric_limits<double>::quiet_NaN();
  Eigen::MatrixXd q, qd, qdd, tau;  // (samples, 10) when keep_samples and the path is regular (else empty)
  RedundantPathArrays redundant;    // when keep_redundant and the path is regular (else empty)
};

class PathEvaluation {
 public:
  explicit PathEvaluation(ClosureModel & closure) : closure_(closure) {}

  // One path of the study from q_start to q_end (closed, 10 each) under scheme.
  PathOutcome evaluate_path(const Vector10 & q_start, const Vector10 & q_end, const Scheme & scheme,
                            const PathSettings & settings);
  // The redundant study's arrays at (samples, 10) closed states. object: the grasped object's
  // inertia in the frame of frame_11's joint; nullptr: massless.
  RedundantPathArrays redundant_path_arrays(const RowMatrix & q, const RowMatrix & qd, const RowMatrix & qdd,
                                            const Scheme & scheme, bool with_internal, const BodyInertia * object);

 private:
  ClosureModel & closure_;
};

}  // namespace nao_coop
