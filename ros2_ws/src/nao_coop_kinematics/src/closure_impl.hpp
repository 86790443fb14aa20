// The implementation of closure.hpp on Pinocchio's model and data. Included by the .cpp
// files that compile Pinocchio (this package's closure.cpp, nao_coop_dynamics' chain.cpp,
// which derives its dynamics from it).
#pragma once

#include "closure.hpp"

#include <pinocchio/multibody.hpp>

#include <Eigen/LU>

namespace nao_coop {

// sigma_min of a 6x6 (see closure.cpp: Gram eigenvalues, a full SVD where they could be off).
double smallest_singular_value(const Matrix6 & matrix);
// LU with partial pivoting, as LAPACK's dgesv (linalg.solve): false on an exact zero pivot.
bool lu_factor(const Matrix6 & matrix, Eigen::PartialPivLU<Matrix6> & lu);
// J_s split into the dependent (6x6) and actuated (6x4) columns of a scheme.
void split(const Matrix6x10 & constraint, const Scheme & scheme, Matrix6 & dep, Matrix6x4 & act);

class ClosureImpl : public virtual Closure {
 public:
  ClosureImpl(const std::string & model_text, const std::string & frame_10, const std::string & frame_11,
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
  bool rates(const Vector10 & q, const Scheme & scheme, const Vector4 & qd_act, const Vector4 & qdd_act, Vector10 & qd,
             Vector10 & qdd, double & sigma) override;
  ClosureSolution closure_state(const Scheme & scheme, const Vector4 & q_act, const Vector4 & qd_act,
                                const Vector10 & q_warm, double tol, int max_iterations, Vector10 & qd) override;

 protected:
  void update(const Vector10 & q);     // joint Jacobians, placements of frames 10 and 11
  Vector6 error() const;               // log6(11T10)
  Vector6 world_error() const;         // the error in world axes
  Matrix6x10 constraint_at_current();  // J_s at the last update
  Eigen::Matrix<double, 6, kJoints> error_jacobian();
  double singular_sigma() const { return singular_sigma_; }
  // eq. 9-11 from J_s at q and its sigma (already computed)
  bool rates_with(const Matrix6x10 & constraint, double sigma, const Vector10 & q, const Scheme & scheme,
                  const Vector4 & qd_act, const Vector4 & qdd_act, Vector10 & qd, Vector10 & qdd);

  pinocchio::Model model_;
  pinocchio::Data data_;
  pinocchio::FrameIndex frame_10_, frame_11_;

 private:
  double length_scale_, singular_sigma_;
  Eigen::Matrix<double, 6, Eigen::Dynamic> j10_, j11_;
};

}  // namespace nao_coop
