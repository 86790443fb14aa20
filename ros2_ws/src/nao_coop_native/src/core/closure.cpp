// See closure.hpp and closure_model.hpp. Every function names the Python reference it follows.
#include "closure_model.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/kinematics.hpp>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

namespace nao_coop {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The Gram matrix's eigenvalues give sigma_min to a relative error of about eps * kappa^2,
// at a quarter of the cost of a Jacobi SVD; the SVD takes over where that error could
// matter: a condition number above 1e3 (error above ~1e-10) or sigma near the thresholds.
constexpr double kGramMaxCondition = 1e3;
constexpr double kGramMinSigma = 2e-3;

}  // namespace

double smallest_singular_value(const Matrix6 & matrix) {
  const Matrix6 gram = matrix.transpose() * matrix;
  Eigen::SelfAdjointEigenSolver<Matrix6> eigen(gram, Eigen::EigenvaluesOnly);
  const double smallest = eigen.eigenvalues()(0), largest = eigen.eigenvalues()(5);
  if (smallest > 0.0 && smallest >= kGramMinSigma * kGramMinSigma &&
      smallest * kGramMaxCondition * kGramMaxCondition >= largest) {
    return std::sqrt(smallest);
  }
  Eigen::JacobiSVD<Matrix6> svd(matrix);
  return svd.singularValues()(5);
}

// LU with partial pivoting, as LAPACK's dgesv (linalg.solve): false on an exact zero pivot.
bool lu_factor(const Matrix6 & matrix, Eigen::PartialPivLU<Matrix6> & lu) {
  lu.compute(matrix);
  return (lu.matrixLU().diagonal().array() != 0.0).all();
}

void split(const Matrix6x10 & constraint, const Scheme & scheme, Matrix6 & dep, Matrix6x4 & act) {
  for (int i = 0; i < kDependent; ++i) dep.col(i) = constraint.col(scheme.dep[i]);
  for (int i = 0; i < kActuated; ++i) act.col(i) = constraint.col(scheme.act[i]);
}

std::unique_ptr<Closure> make_closure(const std::string & model_text, const std::string & frame_10,
                                      const std::string & frame_11, double length_scale, double singular_sigma) {
  return std::make_unique<ClosureModel>(model_text, frame_10, frame_11, length_scale, singular_sigma);
}

Scheme make_scheme(const std::vector<int> & actuated) {
  if (actuated.size() != kActuated) throw std::invalid_argument("a scheme actuates 4 joints");
  Scheme scheme;
  int a = 0, d = 0;
  for (int j = 0; j < kJoints; ++j) {
    bool is_actuated = false;
    for (int k : actuated) is_actuated = is_actuated || k == j;
    if (is_actuated) {
      scheme.act[a++] = j;
    } else if (d < kDependent) {
      scheme.dep[d++] = j;
    }
  }
  if (a != kActuated || d != kDependent) throw std::invalid_argument("a scheme actuates 4 distinct joints of 0-9");
  return scheme;
}

ClosureModel::ClosureModel(const std::string & model_text, const std::string & frame_10, const std::string & frame_11,
             double length_scale, double singular_sigma)
    : length_scale_(length_scale), singular_sigma_(singular_sigma) {
  load_model(model_text, model_);
  if (model_.nv != kJoints || model_.nq != kJoints) throw std::invalid_argument("the model must have 10 joints");
  if (!model_.existFrame(frame_10) || !model_.existFrame(frame_11))
    throw std::invalid_argument("the model has no frame " + frame_10 + " or " + frame_11);
  frame_10_ = model_.getFrameId(frame_10);
  frame_11_ = model_.getFrameId(frame_11);
  data_ = pinocchio::Data(model_);
  j10_.setZero(6, kJoints);
  j11_.setZero(6, kJoints);
}

// ------------------------------------------------------------------ positions (ClosedChain)
void ClosureModel::update(const Vector10 & q) {
  pinocchio::computeJointJacobians(model_, data_, VectorRef(q));
  pinocchio::updateFramePlacement(model_, data_, frame_10_);
  pinocchio::updateFramePlacement(model_, data_, frame_11_);
}

Vector6 ClosureModel::error() const {
  return pinocchio::log6(data_.oMf[frame_11_].actInv(data_.oMf[frame_10_])).toVector();
}

Vector6 ClosureModel::world_error() const {
  const Vector6 e = error();
  const Eigen::Matrix3d & rotation = data_.oMf[frame_11_].rotation();
  Vector6 out;
  out.head<3>() = rotation * e.head<3>();
  out.tail<3>() = rotation * e.tail<3>();
  return out;
}

Matrix6x10 ClosureModel::constraint_at_current() {
  j10_.setZero();
  j11_.setZero();
  pinocchio::getFrameJacobian(model_, data_, frame_10_, pinocchio::LOCAL_WORLD_ALIGNED, j10_);
  pinocchio::getFrameJacobian(model_, data_, frame_11_, pinocchio::LOCAL_WORLD_ALIGNED, j11_);
  return j10_ - j11_;
}

