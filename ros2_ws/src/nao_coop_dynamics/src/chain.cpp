// See chain.hpp. Every function names the Python reference it follows.
#include "chain.hpp"

#include "closure_impl.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <pinocchio/algorithm/constrained-dynamics.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/rnea.hpp>

#include <Eigen/LU>

namespace nao_coop {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

class ChainImpl final : public Chain, public ClosureImpl {
 public:
  ChainImpl(const std::string & model_text, const std::string & frame_10, const std::string & frame_11,
            double length_scale, double singular_sigma)
      : ClosureImpl(model_text, frame_10, frame_11, length_scale, singular_sigma), constrained_data_(model_) {
    const pinocchio::Frame & f10 = model_.frames[frame_10_];
    const pinocchio::Frame & f11 = model_.frames[frame_11_];
    constraint_models_.emplace_back(pinocchio::CONTACT_6D, model_, f10.parentJoint, f10.placement, f11.parentJoint,
                                    f11.placement, pinocchio::LOCAL);
    constraint_datas_.emplace_back(constraint_models_.back());
    pinocchio::initConstraintDynamics(model_, constrained_data_, constraint_models_, constraint_datas_);
  }
  int nv() const override { return model_.nv; }
  int nframes() const override { return static_cast<int>(model_.nframes); }
  void inertia(int joint, double & mass, Eigen::Vector3d & lever, Eigen::Matrix3d & rotational) const override {
    const auto & inertia = model_.inertias.at(joint);
    mass = inertia.mass();
    lever = inertia.lever();
    rotational = inertia.inertia().matrix();
  }
  int clidm(const Vector10 & q, const Vector10 & qd, const Vector10 & qdd, const Scheme & scheme, double viscous,
            double coulomb, double near_singular_sigma, Vector10 & tau, Vector10 & gamma, double & sigma) override;
  PathOutcome evaluate_path(const Vector10 & q_start, const Vector10 & q_end, const Scheme & scheme,
                            const PathSettings & settings) override;
  RedundantPathArrays redundant_path_arrays(const RowMatrix & q, const RowMatrix & qd, const RowMatrix & qdd,
                                            const Scheme & scheme, bool with_internal,
                                            const BodyInertia * object) override;
  ControlOutcome control_cycle(const Vector10 & q, const Vector10 & qd, const Vector10 & q_ref,
                               const Vector10 & qd_ref, const Vector10 & qdd_ref, const Scheme & scheme, double kp,
                               double kd, const Vector10 & peak, double near_singular_sigma) override;
  KktOutcome kkt(const Vector10 & q, const Vector10 & qd, const Vector10 & tau,
                 const std::array<bool, kJoints> & passive, double viscous, double coulomb) override;
  Vector10 constrained_accelerations(const Vector10 & q, const Vector10 & qd, const Vector10 & tau,
                                     const std::array<bool, kJoints> & passive, double viscous,
                                     double coulomb) override;
  void project(Vector10 & q, Vector10 & qd, double & residual, double tol, int max_iterations) override;
  double step(Vector10 & q, Vector10 & qd, const Vector10 & tau, double dt, const std::array<bool, kJoints> & passive,
              double viscous, double coulomb) override;
  Vector10 rnea(const Vector10 & q, const Vector10 & qd, const Vector10 & qdd) override;
  Eigen::Matrix4d frame_placement(const Vector10 & q, const std::string & frame) override;

