// See pair_path.hpp. Each step names the Python reference it follows; where this code takes
// another route to the same number (a QR where numpy's lstsq takes an SVD), it says so.
#include "pair_path.hpp"

#include <cmath>
#include <stdexcept>

#include "pair_model.hpp"

namespace nao_coop {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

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
      tau = square_torques(w, model.tree_torques(q, qd, qdd), actuated, dependent);
    } else {
      const Eigen::ColPivHouseholderQR<DependentBlock> qr(j_dep);
      const PairVector qd_dep = qr.solve(Vector6(-(j_act * qd_act)));
      for (std::size_t i = 0; i < dependent.size(); ++i) qd(dependent[i]) = qd_dep(static_cast<Eigen::Index>(i));
      const Vector6 drift = model.drift(q, qd);
      const PairVector qdd_dep = qr.solve(Vector6(-(j_act * qdd_act + drift)));
      for (std::size_t i = 0; i < dependent.size(); ++i) qdd(dependent[i]) = qdd_dep(static_cast<Eigen::Index>(i));
      if (!basis_torques(jacobian, model.tree_torques(q, qd, qdd), actuated, s, length_scale_, tau)) return fail(PathStatus::kClosureFailure, k);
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
      if (ok) tau = square_torques(w, model.tree_torques(qk, qdk, qddk), actuated, dependent);
    } else {
      ok = basis_torques(jacobian, model.tree_torques(qk, qdk, qddk), actuated, s, length_scale_, tau);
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