Eigen::Matrix<double, 6, kJoints> ClosureModel::error_jacobian() {
  j10_.setZero();
  j11_.setZero();
  pinocchio::getFrameJacobian(model_, data_, frame_10_, pinocchio::LOCAL, j10_);
  pinocchio::getFrameJacobian(model_, data_, frame_11_, pinocchio::LOCAL, j11_);
  const pinocchio::SE3 & m10 = data_.oMf[frame_10_];
  const pinocchio::SE3 & m11 = data_.oMf[frame_11_];
  const Matrix6x10 body_twist = j10_ - m10.actInv(m11).toActionMatrix() * j11_;
  Matrix6 jlog;
  pinocchio::Jlog6(m11.actInv(m10), jlog);
  return jlog * body_twist;
}

Vector6 ClosureModel::closure_error(const Vector10 & q) {
  update(q);
  return error();
}

Matrix6x10 ClosureModel::constraint_jacobian(const Vector10 & q) {
  update(q);
  return constraint_at_current();
}

Vector6 ClosureModel::drift(const Vector10 & q, const Vector10 & qd) {
  const Vector10 zero = Vector10::Zero();
  pinocchio::forwardKinematics(model_, data_, VectorRef(q), VectorRef(qd), VectorRef(zero));
  return (pinocchio::getFrameClassicalAcceleration(model_, data_, frame_10_, pinocchio::LOCAL_WORLD_ALIGNED).toVector()
          - pinocchio::getFrameClassicalAcceleration(model_, data_, frame_11_, pinocchio::LOCAL_WORLD_ALIGNED)
                .toVector());
}

double ClosureModel::dependent_sigma(const Matrix6x10 & constraint, const Scheme & scheme) const {
  Matrix6 dep;
  for (int i = 0; i < kDependent; ++i) dep.col(i) = constraint.col(scheme.dep[i]);
  dep.topRows<3>() /= length_scale_;
  return smallest_singular_value(dep);
}

ClosureSolution ClosureModel::solve_positions(const Scheme & scheme, const Vector4 & q_act, const Vector10 & q_warm,
                                       double tol, int max_iterations) {
  Vector10 q = q_warm;
  for (int i = 0; i < kActuated; ++i) q(scheme.act[i]) = q_act(i);
  update(q);
  Vector6 err = error();
  double norm = std::sqrt(err.dot(err));
  double damping = 0.0;  // 0: plain Newton; > 0: Levenberg-Marquardt
  int iterations = 0;
  Eigen::PartialPivLU<Matrix6> lu;
  while (norm > tol && iterations < max_iterations) {
    ++iterations;
    Vector10 trial = q;
    Vector6 step;
    bool regular;
    if (damping == 0.0) {
      const Matrix6x10 constraint = constraint_at_current();
      Matrix6 jacobian;
      for (int i = 0; i < kDependent; ++i) jacobian.col(i) = constraint.col(scheme.dep[i]);
      regular = lu_factor(jacobian, lu);
      if (regular) step = -lu.solve(world_error());
    } else {
      const Eigen::Matrix<double, 6, kJoints> full = error_jacobian();
      Matrix6 jacobian;
      for (int i = 0; i < kDependent; ++i) jacobian.col(i) = full.col(scheme.dep[i]);
      regular = lu_factor(jacobian.transpose() * jacobian + damping * Matrix6::Identity(), lu);
      if (regular) step = lu.solve(-jacobian.transpose() * err);
    }
    if (!regular) {
      damping = std::max(damping * 100.0, 1e-9);
      continue;
    }
    for (int i = 0; i < kDependent; ++i) trial(scheme.dep[i]) += step(i);
    update(trial);
    const Vector6 trial_err = error();
    const double trial_norm = std::sqrt(trial_err.dot(trial_err));
    if (trial_norm < norm) {
      q = trial;
      err = trial_err;
      norm = trial_norm;
      damping = damping > 1e-12 ? damping * 0.1 : 0.0;
    } else {
      damping = std::max(damping * 100.0, 1e-9);
      update(q);
      if (damping > 1e6) break;
    }
  }
  // the workspace holds q here (the last accepted iterate)
  const double sigma = dependent_sigma(constraint_at_current(), scheme);
  ClosureStatus status = ClosureStatus::kOk;
  if (norm > tol) {
    status = ClosureStatus::kUnreachable;
  } else if (sigma < singular_sigma_) {
    status = ClosureStatus::kSingular;
  }
  return {q, norm, iterations, status, sigma};
}

// ------------------------------------------------------------------ rates (velocities, accelerations)
ClosureRates ClosureModel::rates(const Vector10 & q, const Scheme & scheme, const Vector4 & qd_act,
                                 const Vector4 & qdd_act) {
  const Matrix6x10 constraint = constraint_jacobian(q);
  ClosureRates out;
  out.sigma = dependent_sigma(constraint, scheme);
  out.ok = rates_with(constraint, out.sigma, q, scheme, qd_act, qdd_act, out.qd, out.qdd);
  return out;
}