 private:
  // Row i of the redundant study's arrays, from J_s and W at q and, with gamma (the RNEA just
  // run at the sample: its v and a_gf in data_), the internal model; the placements at q.
  void redundant_sample(Eigen::Index i, const Matrix6x10 & constraint, const Matrix6x4 & w, const Scheme & scheme,
                        const Vector10 * gamma, const pinocchio::Inertia & inertia, RedundantPathArrays & out);
  // constraintDynamics' own workspace (it leaves the closure's untouched)
  pinocchio::Data constrained_data_;
  PINOCCHIO_STD_VECTOR_WITH_EIGEN_ALLOCATOR(pinocchio::RigidConstraintModel) constraint_models_;
  PINOCCHIO_STD_VECTOR_WITH_EIGEN_ALLOCATOR(pinocchio::RigidConstraintData) constraint_datas_;
  // mu 1e-8 and up to 20 proximal steps: to rounding of the KKT (tests/dynamics/test_kernel.py)
  pinocchio::ProximalSettings proximal_{1e-13, 1e-8, 20};
};

// tau minus the friction of the passive joints, -(b v + c sign v)
static Vector10 with_passive_friction(const Vector10 & tau, const Vector10 & qd,
                                      const std::array<bool, kJoints> & passive,
                               double viscous, double coulomb) {
  Vector10 applied = tau;
  if (viscous != 0.0 || coulomb != 0.0) {
    for (int j = 0; j < kJoints; ++j) {
      if (!passive[j]) continue;
      const double sign = qd(j) > 0.0 ? 1.0 : (qd(j) < 0.0 ? -1.0 : 0.0);
      applied(j) -= viscous * qd(j) + coulomb * sign;
    }
  }
  return applied;
}

std::unique_ptr<Chain> make_chain(const std::string & model_text, const std::string & frame_10,
                                  const std::string & frame_11, double length_scale, double singular_sigma) {
  return std::make_unique<ChainImpl>(model_text, frame_10, frame_11, length_scale, singular_sigma);
}

// ------------------------------------------------------------------ CLIDM (ClosedLoopDynamics.inverse)
namespace {

// tau_act = Gamma_act + W^T (Gamma_dep + f(qd_dep)): clidm.closed_loop_torques
void closed_loop_torques(const Vector10 & gamma, const Matrix6x4 & w, const Scheme & scheme, const Vector10 & qd,
                         double viscous, double coulomb, Vector10 & tau) {
  Vector6 gamma_dep;
  for (int i = 0; i < kDependent; ++i) gamma_dep(i) = gamma(scheme.dep[i]);
  if (viscous != 0.0 || coulomb != 0.0) {
    for (int i = 0; i < kDependent; ++i) {
      const double v = qd(scheme.dep[i]);
      const double sign = v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0);
      gamma_dep(i) += viscous * v + coulomb * sign;  // minus the friction torque -(b v + c sign v)
    }
  }
  const Vector4 coupled = w.transpose() * gamma_dep;
  tau.setZero();
  for (int i = 0; i < kActuated; ++i) tau(scheme.act[i]) = gamma(scheme.act[i]) + coupled(i);
}

}  // namespace

int ChainImpl::clidm(const Vector10 & q, const Vector10 & qd, const Vector10 & qdd, const Scheme & scheme,
                 double viscous, double coulomb, double near_singular_sigma, Vector10 & tau, Vector10 & gamma,
                 double & sigma) {
  const Matrix6x10 constraint = constraint_jacobian(q);
  sigma = dependent_sigma(constraint, scheme);
  gamma = pinocchio::rnea(model_, data_, q, qd, qdd);
  Matrix6 dep;
  Matrix6x4 act;
  split(constraint, scheme, dep, act);
  Eigen::PartialPivLU<Matrix6> lu;
  if (sigma < singular_sigma() || !lu_factor(dep, lu)) {
    tau.setConstant(kNaN);
    return kDynamicsSingular;
  }
  const Matrix6x4 w = -lu.solve(act);
  closed_loop_torques(gamma, w, scheme, qd, viscous, coulomb, tau);
  return sigma < near_singular_sigma ? kDynamicsNearSingular : kDynamicsOk;
}

// ------------------------------------------------------------------ the redundant study's arrays
namespace {

RedundantPathArrays redundant_arrays_for(Eigen::Index n, bool with_internal) {
  RedundantPathArrays out;
  out.basis = RowMatrix::Constant(n, kJoints * kActuated, std::numeric_limits<double>::quiet_NaN());
  if (with_internal) {
    out.offset = RowMatrix::Constant(n, 6, std::numeric_limits<double>::quiet_NaN());
    out.left_map = RowMatrix::Constant(n, 6 * kJoints, std::numeric_limits<double>::quiet_NaN());
  }
  return out;
}

}  // namespace

