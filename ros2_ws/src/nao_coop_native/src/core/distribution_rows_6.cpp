// distribution_rows.hpp's work for k = 6.
#include "distribution_rows.hpp"

namespace nao_coop {
namespace distribution_rows {

template void distribute_rows<6>(const RowMatrix &, const RowMatrix &, const RowMatrix &, const RowMatrix &,
                                   const RowMatrix &, const DistributionSettings &, const DistributionGather *,
                                   DistributionBatch &);

}  // namespace distribution_rows
}  // namespace nao_coop
