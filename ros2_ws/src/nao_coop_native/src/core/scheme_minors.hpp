// Every scheme's torques on one motion by Cramer's rule over the minors of [N; g^T], the
// column-by-column Laplace expansion of nao_coop_dynamics.model.every_scheme_torques (its
// reference, tested against it), sample by sample: a level of minors stays in the cache, where
// numpy's version streams arrays of every sample through memory. No Pinocchio, no Python.
#pragma once

#include <vector>

namespace nao_coop {

// The expansion's index tables (MinorTable.levels): for the level of k x k minors, each minor's
// k rows of the (n+1) x m matrix, the index in the previous level of the minor without each
// row, and the cofactor signs. Row-major (minors, k) integer tables.
struct MinorLevel {
  int k = 0;
  std::vector<int> rows, sub;
  std::vector<double> sign;
};

// basis: (samples, n, m) and g: (samples, m), C order; det_index: S minors; numerators: (S, m)
// minors; signs: m. Writes tau (S, m, samples) and det (S, samples), C order.
void scheme_torques(const double * basis, const double * g, int samples, int n, int m,
                    const std::vector<MinorLevel> & levels, const std::vector<int> & det_index,
                    const std::vector<int> & numerators, const std::vector<double> & signs, double * tau,
                    double * det);

}  // namespace nao_coop
