// See pair_path.hpp. Each step names the Python reference it follows; where this code takes
// another route to the same number (a QR where numpy's lstsq takes an SVD), it says so.
#include "pair_path.hpp"

#include <cmath>
#include <stdexcept>

#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/spatial.hpp>

#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>

#include "closure_model.hpp"  // load_model

namespace nao_coop {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
using DependentBlock = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxPairJoints>;
using SquareBlock = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxPairJoints, kMaxPairJoints>;

// pair_census.numeric_rank: the rank at the largest gap of the descending singular values
int numeric_rank(const Eigen::VectorXd & sigmas, double tolerance, double gap) {
  if (sigmas.size() == 0 || sigmas(0) <= 0.0) return 0;
  int rank = 0;
  for (Eigen::Index i = 0; i < sigmas.size(); ++i) rank += sigmas(i) > tolerance * sigmas(0);
  for (Eigen::Index i = 0; i + 1 < sigmas.size(); ++i) {
    if (sigmas(i) / std::max(sigmas(i + 1), 1e-300) >= gap) return std::min(rank, static_cast<int>(i) + 1);
  }
  return rank;
}

DependentBlock columns(const PairJacobian & jacobian, const std::vector<int> & which) {
  DependentBlock out(6, static_cast<Eigen::Index>(which.size()));
  for (std::size_t i = 0; i < which.size(); ++i) out.col(static_cast<Eigen::Index>(i)) = jacobian.col(which[i]);
  return out;
}

// numpy's lstsq: the least-squares solution; J_c,D has full column rank wherever it is called
// (the closure checked its sigma), so a pivoted QR gives the same vector as lstsq's SVD
PairVector least_squares(const DependentBlock & matrix, const Vector6 & rhs) {
  return Eigen::ColPivHouseholderQR<DependentBlock>(matrix).solve(rhs);
}

// sigma_min(block) >= threshold (PairClosure.dependent_sigma's test). Square: first the cheap
// certificate sigma_min >= 1 / ||block^-1||_F from the LU, the exact value only where it fails.
bool regular(const DependentBlock & block, bool square, double threshold) {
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
bool admissible_w(const DependentBlock & w, double threshold) {
  const double frobenius = w.norm();
  if (!std::isfinite(frobenius)) return false;
  if (frobenius * threshold <= 0.1) return true;
  const double largest = Eigen::JacobiSVD<DependentBlock>(w).singularValues()(0);
  return 1.0 / std::sqrt(1.0 + largest * largest) > threshold;
}

}  // namespace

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