void ChainImpl::redundant_sample(Eigen::Index i, const Matrix6x10 & constraint, const Matrix6x4 & w,
                                 const Scheme & scheme, const Vector10 * gamma, const pinocchio::Inertia & inertia,
                                 RedundantPathArrays & out) {
  out.basis.row(i).setZero();
  for (int a = 0; a < kActuated; ++a) out.basis(i, scheme.act[a] * kActuated + a) = 1.0;
  for (int d = 0; d < kDependent; ++d)
    for (int c = 0; c < kActuated; ++c) out.basis(i, scheme.dep[d] * kActuated + c) = w(d, c);
  if (!gamma) return;
  // the object's net wrench (internal_wrench.object_wrench), in the object frame, from the
  // RNEA's own pass: v and a_gf (the acceleration minus gravity, in the body's frame) of the
  // body carrying it (zero for a zero inertia)
  const pinocchio::Frame & grasp = model_.frames[frame_11_];
  const pinocchio::Motion & v = data_.v[grasp.parentJoint];
  const pinocchio::Force wrench = inertia * data_.a_gf[grasp.parentJoint] + v.cross(inertia * v);
  const Vector6 net = grasp.placement.actInv(wrench).toVector();
  // P = -R6 (J_s J_s^T)^-1 J_s (internal_wrench.cut_to_left_wrench)
  const Eigen::Matrix3d rotation_t = data_.oMf[frame_11_].rotation().transpose();
  Matrix6x10 multipliers = (constraint * constraint.transpose()).partialPivLu().solve(constraint);
  Matrix6x10 left_map;
  left_map.topRows<3>() = -rotation_t * multipliers.topRows<3>();
  left_map.bottomRows<3>() = -rotation_t * multipliers.bottomRows<3>();
  out.offset.row(i) = (left_map * *gamma - 0.5 * net).transpose();
  for (int r = 0; r < 6; ++r)
    for (int j = 0; j < kJoints; ++j) out.left_map(i, r * kJoints + j) = left_map(r, j);
}

RedundantPathArrays ChainImpl::redundant_path_arrays(const RowMatrix & q, const RowMatrix & qd, const RowMatrix & qdd,
                                                     const Scheme & scheme, bool with_internal,
                                                     const BodyInertia * object) {
  const Eigen::Index n = q.rows();
  RedundantPathArrays out = redundant_arrays_for(n, with_internal);
  pinocchio::Inertia inertia = pinocchio::Inertia::Zero();
  if (object) inertia = pinocchio::Inertia(object->mass, object->lever, object->rotational);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Vector10 qi = q.row(i).transpose();
    const Matrix6x10 constraint = constraint_jacobian(qi);  // and the placements at q
    Matrix6 dep;
    Matrix6x4 act;
    split(constraint, scheme, dep, act);
    const Matrix6x4 w = -dep.partialPivLu().solve(act);
    Vector10 gamma;
    if (with_internal) gamma = pinocchio::rnea(model_, data_, qi, qd.row(i).transpose(), qdd.row(i).transpose());
    redundant_sample(i, constraint, w, scheme, with_internal ? &gamma : nullptr, inertia, out);
  }
  return out;
}

