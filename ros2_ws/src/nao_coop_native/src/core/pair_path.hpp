// One path of the study of any described pair, compiled at run-time sizes (reference:
// nao_coop_dynamics.study.pair_trajectory.evaluate, with nao_coop_kinematics.closure.pair_closure
// and nao_coop_dynamics.model.pair_dynamics). N joints up to kMaxPairJoints, any mobility m.
// The Eigen types have a fixed maximum size: the workspace is allocated once, with the kernel.
// No Pinocchio in this header.
#pragma once

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "pair_types.hpp"

namespace nao_coop {

struct PairPathSettings : PairClidmSettings {
  double branch_jump = 0.2;      // [rad] a larger step of a joint between samples: another branch
  double end_tolerance = 1e-6;   // [rad] the path's end against q_end
  double range_tolerance = 1e-9;  // [rad] out of range by more than rounding
  double closure_tolerance = 1e-12;
  int max_iterations = 50;
  double max_step = 0.5;         // [rad] a Newton step's largest joint change
  double regular_sigma = 1e-7;   // J_c,D (scaled) below this is singular (the closure)
  bool keep_samples = false;
};

struct PairPathOutcome {
  PathStatus status = PathStatus::kOk;
  int failed_sample = -1;
  bool out_of_range = false;
  double eta = std::numeric_limits<double>::quiet_NaN();
  double peak_ratio = std::numeric_limits<double>::quiet_NaN();  // max |tau_j| / peak_j, ok paths
  RowMatrix q, qd, qdd, tau;  // (samples, N) when keep_samples (rows past a failure: NaN)
};

class PairModel;  // Pinocchio's model and data (pair_model.hpp)

class PairPath {
 public:
  // model_text: pin.Model.saveToString() of the pair with its object and grasp; q_index and
  // v_index: each joint's entry in Pinocchio's q and v (description order); the frames: the
  // second tip and the grasp frame on the first; neutral: Pinocchio's neutral q; weights: eta's
  // w_j (eta = integral of sum_j w_j tau_j^2 dt; ones: eq. 48).
  PairPath(const std::string & model_text, const std::vector<int> & q_index, const std::vector<int> & v_index,
           int second_tip_frame, int grasp_frame, const Eigen::VectorXd & neutral, double length_scale,
           const Eigen::VectorXd & lower, const Eigen::VectorXd & upper, const Eigen::VectorXd & peak,
           const Eigen::VectorXd & weights);
  ~PairPath();

  int joints() const { return n_; }
  // The path from q_start to q_end under ``actuated`` (sorted, distinct); profile: (samples, 4),
  // the columns t, r, rd, rdd of the quintic (reference.quintic).
  PairPathOutcome evaluate(const Eigen::VectorXd & q_start, const Eigen::VectorXd & q_end,
                           const std::vector<int> & actuated, const RowMatrix & profile,
                           const PairPathSettings & settings);
  // The CLIDM alone at given closed states (samples, N) under ``actuated``, m joints (the
  // mobility, N - rank J_c): tau (samples, N), zero off A; a row of NaN where N_A is singular or
  // J_c's rank is not N - m there (a special configuration, or a set of another size). The
  // study's own torques, for the benchmark against Pinocchio's floor and the tests against
  // PairDynamics.inverse.
  RowMatrix inverse_path(const RowMatrix & q, const RowMatrix & qd, const RowMatrix & qdd,
                         const std::vector<int> & actuated, const PairPathSettings & settings);

 private:
  int n_;
  double length_scale_;
  PairVector lower_, upper_, peak_, weights_;
  std::unique_ptr<PairModel> model_;
};

}  // namespace nao_coop
