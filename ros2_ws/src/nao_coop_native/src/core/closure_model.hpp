// The implementation of closure.hpp on Pinocchio's model and data: the workspace that the
// chain's parts (dynamics, path evaluation, control cycle, integrator) share by reference.
// Included only by the .cpp files that compile Pinocchio's headers.
#pragma once

#include <string>

#include <Eigen/LU>
#include <pinocchio/multibody.hpp>

#include "closure.hpp"

namespace nao_coop {

// Pinocchio's algorithms get their vectors as Eigen::Ref<const VectorXd> (a view, no copy): the
// instantiations that its library ships (PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION) then serve,
// where a fixed-size Vector10 would compile each algorithm anew in every unit (minutes and GB).
using VectorRef = Eigen::Ref<const Eigen::VectorXd>;

// model: the model that pin.Model.saveToString() wrote (model_text.cpp: Boost.Serialization of
// the whole model, the costliest unit to compile, alone so that it compiles beside the others).
void load_model(const std::string & text, pinocchio::Model & model);
// sigma_min of a 6x6 (see closure.cpp: Gram eigenvalues, a full SVD where they could be off).
double smallest_singular_value(const Matrix6 & matrix);
// LU with partial pivoting, as LAPACK's dgesv (linalg.solve): false on an exact zero pivot.
bool lu_factor(const Matrix6 & matrix, Eigen::PartialPivLU<Matrix6> & lu);
// J_s split into the dependent (6x6) and actuated (6x4) columns of a scheme.
void split(const Matrix6x10 & constraint, const Scheme & scheme, Matrix6 & dep, Matrix6x4 & act);

class ClosureModel final : public Closure {
 public:
  ClosureModel(const std::string & model_text, const std::string & frame_10, const std::string & frame_11,
               double length_scale, double singular_sigma);
  Vector6 closure_error(const Vector10 & q) override;
  Matrix6x10 constraint_jacobian(const Vector10 & q) override;
  Vector6 drift(const Vector10 & q, const Vector10 & qd) override;
  double dependent_sigma(const Matrix6x10 & constraint, const Scheme & scheme) const override;
  ClosureSolution solve_positions(const Scheme & scheme, const Vector4 & q_act, const Vector10 & q_warm, double tol,
                                  int max_iterations) override;
  PathClosure solve_path(const Scheme & scheme, const RowMatrix & q_act, const RowMatrix & qd_act,
                         const RowMatrix & qdd_act, bool with_rates, const Vector10 & q_start, double dt, double tol,
                         int max_iterations) override;
  ClosureRates rates(const Vector10 & q, const Scheme & scheme, const Vector4 & qd_act,
                     const Vector4 & qdd_act) override;
  ClosureState closure_state(const Scheme & scheme, const Vector4 & q_act, const Vector4 & qd_act,
                             const Vector10 & q_warm, double tol, int max_iterations) override;

  // ---- the shared workspace, for the chain's parts
  void update(const Vector10 & q);     // joint Jacobians, placements of frames 10 and 11
  Vector6 error() const;               // log6(11T10)
  Vector6 world_error() const;         // the error in world axes
  Matrix6x10 constraint_at_current();  // J_s at the last update
  double singular_sigma() const { return singular_sigma_; }
  // eq. 9-11 from J_s at q and its sigma (already computed)
  bool rates_with(const Matrix6x10 & constraint, double sigma, const Vector10 & q, const Scheme & scheme,
                  const Vector4 & qd_act, const Vector4 & qdd_act, Vector10 & qd, Vector10 & qdd);
  const pinocchio::Model & model() const { return model_; }
  pinocchio::Data & data() { return data_; }
  pinocchio::FrameIndex frame_10() const { return frame_10_; }
  pinocchio::FrameIndex frame_11() const { return frame_11_; }

 private:
  Eigen::Matrix<double, 6, kJoints> error_jacobian();

  pinocchio::Model model_;
  pinocchio::Data data_;
  pinocchio::FrameIndex frame_10_, frame_11_;
  double length_scale_, singular_sigma_;
  Eigen::Matrix<double, 6, Eigen::Dynamic> j10_, j11_;
};

}  // namespace nao_coop