// ------------------------------------------------------------------ the study (PathEvaluator.evaluate)
PathOutcome ChainImpl::evaluate_path(const Vector10 & q_start, const Vector10 & q_end, const Scheme & scheme,
                                 const PathSettings & s) {
  PathOutcome out;
  const int n = s.samples;
  // numpy.linspace and reference.quintic
  const double step = s.t_final / (n - 1);
  std::vector<double> t(n);
  for (int k = 0; k < n; ++k) t[k] = k * step;
  t[n - 1] = s.t_final;
  Vector4 delta, start_act;
  for (int i = 0; i < kActuated; ++i) {
    delta(i) = q_end(scheme.act[i]) - q_start(scheme.act[i]);
    start_act(i) = q_start(scheme.act[i]);
  }
  Eigen::MatrixXd q_all = Eigen::MatrixXd::Zero(n, kJoints), qd_all = Eigen::MatrixXd::Zero(n, kJoints);
  Eigen::MatrixXd qdd_all = Eigen::MatrixXd::Zero(n, kJoints), tau_all = Eigen::MatrixXd::Zero(n, kJoints);
  double min_sigma = kInf;
  Vector10 q = q_start, qd = Vector10::Zero(), qdd = Vector10::Zero();
  const double dt = t[1] - t[0];
  Eigen::PartialPivLU<Matrix6> lu;
  RedundantPathArrays redundant = s.keep_redundant ? redundant_arrays_for(n, s.with_internal) : RedundantPathArrays();
  const pinocchio::Inertia inertia(s.object.mass, s.object.lever, s.object.rotational);
  for (int k = 0; k < n; ++k) {
    const double sk = std::min(std::max(t[k] / s.t_final, 0.0), 1.0);
    const double r = 10 * std::pow(sk, 3) - 15 * std::pow(sk, 4) + 6 * std::pow(sk, 5);
    const double rd = (30 * std::pow(sk, 2) - 60 * std::pow(sk, 3) + 30 * std::pow(sk, 4)) / s.t_final;
    const double rdd = (60 * sk - 180 * std::pow(sk, 2) + 120 * std::pow(sk, 3)) / (s.t_final * s.t_final);
    const Vector4 q_act = start_act + r * delta, qd_act = rd * delta, qdd_act = rdd * delta;
    const Vector10 warm = k ? Vector10(q + qd * dt + 0.5 * qdd * dt * dt) : q;
    const ClosureSolution solved = solve_positions(scheme, q_act, warm, 1e-12, 50);
    if (solved.status == kClosureUnreachable) {
      out.status = kPathClosureFailure;
      out.failed_sample = k;
      return out;
    }
    if (k) {
      const double jump = (solved.q - q).cwiseAbs().maxCoeff();
      if (jump > s.branch_jump) {
        out.status = kPathBranchJump;
        out.failed_sample = k;
        out.jump = jump;
        return out;
      }
    }
    q = solved.q;
    min_sigma = std::min(min_sigma, solved.sigma);
    if (solved.sigma < singular_sigma()) {
      // W does not exist here: the torque is unbounded; go on with a plain predictor
      out.near_singular = true;
      for (int i = 0; i < kActuated; ++i) tau_all(k, scheme.act[i]) = kInf;
      q_all.row(k) = q.transpose();
      qd.setZero();
      qdd.setZero();
      continue;
    }
    // the workspace holds q: J_s there
    const Matrix6x10 constraint = constraint_at_current();
    Matrix6 dep;
    Matrix6x4 act;
    split(constraint, scheme, dep, act);
    lu_factor(dep, lu);
    const Matrix6x4 w = -lu.solve(act);
    const Vector6 qd_dep = w * qd_act;
    for (int i = 0; i < kActuated; ++i) qd(scheme.act[i]) = qd_act(i);
    for (int i = 0; i < kDependent; ++i) qd(scheme.dep[i]) = qd_dep(i);
    const Vector6 qdd_dep = w * qdd_act - lu.solve(drift(q, qd));
    for (int i = 0; i < kActuated; ++i) qdd(scheme.act[i]) = qdd_act(i);
    for (int i = 0; i < kDependent; ++i) qdd(scheme.dep[i]) = qdd_dep(i);
    const Vector10 gamma = pinocchio::rnea(model_, data_, q, qd, qdd);
    // the placements are still the closure's at q (drift and the RNEA leave them)
    if (s.keep_redundant) {
      redundant_sample(k, constraint, w, scheme, s.with_internal ? &gamma : nullptr, inertia, redundant);
    }
    Vector10 tau;
    closed_loop_torques(gamma, w, scheme, qd, s.viscous, s.coulomb, tau);
    tau_all.row(k) = tau.transpose();
    q_all.row(k) = q.transpose();
    qd_all.row(k) = qd.transpose();
    qdd_all.row(k) = qdd.transpose();
  }
  if ((q - q_end).cwiseAbs().maxCoeff() > 1e-6) {
    out.status = kPathBranchJump;
    out.end_on_other_branch = true;
    return out;
  }
  if (min_sigma < s.near_singular_sigma) out.near_singular = true;
  for (int k = 0; k < n && !out.out_of_range; ++k) {
    for (int j = 0; j < kJoints; ++j) {
      if (!(q_all(k, j) >= s.lower(j) && q_all(k, j) <= s.upper(j))) out.out_of_range = true;
    }
  }
  out.min_sigma = min_sigma;
  // power.power_loss: trapezoidal rule of tau^T tau
  double eta = 0.0, previous = tau_all.row(0).squaredNorm();
  for (int k = 1; k < n; ++k) {
    const double current = tau_all.row(k).squaredNorm();
    eta += (t[k] - t[k - 1]) * (current + previous) / 2.0;
    previous = current;
  }
  out.eta = eta;
  // power.check_limits and the largest |tau| / peak over the actuated joints
  double ratio = -kInf;
  for (int k = 0; k < n; ++k) {
    for (int j = 0; j < kJoints; ++j) {
      const double torque = std::abs(tau_all(k, j));
      out.peak_exceeded = out.peak_exceeded || torque > s.peak(j);
      out.nominal_exceeded = out.nominal_exceeded || torque > s.nominal(j);
      out.speed_exceeded = out.speed_exceeded || std::abs(qd_all(k, j)) > s.speed(j);
    }
    for (int i = 0; i < kActuated; ++i) {
      const int j = scheme.act[i];
      ratio = std::max(ratio, std::abs(tau_all(k, j)) / s.peak(j));
    }
  }
  out.max_torque_ratio = ratio;
  if (s.keep_samples) {
    out.q = std::move(q_all);
    out.qd = std::move(qd_all);
    out.qdd = std::move(qdd_all);
    out.tau = std::move(tau_all);
  }
  if (s.keep_redundant) out.redundant = std::move(redundant);
  return out;
}

