// The torque distribution's per-sample work (torque_distribution.hpp), a template on the number
// of motors, instantiated once (distribution_rows_dynamic.cpp) at capacity-bounded dynamic sizes:
// fixed instantiations for k = 5 and 6 cost 110 s of compile time and did not measurably speed
// the redundant study (bench_redundant: 15.9 vs 15.7 CPU s for 20 trajectories).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <Eigen/SVD>

#include "distribution_qp.hpp"
#include "torque_distribution.hpp"

namespace nao_coop {
namespace distribution_rows {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// The right singular vectors of F (6 x m) whose singular values exceed 1e-10 max(1, their
// largest), largest first: the internal directions that move the internal wrench
// (torque_distribution.cpp: one dynamic-size SVD for every instantiation below).
MatrixXd moving_directions(const MatrixXd & f);

// Per-sample matrices at capacity-bounded sizes (K = Dynamic, at most kJoints motors): no heap
// allocation per sample.
template <int K>
struct Sizes {
  static constexpr int kMax = K == Eigen::Dynamic ? kJoints : K;
  static constexpr int M = K == Eigen::Dynamic ? Eigen::Dynamic : K - kActuated;
  static constexpr int kMaxInternal = kMax - kActuated;
  using MotorsBy4 = Eigen::Matrix<double, K, kActuated, 0, kMax, kActuated>;
  using MotorsSquare = Eigen::Matrix<double, K, K, 0, kMax, kMax>;
  using MotorVector = Eigen::Matrix<double, K, 1, 0, kMax, 1>;
  using WrenchByMotors = Eigen::Matrix<double, 6, K, 0, 6, kMax>;
  using WrenchByInternal = Eigen::Matrix<double, 6, M, 0, 6, kMaxInternal>;
  using InternalVector = Eigen::Matrix<double, M, 1, 0, kMaxInternal, 1>;
  using MotorsByInternal = Eigen::Matrix<double, K, M, 0, kMax, kMaxInternal>;
};

// Whether tau(j) is within its bounds, with the relative slack of the reference's _within.
inline bool within_one(double tau, double lower, double upper, double tol) {
  const double slack = tol * std::max(1.0, std::max(std::abs(lower), std::abs(upper)));
  return tau >= lower - slack && tau <= upper + slack;
}

inline bool within(const Bound & tau, const Bound & lower, const Bound & upper, double tol) {
  for (Eigen::Index j = 0; j < tau.size(); ++j)
    if (!within_one(tau(j), lower(j), upper(j), tol)) return false;
  return true;
}

// k - 4 = 1 (reference: the same two stages by ProxQP). The torques meeting N_A^T tau = b are
// the line tau_p + s d, which the box cuts to an interval of s; each stage is a convex
// quadratic in s, and the minimizer of a convex quadratic over an interval is its stationary
// point clamped to the interval: exact, no iterations. Stage 1 (given c): min ||a + c s||^2,
// which fixes s when c moves the internal wrench (the reference's rule: its singular value
// above 1e-10 max(1, ||c||)); otherwise stage 2, min sum w_j (tau_p,j + d_j s)^2. An empty
// interval gives its midpoint, which the caller's bound check (with its slack) then judges.
template <typename MotorVector>
MotorVector solve_on_line(const MotorVector & tau_p, const MotorVector & d, const Bound & lower, const Bound & upper,
                          const Eigen::VectorXd & weights, const Vector6 * a, const Vector6 * c, double bound_tol) {
  double s_lo = -std::numeric_limits<double>::infinity(), s_hi = std::numeric_limits<double>::infinity();
  const double d_scale = d.cwiseAbs().maxCoeff();
  for (Eigen::Index j = 0; j < d.size(); ++j) {
    if (std::abs(d(j)) <= 1e-14 * d_scale) {
      if (!within_one(tau_p(j), lower(j), upper(j), bound_tol)) return tau_p;  // no s helps: out of bounds
      continue;
    }
    double from = (lower(j) - tau_p(j)) / d(j), to = (upper(j) - tau_p(j)) / d(j);
    if (d(j) < 0) std::swap(from, to);
    s_lo = std::max(s_lo, from);
    s_hi = std::min(s_hi, to);
  }
  if (!(s_lo <= s_hi)) return tau_p + d * (0.5 * (s_lo + s_hi));
  double s = 0.0;
  const double cc = c ? c->squaredNorm() : 0.0;
  if (c && std::sqrt(cc) > 1e-10 * std::max(1.0, std::sqrt(cc))) {
    s = -a->dot(*c) / cc;
  } else {
    s = -(weights.array() * tau_p.array() * d.array()).sum() / (weights.array() * d.array().square()).sum();
  }
  return tau_p + d * std::clamp(s, s_lo, s_hi);
}

template <int K>
void distribute_rows(const RowMatrix & n_act, const RowMatrix & force, const RowMatrix & offset, const RowMatrix & map,
                     const RowMatrix & target, const DistributionSettings & s, const DistributionGather * g,
                     DistributionBatch & out) {
  using T = Sizes<K>;
  using MotorsBy4 = typename T::MotorsBy4;
  using MotorsSquare = typename T::MotorsSquare;
  using MotorVector = typename T::MotorVector;
  using WrenchByMotors = typename T::WrenchByMotors;
  using WrenchByInternal = typename T::WrenchByInternal;
  using InternalVector = typename T::InternalVector;
  using MotorsByInternal = typename T::MotorsByInternal;
  const Eigen::Index k = s.weights.size(), n = force.rows(), m = k - kActuated;
  const MotorVector scale = s.weights.cwiseSqrt().cwiseInverse();
  const auto wrench_scale = s.wrench_scale.asDiagonal();
  bool stopped = false;
  QpSolver internal_stage, power_stage;  // one each: each warm-starts from its own last solution
  // fixed-capacity matrices (k <= 10): no heap allocation per sample
  Eigen::HouseholderQR<MotorsBy4> qr(k, kActuated);
  Eigen::JacobiSVD<Eigen::Matrix4d> svd_r;
  Eigen::CompleteOrthogonalDecomposition<WrenchByInternal> pinv_f(6, m);
  MotorsSquare q_full(k, k);
  Eigen::Matrix4d r;
  Eigen::LLT<Eigen::Matrix4d> gram;
  Eigen::Matrix<double, kActuated, K, 0, kActuated, T::kMax> x_mat(kActuated, k);
  MotorsByInternal basis(k, m);
  for (Eigen::Index i = 0; i < n; ++i) {
    MotorsBy4 na(k, kActuated);
    Eigen::Matrix<double, 6, K, 0, 6, T::kMax> e(6, k);  // read only with the internal model
    if (g) {
      const Eigen::Index pair = i / s.path_samples, row = g->path_of[pair] * s.path_samples + i % s.path_samples;
      const double * basis_row = g->basis + row * kJoints * kActuated;
      const int * joints = g->joints.data() + pair * k;
      for (Eigen::Index motor = 0; motor < k; ++motor)
        for (int c = 0; c < kActuated; ++c) na(motor, c) = basis_row[joints[motor] * kActuated + c];
      if (s.internal) {
        const double * map_row = g->map + row * 6 * kJoints;
        for (int h = 0; h < 6; ++h)
          for (Eigen::Index motor = 0; motor < k; ++motor) e(h, motor) = map_row[h * kJoints + joints[motor]];
      }
    } else {
      na = Eigen::Map<const Eigen::Matrix<double, K, kActuated, Eigen::RowMajor, T::kMax, kActuated>>(
          n_act.row(i).data(), k, kActuated);
      if (s.internal) {
        e = Eigen::Map<const Eigen::Matrix<double, 6, K, Eigen::RowMajor, 6, T::kMax>>(map.row(i).data(), 6, k);
      }
    }
    const Vector4 b = force.row(i).transpose();
    // u = sqrt(w) tau, B = N_A / sqrt(w); the least-norm solution u_p of B^T u = b, and an
    // orthonormal basis of the internal directions (B^T Z = 0), only where it is used.
    const MotorsBy4 bm = scale.asDiagonal() * na;
    bool have_basis = false;
    MotorVector u_p;
    // B = Q [R; 0]: u_p = Q_1 R^-T b, Z = Q_2, as the reference's U_4 S^-1 V^T b and U[:, 4:];
    // R has B's singular values (the reference's sigma).
    const auto by_qr = [&]() {
      qr.compute(bm);
      q_full.setIdentity(k, k);
      q_full.applyOnTheLeft(qr.householderQ());
      r = qr.matrixQR().template topRows<kActuated>().template triangularView<Eigen::Upper>();
      basis = q_full.template rightCols<T::M>(m);
      have_basis = true;
      const Vector4 y = r.transpose().template triangularView<Eigen::Lower>().solve(b);
      return MotorVector(q_full.template leftCols<kActuated>() * y);
    };
    if (s.with_sigma) {
      u_p = by_qr();
      svd_r.compute(r);  // the costliest step of a free sample: on request only
      out.sigma(i) = svd_r.singularValues()(kActuated - 1);
    } else {
      // Most samples need u_p only: the semi-normal equations u_p = B (B^T B)^-1 b with one
      // step of refinement (as accurate as the QR while cond(B)^2 eps << 1, at a third of its
      // cost); where B is far from well conditioned (the Cholesky factor's diagonal spread
      // beyond 1e5), the QR. With B^T B = L L^T and X = L^-1 B^T (one triangular solve),
      // B (B^T B)^-1 = X^T L^-1 and the projection on B's columns is X^T X.
      gram.compute(bm.transpose() * bm);
      const Vector4 l = gram.matrixLLT().diagonal();
      if (gram.info() == Eigen::Success && l.minCoeff() > 1e-5 * l.maxCoeff()) {
        x_mat = gram.matrixL().solve(bm.transpose());
        u_p = x_mat.transpose() * gram.matrixL().solve(b);
        const Vector4 residual = b - bm.transpose() * u_p;
        u_p += x_mat.transpose() * gram.matrixL().solve(residual);
      } else {
        u_p = by_qr();
      }
    }
    const auto find_basis = [&]() {
      if (have_basis || m == 0) return;
      if (m == 1 && gram.info() == Eigen::Success && !s.with_sigma) {
        // one direction: the projection I - B (B^T B)^-1 B^T of the unit vector it keeps most
        // of (its diagonal sums to 1, so that one keeps at least 1/k), projected twice
        // (orthogonal to B's columns to rounding), normalized
        const MotorVector kept = MotorVector::Ones(k) - x_mat.colwise().squaredNorm().transpose();
        Eigen::Index j = 0;
        kept.maxCoeff(&j);
        MotorVector v = MotorVector::Unit(k, j);
        for (int pass = 0; pass < 2; ++pass) v -= x_mat.transpose() * (x_mat * v);
        basis.col(0) = v.normalized();
        have_basis = true;
      } else {
        by_qr();
      }
    };
    InternalVector z = InternalVector::Zero(m);
    WrenchByInternal f_mat(6, m);
    if (s.target && m) {
      find_basis();
      const WrenchByMotors e_scaled = wrench_scale * e * scale.asDiagonal();
      f_mat = e_scaled * basis;
      const Vector6 reached_p = wrench_scale * offset.row(i).transpose() - e_scaled * u_p;
      // numpy.linalg.pinv(F) @ residual: the least-squares z of least norm
      const Vector6 residual = reached_p - wrench_scale * target.row(i).transpose();
      if (m == 1) {  // F is one column: its pseudo-inverse is f^T / ||f||^2 (0 for f = 0)
        const double ff = f_mat.col(0).squaredNorm();
        z(0) = ff > 0.0 ? f_mat.col(0).dot(residual) / ff : 0.0;
      } else {
        pinv_f.setThreshold(std::max<Eigen::Index>(6, m) * std::numeric_limits<double>::epsilon());
        pinv_f.compute(f_mat);
        z = pinv_f.solve(residual);
      }
    }
    MotorVector tau = (s.target && m ? MotorVector(u_p + basis * z) : u_p).cwiseProduct(scale);
    out.tau_free.row(i) = tau.transpose();
    if (i % s.path_samples == 0) stopped = false;  // a new path
    MotorVector lower, upper;
    if (s.bounded) {
      lower = s.lower.row(i).transpose();
      upper = s.upper.row(i).transpose();
    }
    if (s.bounded && !within(tau, lower, upper, s.bound_tol)) {
      if (stopped) {
        out.status[i] = DistributionStatus::kSkipped;
      } else if (m == 0) {
        out.status[i] = DistributionStatus::kInfeasible;
        stopped = s.stop_at_infeasible;
      } else if (m == 1) {
        find_basis();
        const MotorVector tau_p = u_p.cwiseProduct(scale), d = basis.col(0).cwiseProduct(scale);
        Vector6 a, c;
        if (s.target) {
          c = f_mat.col(0);
          a = wrench_scale * (e * tau_p - (offset.row(i) - target.row(i)).transpose());
        }
        const MotorVector candidate = solve_on_line(tau_p, d, lower, upper, s.weights, s.target ? &a : nullptr,
                                                    s.target ? &c : nullptr, s.bound_tol);
        if (within(candidate, lower, upper, s.bound_tol)) {
          tau = candidate;
          out.status[i] = DistributionStatus::kBounded;
        } else {
          out.status[i] = DistributionStatus::kInfeasible;
          stopped = s.stop_at_infeasible;
        }
      } else {
        // in tau: least tau^T diag(w) tau, N_A^T tau = b, lower <= tau <= upper
        MatrixXd eq_matrix = na.transpose();
        VectorXd eq_rhs = b;
        bool ok = true;
        VectorXd tau_1;
        if (s.target) {
          const MatrixXd e_i = wrench_scale * e;
          const Vector6 miss = wrench_scale * (offset.row(i) - target.row(i)).transpose();
          ok = internal_stage.solve(e_i.transpose() * e_i, -e_i.transpose() * miss, eq_matrix, eq_rhs, lower, upper, s,
                                    tau_1);
          if (ok) {
            // keep the internal wrench reached (its part the internal directions move)
            const MatrixXd moving = moving_directions(f_mat);
            const Eigen::Index kept = moving.cols();
            if (kept) {
              const MatrixXd rows = (basis * moving).transpose() * scale.cwiseInverse().asDiagonal();
              MatrixXd stacked(eq_matrix.rows() + kept, k);
              stacked << eq_matrix, rows;
              VectorXd rhs(eq_rhs.size() + kept);
              rhs << eq_rhs, rows * tau_1;
              eq_matrix.swap(stacked);
              eq_rhs.swap(rhs);
            }
          }
        }
        VectorXd candidate;
        if (ok && eq_matrix.rows() == k) {
          candidate = tau_1;  // the equalities leave one point: the first stage's (the reference's rule)
        } else if (ok) {
          ok = power_stage.solve(s.weights.asDiagonal().toDenseMatrix(), VectorXd::Zero(k), eq_matrix, eq_rhs, lower,
                                 upper, s, candidate);
        }
        if (ok && within(candidate, lower, upper, s.bound_tol)) {
          tau = candidate;
          out.status[i] = DistributionStatus::kBounded;
        } else {
          out.status[i] = DistributionStatus::kInfeasible;
          stopped = s.stop_at_infeasible;
        }
      }
    }
    out.tau.row(i) = tau.transpose();
    if (s.internal) {
      const Vector6 reached = offset.row(i).transpose() - e * tau;
      out.internal.row(i) = reached.transpose();
      if (s.target) out.missing.row(i) = target.row(i) - reached.transpose();
    }
  }
}


extern template void distribute_rows<Eigen::Dynamic>(const RowMatrix &, const RowMatrix &, const RowMatrix &,
                                                     const RowMatrix &, const RowMatrix &,
                                                     const DistributionSettings &, const DistributionGather *,
                                                     DistributionBatch &);

}  // namespace distribution_rows
}  // namespace nao_coop
