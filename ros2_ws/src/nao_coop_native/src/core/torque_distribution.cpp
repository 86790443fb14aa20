// See torque_distribution.hpp; the reference is nao_coop_dynamics/distribution/torque_distribution.py.
// The per-sample work is distribution_rows.hpp's, the QP stage distribution_qp.hpp's.
#include "torque_distribution.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/SVD>

#include "distribution_rows.hpp"

namespace nao_coop {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void check(const RowMatrix & m, Eigen::Index rows, Eigen::Index cols, const char * name) {
  if (m.rows() != rows || m.cols() != cols) {
    throw std::invalid_argument(std::string(name) + ": expected (" + std::to_string(rows) + ", " +
                                std::to_string(cols) + ")");
  }
}

}  // namespace

Eigen::MatrixXd distribution_rows::moving_directions(const Eigen::MatrixXd & f) {
  Eigen::JacobiSVD<Eigen::MatrixXd> svd_f(f, Eigen::ComputeThinV);
  const Eigen::VectorXd & s_f = svd_f.singularValues();
  const double cut = 1e-10 * std::max(1.0, s_f.size() ? s_f.maxCoeff() : 0.0);
  Eigen::Index kept = 0;
  while (kept < s_f.size() && s_f(kept) > cut) ++kept;  // decreasing order
  return svd_f.matrixV().leftCols(kept);
}

DistributionBatch distribute(const RowMatrix & n_act, const RowMatrix & force, const RowMatrix & offset,
                             const RowMatrix & map, const RowMatrix & target, const DistributionSettings & s,
                             const DistributionGather * g) {
  const Eigen::Index k = s.weights.size(), n = force.rows();
  if (k < kActuated || k > kJoints) throw std::invalid_argument("weights: 4 to 10 motors");
  if (g) {
    const auto pairs = static_cast<Eigen::Index>(g->path_of.size());
    if (!g->basis || (s.internal && !g->map)) throw std::invalid_argument("gather: the basis (and map) arrays");
    if (pairs * s.path_samples != n || static_cast<Eigen::Index>(g->joints.size()) != pairs * k) {
      throw std::invalid_argument("gather: pairs * path_samples rows and k joints per pair expected");
    }
    for (const int path : g->path_of)
      if (path < 0 || path >= g->paths) throw std::invalid_argument("gather: a path index out of range");
    for (const int j : g->joints)
      if (j < 0 || j >= kJoints) throw std::invalid_argument("gather: a joint index out of range");
  } else {
    check(n_act, n, k * kActuated, "n_act");
  }
  check(force, n, kActuated, "force");
  if (s.bounded) {
    check(s.lower, n, k, "lower");
    check(s.upper, n, k, "upper");
  }
  if (s.path_samples < 1) throw std::invalid_argument("path_samples: at least 1");
  if (s.target && !s.internal) throw std::invalid_argument("a target needs the internal wrench model");
  if (s.internal) {
    check(offset, n, 6, "offset");
    if (!g) check(map, n, 6 * k, "map");
  }
  if (s.target) check(target, n, 6, "target");

  DistributionBatch out;
  out.tau.resize(n, k);
  out.tau_free.resize(n, k);
  out.status.assign(n, DistributionStatus::kFree);
  out.sigma = Eigen::VectorXd::Constant(n, kNaN);
  out.internal = RowMatrix::Constant(n, 6, kNaN);
  out.missing = RowMatrix::Constant(n, 6, kNaN);
  // one instantiation for every k: sizes bounded by the joint count, so nothing allocates per sample
  distribution_rows::distribute_rows<Eigen::Dynamic>(n_act, force, offset, map, target, s, g, out);
  return out;
}

}  // namespace nao_coop