// ------------------------------------------------------------------ control (control.computed_torque)
ControlOutcome ChainImpl::control_cycle(const Vector10 & q, const Vector10 & qd, const Vector10 & q_ref,
                                    const Vector10 & qd_ref, const Vector10 & qdd_ref, const Scheme & scheme,
                                    double kp, double kd, const Vector10 & peak, double near_singular_sigma) {
  ControlOutcome out;
  out.tau.setZero();
  out.saturated.fill(false);
  Vector4 error, qdd_cmd, qd_act;
  for (int i = 0; i < kActuated; ++i) {
    const int j = scheme.act[i];
    error(i) = q_ref(j) - q(j);
    qdd_cmd(i) = qdd_ref(j) + kd * (qd_ref(j) - qd(j)) + kp * error(i);
    qd_act(i) = qd(j);
  }
  out.tracking_error = error.norm();
  // one Jacobian, one LU and one sigma for the rates and the CLIDM (the reference takes three)
  const Matrix6x10 constraint = constraint_jacobian(q);
  out.sigma = dependent_sigma(constraint, scheme);
  Matrix6 dep;
  Matrix6x4 act;
  split(constraint, scheme, dep, act);
  Eigen::PartialPivLU<Matrix6> lu;
  if (out.sigma < singular_sigma() || !lu_factor(dep, lu)) {
    out.status = kDynamicsSingular;
    return out;
  }
  const Matrix6x4 w = -lu.solve(act);
  // measured dependent rates are replaced by those the closure implies (consistent state)
  Vector10 qd_closed, qdd;
  const Vector6 qd_dep = w * qd_act;
  for (int i = 0; i < kActuated; ++i) qd_closed(scheme.act[i]) = qd_act(i);
  for (int i = 0; i < kDependent; ++i) qd_closed(scheme.dep[i]) = qd_dep(i);
  const Vector6 qdd_dep = lu.solve(-(act * qdd_cmd + drift(q, qd_closed)));
  for (int i = 0; i < kActuated; ++i) qdd(scheme.act[i]) = qdd_cmd(i);
  for (int i = 0; i < kDependent; ++i) qdd(scheme.dep[i]) = qdd_dep(i);
  const Vector10 gamma = pinocchio::rnea(model_, data_, q, qd_closed, qdd);
  Vector10 tau;
  closed_loop_torques(gamma, w, scheme, qd_closed, 0.0, 0.0, tau);
  for (int j = 0; j < kJoints; ++j) {
    out.saturated[j] = std::abs(tau(j)) > peak(j);
    out.tau(j) = std::min(std::max(tau(j), -peak(j)), peak(j));
  }
  out.status = out.sigma < near_singular_sigma ? kDynamicsNearSingular : kDynamicsOk;
  return out;
}

