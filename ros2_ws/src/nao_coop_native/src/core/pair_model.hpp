// Pinocchio's model of a described pair with its maps and workspace, and the CLIDM's two routes
// (square: six dependent joints; general: the SVD's motion basis), shared by the study's path
// (pair_path.cpp) and the controller's cycle (pair_control.cpp). Each step names the Python
// reference it follows.
#pragma once

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/spatial.hpp>

#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>

#include "closure_model.hpp"  // load_model, lu_factor, smallest_singular_value
#include "pair_types.hpp"

namespace nao_coop {

// pair_census.numeric_rank: the rank at the largest gap of the descending singular values
inline int numeric_rank(const Eigen::VectorXd & sigmas, double tolerance, double gap) {
  if (sigmas.size() == 0 || sigmas(0) <= 0.0) return 0;
  int rank = 0;
  for (Eigen::Index i = 0; i < sigmas.size(); ++i) rank += sigmas(i) > tolerance * sigmas(0);
  for (Eigen::Index i = 0; i + 1 < sigmas.size(); ++i) {
    if (sigmas(i) / std::max(sigmas(i + 1), 1e-300) >= gap) return std::min(rank, static_cast<int>(i) + 1);
  }
  return rank;
}

inline DependentBlock columns(const PairJacobian & jacobian, const std::vector<int> & which) {
  DependentBlock out(6, static_cast<Eigen::Index>(which.size()));
  for (std::size_t i = 0; i < which.size(); ++i) out.col(static_cast<Eigen::Index>(i)) = jacobian.col(which[i]);
  return out;
}

// numpy's lstsq: the least-squares solution. Where J_c,D has full column rank (the closure checked
// its sigma) a pivoted QR gives the same vector as lstsq's SVD; where it has not, N_A is singular
// too and the control cycle commands no torque, so the vector is not used
inline PairVector least_squares(const DependentBlock & matrix, const Vector6 & rhs) {
  return Eigen::ColPivHouseholderQR<DependentBlock>(matrix).solve(rhs);
}

// sigma_min(block) >= threshold (PairClosure.dependent_sigma's test). Square: first the cheap
// certificate sigma_min >= 1 / ||block^-1||_F from the LU, the exact value only where it fails.
inline bool regular(const DependentBlock & block, bool square, double threshold) {
  if (square) {
    const Matrix6 matrix(block);
    Eigen::PartialPivLU<Matrix6> lu;
    if (lu_factor(matrix, lu) && lu.inverse().norm() * threshold < 1.0) return true;
    return smallest_singular_value(matrix) >= threshold;
  }
  return Eigen::JacobiSVD<DependentBlock>(block).singularValues().minCoeff() >= threshold;
}

// sigma_min of the orthonormal basis' N_A is 1 / sqrt(1 + sigma_max(W)^2): far from the
// threshold when even W's Frobenius norm (>= sigma_max) is small
inline bool admissible_w(const DependentBlock & w, double threshold) {
  const double frobenius = w.norm();
  if (!std::isfinite(frobenius)) return false;
  if (frobenius * threshold <= 0.1) return true;
  const double largest = Eigen::JacobiSVD<DependentBlock>(w).singularValues()(0);
  return 1.0 / std::sqrt(1.0 + largest * largest) > threshold;
}

// Pinocchio's model and data with the pair's maps and the workspace of one path.
class PairModel {
 public:
  PairModel(const std::string & text, const std::vector<int> & q_index, const std::vector<int> & v_index,
            int second, int grasp, const Eigen::VectorXd & neutral)
      : q_index_(q_index), v_index_(v_index), second_(second), grasp_(grasp) {
    load_model(text, model_);
    data_ = pinocchio::Data(model_);
    if (neutral.size() != model_.nq) throw std::invalid_argument("neutral: expected the model's nq values");
    for (int i : q_index) {
      if (i < 0 || i >= model_.nq) throw std::invalid_argument("q_index: an entry outside the model's q");
    }
    for (int i : v_index) {
      if (i < 0 || i >= model_.nv) throw std::invalid_argument("v_index: an entry outside the model's v");
    }
    if (second < 0 || grasp < 0 || second >= static_cast<int>(model_.nframes) ||
        grasp >= static_cast<int>(model_.nframes)) {
      throw std::invalid_argument("the frames: an index outside the model's frames");
    }
    q_ = neutral;
    v_ = Eigen::VectorXd::Zero(model_.nv);
    a_ = Eigen::VectorXd::Zero(model_.nv);
    zero_ = Eigen::VectorXd::Zero(model_.nv);
    j_second_ = pinocchio::Data::Matrix6x::Zero(6, model_.nv);
    j_grasp_ = pinocchio::Data::Matrix6x::Zero(6, model_.nv);
  }