bool ClosureModel::rates_with(const Matrix6x10 & constraint, double sigma, const Vector10 & q, const Scheme & scheme,
                             const Vector4 & qd_act, const Vector4 & qdd_act, Vector10 & qd, Vector10 & qdd) {
  if (sigma < singular_sigma_) return false;
  Matrix6 dep;
  Matrix6x4 act;
  split(constraint, scheme, dep, act);
  Eigen::PartialPivLU<Matrix6> lu;
  if (!lu_factor(dep, lu)) return false;
  const Matrix6x4 w = -lu.solve(act);
  const Vector6 qd_dep = w * qd_act;
  for (int i = 0; i < kActuated; ++i) qd(scheme.act[i]) = qd_act(i);
  for (int i = 0; i < kDependent; ++i) qd(scheme.dep[i]) = qd_dep(i);
  const Vector6 qdd_dep = lu.solve(-(act * qdd_act + drift(q, qd)));
  for (int i = 0; i < kActuated; ++i) qdd(scheme.act[i]) = qdd_act(i);
  for (int i = 0; i < kDependent; ++i) qdd(scheme.dep[i]) = qdd_dep(i);
  return true;
}


ClosureState ClosureModel::closure_state(const Scheme & scheme, const Vector4 & q_act, const Vector4 & qd_act,
                                        const Vector10 & q_warm, double tol, int max_iterations) {
  ClosureState out{solve_positions(scheme, q_act, q_warm, tol, max_iterations), Vector10::Constant(kNaN)};
  if (out.solution.status == ClosureStatus::kOk) {
    Vector10 qdd;
    // the workspace holds the solution: its J_s and sigma are the solve's
    if (!rates_with(constraint_at_current(), out.solution.sigma, out.solution.q, scheme, qd_act, Vector4::Zero(),
                    out.qd, qdd)) {
      out.qd.setConstant(kNaN);
    }
  }
  return out;
}

// ------------------------------------------------------------------ a whole path (reference.plan_path's loop)
PathClosure ClosureModel::solve_path(const Scheme & scheme, const RowMatrix & q_act, const RowMatrix & qd_act,
                                    const RowMatrix & qdd_act, bool with_rates, const Vector10 & q_start, double dt,
                                    double tol, int max_iterations) {
  const Eigen::Index n = q_act.rows();
  if (q_act.cols() != kActuated) throw std::invalid_argument("q_act: expected (samples, 4)");
  if (with_rates && (qd_act.rows() != n || qdd_act.rows() != n || qd_act.cols() != kActuated ||
                     qdd_act.cols() != kActuated)) {
    throw std::invalid_argument("qd_act, qdd_act: expected the shape of q_act");
  }
  PathClosure out;
  out.q = RowMatrix::Constant(n, kJoints, kNaN);
  if (with_rates) {
    out.qd = RowMatrix::Constant(n, kJoints, kNaN);
    out.qdd = RowMatrix::Constant(n, kJoints, kNaN);
  }
  out.residual = Eigen::VectorXd::Constant(n, kNaN);
  out.sigma = Eigen::VectorXd::Constant(n, kNaN);
  out.iterations = Eigen::VectorXi::Zero(n);
  out.status.assign(n, ClosureStatus::kUnreachable);
  Vector10 q = q_start, previous = q_start, qd = Vector10::Zero(), qdd = Vector10::Zero();
  for (Eigen::Index k = 0; k < n; ++k) {
    Vector10 warm = q;
    if (k > 0) warm = with_rates ? Vector10(q + qd * dt + 0.5 * qdd * dt * dt) : Vector10(2.0 * q - previous);
    const ClosureSolution solved =
        solve_positions(scheme, q_act.row(k).transpose(), warm, tol, max_iterations);
    out.q.row(k) = solved.q.transpose();
    out.residual(k) = solved.residual;
    out.sigma(k) = solved.sigma;
    out.iterations(k) = solved.iterations;
    out.status[k] = solved.status;
    if (solved.status == ClosureStatus::kUnreachable || (with_rates && solved.status != ClosureStatus::kOk)) return out;
    previous = q;
    q = solved.q;
    if (with_rates) {
      // the workspace holds q: its J_s and sigma are the solve's
      if (!rates_with(constraint_at_current(), solved.sigma, q, scheme, qd_act.row(k).transpose(),
                      qdd_act.row(k).transpose(), qd, qdd)) {
        out.status[k] = ClosureStatus::kSingular;
        return out;
      }
      out.qd.row(k) = qd.transpose();
      out.qdd.row(k) = qdd.transpose();
    }
    out.solved = static_cast<int>(k + 1);
  }
  return out;
}

}  // namespace nao_coop