// ------------------------------------------------------------------ direct dynamics (ClosedChainDynamics)
KktOutcome ChainImpl::kkt(const Vector10 & q, const Vector10 & qd, const Vector10 & tau,
                      const std::array<bool, kJoints> & passive, double viscous, double coulomb) {
  pinocchio::crba(model_, data_, q);
  data_.M.triangularView<Eigen::StrictlyLower>() = data_.M.transpose().triangularView<Eigen::StrictlyLower>();
  const Vector10 bias = pinocchio::nonLinearEffects(model_, data_, q, qd);
  const Vector10 applied = with_passive_friction(tau, qd, passive, viscous, coulomb);
  const Matrix6x10 constraint = constraint_jacobian(q);
  Eigen::Matrix<double, kJoints + 6, kJoints + 6> system = Eigen::Matrix<double, kJoints + 6, kJoints + 6>::Zero();
  system.topLeftCorner<kJoints, kJoints>() = data_.M;
  system.topRightCorner<kJoints, 6>() = constraint.transpose();
  system.bottomLeftCorner<6, kJoints>() = constraint;
  Eigen::Matrix<double, kJoints + 6, 1> rhs;
  rhs.head<kJoints>() = applied - bias;
  rhs.tail<6>() = -drift(q, qd);
  const Eigen::Matrix<double, kJoints + 6, 1> solution = system.partialPivLu().solve(rhs);
  return {solution.head<kJoints>(), -solution.tail<6>()};
}

Vector10 ChainImpl::constrained_accelerations(const Vector10 & q, const Vector10 & qd, const Vector10 & tau,
                                              const std::array<bool, kJoints> & passive, double viscous,
                                              double coulomb) {
  return pinocchio::constraintDynamics(model_, constrained_data_, q, qd,
                                       with_passive_friction(tau, qd, passive, viscous, coulomb), constraint_models_,
                                       constraint_datas_, proximal_);
}

void ChainImpl::project(Vector10 & q, Vector10 & qd, double & residual, double tol, int max_iterations) {
  for (int i = 0; i < max_iterations; ++i) {
    const Vector6 e = closure_error(q);
    if (e.norm() < tol) break;
    const Matrix6x10 constraint = constraint_at_current();
    q -= constraint.transpose() * (constraint * constraint.transpose()).partialPivLu().solve(world_error());
  }
  residual = closure_error(q).norm();
  const Matrix6x10 constraint = constraint_at_current();
  qd -= constraint.transpose() * (constraint * constraint.transpose()).partialPivLu().solve(constraint * qd);
}

double ChainImpl::step(Vector10 & q, Vector10 & qd, const Vector10 & tau, double dt,
                   const std::array<bool, kJoints> & passive, double viscous, double coulomb) {
  // The KKT, not constraintDynamics: both agree to rounding on the closed manifold and cost the
  // same here (bench/bench_kernel.py), but RK4's inner stages are off it by O(dt^2), where
  // Pinocchio's 6-D contact (relative acceleration in frame 10's axes) and the KKT's
  // J_s qdd + drift = 0 (world axes) differ; the KKT is the reference's (direct.py).
  auto acceleration = [&](const Vector10 & qk, const Vector10 & vk) {
    return kkt(qk, vk, tau, passive, viscous, coulomb).qdd;
  };
  const Vector10 k1q = qd, k1v = acceleration(q, qd);
  const Vector10 k2q = qd + 0.5 * dt * k1v, k2v = acceleration(q + 0.5 * dt * k1q, k2q);
  const Vector10 k3q = qd + 0.5 * dt * k2v, k3v = acceleration(q + 0.5 * dt * k2q, k3q);
  const Vector10 k4q = qd + dt * k3v, k4v = acceleration(q + dt * k3q, k4q);
  q = q + dt / 6.0 * (k1q + 2 * k2q + 2 * k3q + k4q);
  qd = qd + dt / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
  double residual;
  project(q, qd, residual, 1e-13, 10);
  return residual;
}

// ------------------------------------------------------------------ agreement tests
Vector10 ChainImpl::rnea(const Vector10 & q, const Vector10 & qd, const Vector10 & qdd) {
  return pinocchio::rnea(model_, data_, q, qd, qdd);
}

Eigen::Matrix4d ChainImpl::frame_placement(const Vector10 & q, const std::string & frame) {
  if (!model_.existFrame(frame)) throw std::invalid_argument("no frame " + frame);
  pinocchio::forwardKinematics(model_, data_, q);
  return pinocchio::updateFramePlacement(model_, data_, model_.getFrameId(frame)).toHomogeneousMatrix();
}

}  // namespace nao_coop