  void set_q(const PairVector & q) {
    for (std::size_t j = 0; j < q_index_.size(); ++j) q_(q_index_[j]) = q(static_cast<Eigen::Index>(j));
  }
  void set_velocity(const PairVector & values, Eigen::VectorXd & out) const {
    for (std::size_t j = 0; j < v_index_.size(); ++j) out(v_index_[j]) = values(static_cast<Eigen::Index>(j));
  }
  PairJacobian pick(const pinocchio::Data::Matrix6x & full) const {
    PairJacobian out(6, static_cast<Eigen::Index>(v_index_.size()));
    for (std::size_t j = 0; j < v_index_.size(); ++j) out.col(static_cast<Eigen::Index>(j)) = full.col(v_index_[j]);
    return out;
  }

  // Jacobians and placements at q (PairClosure.local_error, .jacobian)
  void update(const PairVector & q) {
    set_q(q);
    pinocchio::computeJointJacobians(model_, data_, q_);
    update_frames();
  }
  // only the two frames the closure reads (all of a model's frames cost as much as its joints)
  void update_frames() {
    pinocchio::updateFramePlacement(model_, data_, second_);
    pinocchio::updateFramePlacement(model_, data_, grasp_);
  }
  PairJacobian frame_jacobian(int frame, pinocchio::ReferenceFrame where) {
    pinocchio::Data::Matrix6x & out = frame == second_ ? j_second_ : j_grasp_;
    out.setZero();
    pinocchio::getFrameJacobian(model_, data_, frame, where, out);
    return pick(out);
  }
  // J_c = J_second - J_grasp, world axes at each frame's origin (PairClosure.jacobian)
  PairJacobian constraint() {
    return frame_jacobian(second_, pinocchio::LOCAL_WORLD_ALIGNED) - frame_jacobian(grasp_, pinocchio::LOCAL_WORLD_ALIGNED);
  }
  // log6 of the second tip in the grasp frame (PairClosure.local_error)
  Vector6 local_error() const { return pinocchio::log6(data_.oMf[grasp_].actInv(data_.oMf[second_])).toVector(); }
  // its exact Jacobian, Jlog6(M) (J_second - Ad(M^-1) J_grasp), both local
  void local_error_jacobian(PairJacobian & jacobian) {
    const pinocchio::SE3 relative = data_.oMf[grasp_].actInv(data_.oMf[second_]);
    Matrix6 jlog;
    pinocchio::Jlog6(relative, jlog);
    const PairJacobian second = frame_jacobian(second_, pinocchio::LOCAL);
    const PairJacobian grasp = frame_jacobian(grasp_, pinocchio::LOCAL);
    jacobian = jlog * (second - relative.inverse().toActionMatrix() * grasp);
  }
  // Jdot qd: the frames' relative classical acceleration at qdd = 0 (PairClosure.drift)
  Vector6 drift(const PairVector & q, const PairVector & qd) {
    set_q(q);
    set_velocity(qd, v_);
    pinocchio::forwardKinematics(model_, data_, q_, v_, zero_);
    update_frames();
    return pinocchio::getFrameClassicalAcceleration(model_, data_, second_, pinocchio::LOCAL_WORLD_ALIGNED).toVector() -
           pinocchio::getFrameClassicalAcceleration(model_, data_, grasp_, pinocchio::LOCAL_WORLD_ALIGNED).toVector();
  }
  // Gamma, the tree's RNEA, description order (PairDynamics.tree_torques)
  PairVector tree_torques(const PairVector & q, const PairVector & qd, const PairVector & qdd) {
    set_q(q);
    set_velocity(qd, v_);
    set_velocity(qdd, a_);
    pinocchio::rnea(model_, data_, q_, v_, a_);
    PairVector out(static_cast<Eigen::Index>(v_index_.size()));
    for (std::size_t j = 0; j < v_index_.size(); ++j) out(static_cast<Eigen::Index>(j)) = data_.tau(v_index_[j]);
    return out;
  }