  // Jacobians and placements at q (PairClosure._local_error, .jacobian)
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
  // log6 of the second tip in the grasp frame (PairClosure._local_error)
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

namespace {

// The square route's CLIDM: tau_A = Gamma_A + W^T Gamma_D (N = [I; W], qd_D = W qd_A), zero off A.
PairVector square_torques(PairModel & model, const DependentBlock & w, const PairVector & q, const PairVector & qd,
                          const PairVector & qdd, const std::vector<int> & actuated, const std::vector<int> & dependent) {
  const PairVector gamma = model.tree_torques(q, qd, qdd);
  PairVector gamma_dep(6);
  for (int i = 0; i < 6; ++i) gamma_dep(i) = gamma(dependent[i]);
  const PairVector tau_act = w.transpose() * gamma_dep;
  PairVector tau = PairVector::Zero(q.size());
  for (std::size_t i = 0; i < actuated.size(); ++i) tau(actuated[i]) = gamma(actuated[i]) + tau_act(static_cast<Eigen::Index>(i));
  return tau;
}

// The general route: the CLIDM through the SVD's motion basis, N_A^T tau_A = N^T Gamma
// (PairDynamics.inverse); false at a special configuration or where N_A is singular.
bool basis_torques(PairModel & model, const PairJacobian & jacobian, const PairVector & q, const PairVector & qd,
                   const PairVector & qdd, const std::vector<int> & actuated, const PairPathSettings & s,
                   double length_scale, PairVector & tau) {
  const int n = static_cast<int>(q.size()), m = static_cast<int>(actuated.size());
  const PairVector gamma = model.tree_torques(q, qd, qdd);
  PairJacobian scaled = jacobian;
  scaled.topRows<3>() /= length_scale;
  const Eigen::JacobiSVD<PairJacobian> svd(scaled, Eigen::ComputeFullV);
  if (numeric_rank(svd.singularValues(), s.rank_tolerance, s.rank_gap) != n - m) return false;  // special
  const SquareBlock basis = svd.matrixV().rightCols(m);
  SquareBlock rows(m, m);
  for (int i = 0; i < m; ++i) rows.row(i) = basis.row(actuated[i]);
  if (Eigen::JacobiSVD<SquareBlock>(rows).singularValues().minCoeff() <= s.admissible_sigma) return false;
  const PairVector tau_act = Eigen::PartialPivLU<SquareBlock>(rows.transpose()).solve(PairVector(basis.transpose() * gamma));
  tau = PairVector::Zero(n);
  for (int i = 0; i < m; ++i) tau(actuated[i]) = tau_act(i);
  return true;
}

// The joints off ``actuated`` (checked: distinct joints of the pair, increasing), increasing.
std::vector<int> dependent_joints(const std::vector<int> & actuated, int n) {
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

}  // namespace

PairPath::PairPath(const std::string & model_text, const std::vector<int> & q_index, const std::vector<int> & v_index,
                   int second_tip_frame, int grasp_frame, const Eigen::VectorXd & neutral, double length_scale,
                   const Eigen::VectorXd & lower, const Eigen::VectorXd & upper, const Eigen::VectorXd & peak,
                   const Eigen::VectorXd & weights)
    : n_(static_cast<int>(q_index.size())), length_scale_(length_scale) {
  if (n_ < 2 || n_ > kMaxPairJoints) throw std::invalid_argument("a pair has 2 to 16 joints");
  if (static_cast<int>(v_index.size()) != n_) throw std::invalid_argument("q_index and v_index: different lengths");
  if (lower.size() != n_ || upper.size() != n_ || peak.size() != n_ || weights.size() != n_) {
    throw std::invalid_argument("lower, upper, peak, weights: one value per joint expected");
  }
  weights_ = weights;
  lower_ = lower;
  upper_ = upper;
  peak_ = peak;
  model_ = std::make_unique<PairModel>(model_text, q_index, v_index, second_tip_frame, grasp_frame, neutral);
}

PairPath::~PairPath() = default;

PairPathOutcome PairPath::evaluate(const Eigen::VectorXd & q_start, const Eigen::VectorXd & q_end,
                                   const std::vector<int> & actuated, const RowMatrix & profile,
                                   const PairPathSettings & s) {
  if (q_start.size() != n_ || q_end.size() != n_) throw std::invalid_argument("q_start, q_end: N values expected");
  if (profile.cols() != 4 || profile.rows() < 2) throw std::invalid_argument("profile: expected (samples, 4)");
  const std::vector<int> dependent = dependent_joints(actuated, n_);
  const int m = static_cast<int>(actuated.size()), samples = static_cast<int>(profile.rows());
  PairPathOutcome out;
  if (s.keep_samples) {
    for (RowMatrix * matrix : {&out.q, &out.qd, &out.qdd, &out.tau}) matrix->setConstant(samples, n_, kNaN);
  }
  PairModel & model = *model_;
  PairVector q = q_start, delta(m);
  for (int i = 0; i < m; ++i) delta(i) = q_end(actuated[i]) - q_start(actuated[i]);
  Eigen::VectorXd squared(samples);
  double peak_ratio = 0.0;
  auto fail = [&](PathStatus status, int k) {
    out.status = status;
    out.failed_sample = k;
    return out;
  };
  // Six dependent joints (every shipped pair: J_c has rank 6 = N - m) take the square route:
  // 6x6 LU solves, sigma from the Gram matrix (closure.cpp) and the CLIDM as
  // tau_A = Gamma_A + W^T Gamma_D with qd_D = W qd_A, which is N_A^-T N^T Gamma for the
  // basis N = [I; W] of the same null space (tau does not depend on the basis). Otherwise the
  // general route: least squares and the SVD's orthonormal basis, as the Python reference.
  const bool square = dependent.size() == 6;
  PairVector qd_last = PairVector::Zero(n_), qdd_last = PairVector::Zero(n_);
  for (int k = 0; k < samples; ++k) {
    // the closure at the sample (PairClosure.solve), warm-started from the last sample moved
    // on by its rates (a Taylor step: Newton then needs about one iteration, not four)
    PairVector solved = q;
    if (k > 0) {
      const double dt = profile(k, 0) - profile(k - 1, 0);
      solved += dt * qd_last + 0.5 * dt * dt * qdd_last;
    }
    for (int i = 0; i < m; ++i) solved(actuated[i]) = q_start(actuated[i]) + profile(k, 1) * delta(i);
    bool closed = false;
    for (int iteration = 0; iteration < s.max_iterations; ++iteration) {
      model.update(solved);
      const Vector6 error = model.local_error();
      if (error.norm() < s.closure_tolerance) {
        closed = true;
        break;
      }
      PairJacobian error_jacobian(6, n_);
      model.local_error_jacobian(error_jacobian);
      PairJacobian scaled = model.constraint();
      scaled.topRows<3>() /= length_scale_;
      const DependentBlock block = columns(scaled, dependent);
      if (!regular(block, square, s.regular_sigma)) break;
      PairVector step = square ? PairVector(Eigen::PartialPivLU<Matrix6>(Matrix6(columns(error_jacobian, dependent)))
                                                .solve(Vector6(-error)))
                               : least_squares(columns(error_jacobian, dependent), -error);
      const double biggest = step.cwiseAbs().maxCoeff();
      if (biggest > s.max_step) step *= s.max_step / biggest;
      for (std::size_t i = 0; i < dependent.size(); ++i) solved(dependent[i]) += step(static_cast<Eigen::Index>(i));
    }
    if (!closed) return fail(PathStatus::kClosureFailure, k);
    if ((solved - q).cwiseAbs().maxCoeff() > s.branch_jump) return fail(PathStatus::kBranchJump, k);
    q = solved;
    // rates and accelerations (PairClosure.rates, .accelerations); Jacobians are at q (the last update)
    const PairJacobian jacobian = model.constraint();
    const DependentBlock j_dep = columns(jacobian, dependent), j_act = columns(jacobian, actuated);
    PairVector qd = PairVector::Zero(n_), qdd = PairVector::Zero(n_);
    const PairVector qd_act = profile(k, 2) * delta, qdd_act = profile(k, 3) * delta;
    for (int i = 0; i < m; ++i) qd(actuated[i]) = qd_act(i);
    for (int i = 0; i < m; ++i) qdd(actuated[i]) = qdd_act(i);
    PairVector tau = PairVector::Zero(n_);
    if (square) {
      const Eigen::PartialPivLU<Matrix6> lu{Matrix6(j_dep)};
      const DependentBlock w = -lu.solve(j_act);  // qd_D = W qd_A (eq. 10 for N joints)
      const PairVector qd_dep = w * qd_act;
      for (std::size_t i = 0; i < dependent.size(); ++i) qd(dependent[i]) = qd_dep(static_cast<Eigen::Index>(i));
      const Vector6 drift = model.drift(q, qd);
      const PairVector qdd_dep = lu.solve(Vector6(-(j_act * qdd_act + drift)));
      for (std::size_t i = 0; i < dependent.size(); ++i) qdd(dependent[i]) = qdd_dep(static_cast<Eigen::Index>(i));
      if (!admissible_w(w, s.admissible_sigma)) return fail(PathStatus::kClosureFailure, k);
      tau = square_torques(model, w, q, qd, qdd, actuated, dependent);
    } else {
      const Eigen::ColPivHouseholderQR<DependentBlock> qr(j_dep);
      const PairVector qd_dep = qr.solve(Vector6(-(j_act * qd_act)));
      for (std::size_t i = 0; i < dependent.size(); ++i) qd(dependent[i]) = qd_dep(static_cast<Eigen::Index>(i));
      const Vector6 drift = model.drift(q, qd);
      const PairVector qdd_dep = qr.solve(Vector6(-(j_act * qdd_act + drift)));
      for (std::size_t i = 0; i < dependent.size(); ++i) qdd(dependent[i]) = qdd_dep(static_cast<Eigen::Index>(i));
      if (!basis_torques(model, jacobian, q, qd, qdd, actuated, s, length_scale_, tau)) return fail(PathStatus::kClosureFailure, k);
    }
    if (!tau.allFinite()) return fail(PathStatus::kClosureFailure, k);
    qd_last = qd;
    qdd_last = qdd;
    out.out_of_range = out.out_of_range || (q.array() < lower_.array() - s.range_tolerance).any() ||
                       (q.array() > upper_.array() + s.range_tolerance).any();
    squared(k) = (tau.array().square() * weights_.array()).sum();
    peak_ratio = std::max(peak_ratio, (tau.cwiseAbs().array() / peak_.array()).maxCoeff());
    if (s.keep_samples) {
      out.q.row(k) = q.transpose();
      out.qd.row(k) = qd.transpose();
      out.qdd.row(k) = qdd.transpose();
      out.tau.row(k) = tau.transpose();
    }
  }
  if ((q - q_end).cwiseAbs().maxCoeff() > s.end_tolerance) return fail(PathStatus::kBranchJump, samples - 1);
  double eta = 0.0;  // power.power_loss: the trapezoid
  for (int k = 1; k < samples; ++k) eta += 0.5 * (squared(k) + squared(k - 1)) * (profile(k, 0) - profile(k - 1, 0));
  out.eta = eta;
  out.peak_ratio = peak_ratio;
  return out;
}

RowMatrix PairPath::inverse_path(const RowMatrix & q, const RowMatrix & qd, const RowMatrix & qdd,
                                  const std::vector<int> & actuated, const PairPathSettings & s) {
  if (q.cols() != n_ || qd.cols() != n_ || qdd.cols() != n_ || qd.rows() != q.rows() || qdd.rows() != q.rows()) {
    throw std::invalid_argument("q, qd, qdd: (samples, N) each, the same samples");
  }
  const std::vector<int> dependent = dependent_joints(actuated, n_);
  const bool square = dependent.size() == 6;  // as evaluate's routes
  PairModel & model = *model_;
  RowMatrix out(q.rows(), n_);
  for (Eigen::Index k = 0; k < q.rows(); ++k) {
    const PairVector qk = q.row(k).transpose(), qdk = qd.row(k).transpose(), qddk = qdd.row(k).transpose();
    model.update(qk);
    const PairJacobian jacobian = model.constraint();
    PairVector tau;
    bool ok = true;
    if (square) {
      const DependentBlock w = -Eigen::PartialPivLU<Matrix6>(Matrix6(columns(jacobian, dependent))).solve(
          columns(jacobian, actuated));
      ok = admissible_w(w, s.admissible_sigma);
      if (ok) tau = square_torques(model, w, qk, qdk, qddk, actuated, dependent);
    } else {
      ok = basis_torques(model, jacobian, qk, qdk, qddk, actuated, s, length_scale_, tau);
    }
    if (ok && tau.allFinite()) {
      out.row(k) = tau.transpose();
    } else {
      out.row(k).setConstant(kNaN);
    }
  }
  return out;
}

}  // namespace nao_coop
