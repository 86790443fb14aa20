// distribution_rows.hpp's work, for every k (4 to 10 motors).
#include "distribution_rows.hpp"

namespace nao_coop {
namespace distribution_rows {

template void distribute_rows<Eigen::Dynamic>(const RowMatrix &, const RowMatrix &, const RowMatrix &, const RowMatrix &,
                                   const RowMatrix &, const DistributionSettings &, const DistributionGather *,
                                   DistributionBatch &);

}  // namespace distribution_rows
}  // namespace nao_coop