 private:
  pinocchio::Model model_;
  pinocchio::Data data_;
  std::vector<int> q_index_, v_index_;
  int second_, grasp_;
  Eigen::VectorXd q_, v_, a_, zero_;
  pinocchio::Data::Matrix6x j_second_, j_grasp_;
};

// The square route's CLIDM: tau_A = Gamma_A + W^T Gamma_D (N = [I; W], qd_D = W qd_A), zero off A;
// gamma: the tree's torques (PairModel::tree_torques) and whatever else the motors overcome.
inline PairVector square_torques(const DependentBlock & w, const PairVector & gamma, const std::vector<int> & actuated,
                                 const std::vector<int> & dependent) {
  PairVector gamma_dep(6);
  for (int i = 0; i < 6; ++i) gamma_dep(i) = gamma(dependent[i]);
  const PairVector tau_act = w.transpose() * gamma_dep;
  PairVector tau = PairVector::Zero(gamma.size());
  for (std::size_t i = 0; i < actuated.size(); ++i) tau(actuated[i]) = gamma(actuated[i]) + tau_act(static_cast<Eigen::Index>(i));
  return tau;
}

// The general route: the CLIDM through the SVD's motion basis, N_A^T tau_A = N^T Gamma
// (PairDynamics.inverse); false at a special configuration (``special`` set, when given) or where
// N_A is singular; ``sigma``, when given: N_A's smallest singular value (0 where false).
inline bool basis_torques(const PairJacobian & jacobian, const PairVector & gamma, const std::vector<int> & actuated,
                          const PairClidmSettings & s, double length_scale, PairVector & tau, double * sigma = nullptr,
                          bool * special = nullptr) {
  const int n = static_cast<int>(gamma.size()), m = static_cast<int>(actuated.size());
  PairJacobian scaled = jacobian;
  scaled.topRows<3>() /= length_scale;
  const Eigen::JacobiSVD<PairJacobian> svd(scaled, Eigen::ComputeFullV);
  if (sigma != nullptr) *sigma = 0.0;
  if (numeric_rank(svd.singularValues(), s.rank_tolerance, s.rank_gap) != n - m) {
    if (special != nullptr) *special = true;
    return false;
  }
  const SquareBlock basis = svd.matrixV().rightCols(m);
  SquareBlock rows(m, m);
  for (int i = 0; i < m; ++i) rows.row(i) = basis.row(actuated[i]);
  const double smallest = Eigen::JacobiSVD<SquareBlock>(rows).singularValues().minCoeff();
  if (smallest <= s.admissible_sigma) return false;
  if (sigma != nullptr) *sigma = smallest;
  const PairVector tau_act = Eigen::PartialPivLU<SquareBlock>(rows.transpose()).solve(PairVector(basis.transpose() * gamma));
  tau = PairVector::Zero(n);
  for (int i = 0; i < m; ++i) tau(actuated[i]) = tau_act(i);
  return true;
}

// The joints off ``actuated`` (checked: distinct joints of the pair, increasing), increasing.
inline std::vector<int> dependent_joints(const std::vector<int> & actuated, int n) {
  std::vector<bool> is_actuated(n, false);
  for (std::size_t i = 0; i < actuated.size(); ++i) {
    const int j = actuated[i];
    if (j < 0 || j >= n || is_actuated[j] || (i > 0 && j < actuated[i - 1])) {
      throw std::invalid_argument("actuated: distinct joints of the pair, increasing");
    }
    is_actuated[j] = true;
  }
  std::vector<int> dependent;
  for (int j = 0; j < n; ++j) {
    if (!is_actuated[j]) dependent.push_back(j);
  }
  return dependent;
}

}  // namespace nao_coop
