// See path_evaluation.hpp. Every function names the Python reference it follows.
#include "path_evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/LU>
#include <pinocchio/algorithm/rnea.hpp>

#include "closure_model.hpp"
#include "dynamics.hpp"

namespace nao_coop {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

RedundantPathArrays redundant_arrays_for(Eigen::Index n, bool with_internal) {
  RedundantPathArrays out;
  out.basis = RowMatrix::Constant(n, kJoints * kActuated, kNaN);
  if (with_internal) {
    out.offset = RowMatrix::Constant(n, 6, kNaN);
    out.left_map = RowMatrix::Constant(n, 6 * kJoints, kNaN);
  }
  return out;
}

// Row i of the redundant study's arrays, from J_s and W at q and, with gamma (the RNEA just run
// at the sample: its v and a_gf in the closure's workspace), the internal model; the placements at q.
void redundant_sample(ClosureModel & closure, Eigen::Index i, const Matrix6x10 & constraint, const Matrix6x4 & w,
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
  const pinocchio::Data & data = closure.data();
  const pinocchio::Frame & grasp = closure.model().frames[closure.frame_11()];
  const pinocchio::Motion & v = data.v[grasp.parentJoint];
  const pinocchio::Force wrench = inertia * data.a_gf[grasp.parentJoint] + v.cross(inertia * v);
  const Vector6 net = grasp.placement.actInv(wrench).toVector();
  // P = -R6 (J_s J_s^T)^-1 J_s (internal_wrench.cut_to_left_wrench)
  const Eigen::Matrix3d rotation_t = data.oMf[closure.frame_11()].rotation().transpose();
  Matrix6x10 multipliers = (constraint * constraint.transpose()).partialPivLu().solve(constraint);
  Matrix6x10 left_map;
  left_map.topRows<3>() = -rotation_t * multipliers.topRows<3>();
  left_map.bottomRows<3>() = -rotation_t * multipliers.bottomRows<3>();
  out.offset.row(i) = (left_map * *gamma - 0.5 * net).transpose();
  for (int r = 0; r < 6; ++r)
    for (int j = 0; j < kJoints; ++j) out.left_map(i, r * kJoints + j) = left_map(r, j);
}

}  // namespace

// ------------------------------------------------------------------ the redundant study's arrays
RedundantPathArrays PathEvaluation::redundant_path_arrays(const RowMatrix & q, const RowMatrix & qd,
                                                          const RowMatrix & qdd, const Scheme & scheme,
                                                          bool with_internal, const BodyInertia * object) {
  const Eigen::Index n = q.rows();
  RedundantPathArrays out = redundant_arrays_for(n, with_internal);
  pinocchio::Inertia inertia = pinocchio::Inertia::Zero();
  if (object) inertia = pinocchio::Inertia(object->mass, object->lever, object->rotational);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Vector10 qi = q.row(i).transpose();
    const Matrix6x10 constraint = closure_.constraint_jacobian(qi);  // and the placements at q
    Matrix6 dep;
    Matrix6x4 act;
    split(constraint, scheme, dep, act);
    const Matrix6x4 w = -dep.partialPivLu().solve(act);
    Vector10 gamma;
    if (with_internal) {
      gamma = pinocchio::rnea(closure_.model(), closure_.data(), VectorRef(qi), VectorRef(qd.row(i).transpose()),
                              VectorRef(qdd.row(i).transpose()));
    }
    redundant_sample(closure_, i, constraint, w, scheme, with_internal ? &gamma : nullptr, inertia, out);
  }
  return out;
}

// ------------------------------------------------------------------ the study (PathEvaluator.evaluate)
PathOutcome PathEvaluation::evaluate_path(const Vector10 & q_start, const Vector10 & q_end, const Scheme & scheme,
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
    const ClosureSolution solved = closure_.solve_positions(scheme, q_act, warm, 1e-12, 50);
    if (solved.status == ClosureStatus::kUnreachable) {
      out.status = PathStatus::kClosureFailure;
      out.failed_sample = k;
      return out;
    }
    if (k) {
      const double jump = (solved.q - q).cwiseAbs().maxCoeff();
      if (jump > s.branch_jump) {
        out.status = PathStatus::kBranchJump;
        out.failed_sample = k;
        out.jump = jump;
        return out;
      }
    }
    q = solved.q;
    min_sigma = std::min(min_sigma, solved.sigma);
    if (solved.sigma < closure_.singular_sigma()) {
      // W does not exist here: the torque is unbounded; go on with a plain predictor
      out.near_singular = true;
      for (int i = 0; i < kActuated; ++i) tau_all(k, scheme.act[i]) = kInf;
      q_all.row(k) = q.transpose();
      qd.setZero();
      qdd.setZero();
      continue;
    }
    // the workspace holds q: J_s there
    const Matrix6x10 constraint = closure_.constraint_at_current();
    Matrix6 dep;
    Matrix6x4 act;
    split(constraint, scheme, dep, act);
    lu_factor(dep, lu);
    const Matrix6x4 w = -lu.solve(act);
    const Vector6 qd_dep = w * qd_act;
    for (int i = 0; i < kActuated; ++i) qd(scheme.act[i]) = qd_act(i);
    for (int i = 0; i < kDependent; ++i) qd(scheme.dep[i]) = qd_dep(i);
    const Vector6 qdd_dep = w * qdd_act - lu.solve(closure_.drift(q, qd));
    for (int i = 0; i < kActuated; ++i) qdd(scheme.act[i]) = qdd_act(i);
    for (int i = 0; i < kDependent; ++i) qdd(scheme.dep[i]) = qdd_dep(i);
    const Vector10 gamma = pinocchio::rnea(closure_.model(), closure_.data(), VectorRef(q), VectorRef(qd), VectorRef(qdd));
    // the placements are still the closure's at q (drift and the RNEA leave them)
    if (s.keep_redundant) {
      redundant_sample(closure_, k, constraint, w, scheme, s.with_internal ? &gamma : nullptr, inertia, redundant);
    }
    Vector10 tau;
    closed_loop_torques(gamma, w, scheme, qd, s.viscous, s.coulomb, tau);
    tau_all.row(k) = tau.transpose();
    q_all.row(k) = q.transpose();
    qd_all.row(k) = qd.transpose();
    qdd_all.row(k) = qdd.transpose();
  }
  if ((q - q_end).cwiseAbs().maxCoeff() > 1e-6) {
    out.status = PathStatus::kBranchJump;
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

}  // namespace nao_coop
