// See dynamics.hpp. Every function names the Python reference it follows.
#include "dynamics.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/LU>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/rnea.hpp>

#include "closure_model.hpp"

namespace nao_coop {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// tau minus the friction of the passive joints, -(b v + c sign v)
Vector10 with_passive_friction(const Vector10 & tau, const Vector10 & qd, const JointMask & passive, double viscous,
                               double coulomb) {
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

}  // namespace

Dynamics::Dynamics(ClosureModel & closure) : closure_(closure) {}

int Dynamics::nv() const { return closure_.model().nv; }

int Dynamics::nframes() const { return static_cast<int>(closure_.model().nframes); }

BodyInertia Dynamics::inertia(int joint) const {
  const auto & inertia = closure_.model().inertias.at(joint);
  BodyInertia out;
  out.mass = inertia.mass();
  out.lever = inertia.lever();
  out.rotational = inertia.inertia().matrix();
  return out;
}

// ------------------------------------------------------------------ CLIDM (ClosedLoopDynamics.inverse)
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

ClidmOutcome Dynamics::clidm(const Vector10 & q, const Vector10 & qd, const Vector10 & qdd, const Scheme & scheme,
                             double viscous, double coulomb, double near_singular_sigma) {
  ClidmOutcome out;
  const Matrix6x10 constraint = closure_.constraint_jacobian(q);
  out.sigma = closure_.dependent_sigma(constraint, scheme);
  out.gamma = pinocchio::rnea(closure_.model(), closure_.data(), VectorRef(q), VectorRef(qd), VectorRef(qdd));
  Matrix6 dep;
  Matrix6x4 act;
  split(constraint, scheme, dep, act);
  Eigen::PartialPivLU<Matrix6> lu;
  if (out.sigma < closure_.singular_sigma() || !lu_factor(dep, lu)) {
    out.tau.setConstant(kNaN);
    out.status = DynamicsStatus::kSingular;
    return out;
  }
  const Matrix6x4 w = -lu.solve(act);
  closed_loop_torques(out.gamma, w, scheme, qd, viscous, coulomb, out.tau);
  out.status = out.sigma < near_singular_sigma ? DynamicsStatus::kNearSingular : DynamicsStatus::kOk;
  return out;
}

// ------------------------------------------------------------------ direct dynamics (ClosedChainDynamics)
KktOutcome Dynamics::kkt(const Vector10 & q, const Vector10 & qd, const Vector10 & tau, const JointMask & passive,
                         double viscous, double coulomb) {
  const pinocchio::Model & model = closure_.model();
  pinocchio::Data & data = closure_.data();
  pinocchio::crba(model, data, VectorRef(q));
  data.M.triangularView<Eigen::StrictlyLower>() = data.M.transpose().triangularView<Eigen::StrictlyLower>();
  const Vector10 bias = pinocchio::nonLinearEffects(model, data, VectorRef(q), VectorRef(qd));
  const Vector10 applied = with_passive_friction(tau, qd, passive, viscous, coulomb);
  const Matrix6x10 constraint = closure_.constraint_jacobian(q);
  Eigen::Matrix<double, kJoints + 6, kJoints + 6> system = Eigen::Matrix<double, kJoints + 6, kJoints + 6>::Zero();
  system.topLeftCorner<kJoints, kJoints>() = data.M;
  system.topRightCorner<kJoints, 6>() = constraint.transpose();
  system.bottomLeftCorner<6, kJoints>() = constraint;
  Eigen::Matrix<double, kJoints + 6, 1> rhs;
  rhs.head<kJoints>() = applied - bias;
  rhs.tail<6>() = -closure_.drift(q, qd);
  const Eigen::Matrix<double, kJoints + 6, 1> solution = system.partialPivLu().solve(rhs);
  return {solution.head<kJoints>(), -solution.tail<6>()};
}

// ------------------------------------------------------------------ agreement tests
Vector10 Dynamics::rnea(const Vector10 & q, const Vector10 & qd, const Vector10 & qdd) {
  return pinocchio::rnea(closure_.model(), closure_.data(), VectorRef(q), VectorRef(qd), VectorRef(qdd));
}

Eigen::Matrix4d Dynamics::frame_placement(const Vector10 & q, const std::string & frame) {
  const pinocchio::Model & model = closure_.model();
  if (!model.existFrame(frame)) throw std::invalid_argument("no frame " + frame);
  pinocchio::forwardKinematics(model, closure_.data(), VectorRef(q));
  return pinocchio::updateFramePlacement(model, closure_.data(), model.getFrameId(frame)).toHomogeneousMatrix();
}

}  // namespace nao_coop
