// See scheme_minors.hpp.
#include "scheme_minors.hpp"

#include <algorithm>
#include <stdexcept>

namespace nao_coop {

void scheme_torques(const double * basis, const double * g, int samples, int n, int m,
                    const std::vector<MinorLevel> & levels, const std::vector<int> & det_index,
                    const std::vector<int> & numerators, const std::vector<double> & signs, double * tau,
                    double * det) {
  const int rows = n + 1, count = static_cast<int>(det_index.size());
  if (static_cast<int>(levels.size()) != m - 1 || static_cast<int>(signs.size()) != m ||
      static_cast<int>(numerators.size()) != count * m) {
    throw std::invalid_argument("scheme_torques: tables that do not match m");
  }
  // samples in chunks: each sample's levels in small buffers, the last level of the chunk kept
  // minor-major so that tau and det are written in contiguous runs of the chunk's samples
  constexpr int kChunk = 32;
  const int last = static_cast<int>(levels.empty() ? rows : levels.back().rows.size() / levels.back().k);
  std::vector<double> matrix(static_cast<std::size_t>(rows) * m), previous, current;
  std::vector<double> chunk(static_cast<std::size_t>(last) * kChunk);
  for (int t0 = 0; t0 < samples; t0 += kChunk) {
    const int width = std::min(kChunk, samples - t0);
    for (int c = 0; c < width; ++c) {
      const int t = t0 + c;
      for (int r = 0; r < n; ++r) {
        for (int col = 0; col < m; ++col) matrix[r * m + col] = basis[(static_cast<std::size_t>(t) * n + r) * m + col];
      }
      for (int col = 0; col < m; ++col) matrix[n * m + col] = g[static_cast<std::size_t>(t) * m + col];
      previous.assign(rows, 0.0);
      for (int r = 0; r < rows; ++r) previous[r] = matrix[r * m];  // the 1 x 1 minors: column 0
      for (const MinorLevel & level : levels) {
        const int k = level.k, minors = static_cast<int>(level.rows.size()) / k;
        current.assign(minors, 0.0);
        for (int i = 0; i < minors; ++i) {
          double sum = 0.0;  // det(R) = sum_j sign_j M[R_j, k-1] det(R without R_j)
          for (int j = 0; j < k; ++j) {
            sum += level.sign[j] * matrix[level.rows[i * k + j] * m + (k - 1)] * previous[level.sub[i * k + j]];
          }
          current[i] = sum;
        }
        previous.swap(current);
      }
      for (int i = 0; i < last; ++i) chunk[static_cast<std::size_t>(i) * kChunk + c] = previous[i];
    }
    for (int sc = 0; sc < count; ++sc) {
      const double * d = &chunk[static_cast<std::size_t>(det_index[sc]) * kChunk];
      double * det_out = det + static_cast<std::size_t>(sc) * samples + t0;
      for (int c = 0; c < width; ++c) det_out[c] = d[c];
      for (int i = 0; i < m; ++i) {
        const double * num = &chunk[static_cast<std::size_t>(numerators[sc * m + i]) * kChunk];
        double * out = tau + (static_cast<std::size_t>(sc) * m + i) * samples + t0;
        for (int c = 0; c < width; ++c) out[c] = num[c] * signs[i] / d[c];
      }
    }
  }
}

}  // namespace nao_coop
