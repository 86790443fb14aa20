// The status enums as Python enum.IntEnum classes: the names of the Python cores' enums (their
// members' values there are the strings written to CSV; here, the C++ codes).
#include <pybind11/native_enum.h>

#include "../core/types.hpp"
#include "bindings.hpp"

namespace py = pybind11;

namespace nao_coop {

void bind_enums(py::module_ & m) {
  py::native_enum<ClosureStatus>(m, "ClosureStatus", "enum.IntEnum", "The outcome of a position solve.")
      .value("OK", ClosureStatus::kOk)
      .value("SINGULAR", ClosureStatus::kSingular)
      .value("UNREACHABLE", ClosureStatus::kUnreachable)
      .finalize();
  py::native_enum<DynamicsStatus>(m, "DynamicsStatus", "enum.IntEnum", "The outcome of an inverse-dynamics evaluation.")
      .value("OK", DynamicsStatus::kOk)
      .value("NEAR_SINGULAR", DynamicsStatus::kNearSingular)
      .value("SINGULAR", DynamicsStatus::kSingular)
      .finalize();
  py::native_enum<PathStatus>(m, "PathStatus", "enum.IntEnum", "The outcome of one path of the study.")
      .value("OK", PathStatus::kOk)
      .value("CLOSURE_FAILURE", PathStatus::kClosureFailure)
      .value("BRANCH_JUMP", PathStatus::kBranchJump)
      .finalize();
  py::native_enum<DistributionStatus>(m, "DistributionStatus", "enum.IntEnum",
                                      "The outcome of one sample of the torque distribution.")
      .value("FREE", DistributionStatus::kFree)
      .value("BOUNDED", DistributionStatus::kBounded)
      .value("INFEASIBLE", DistributionStatus::kInfeasible)
      .value("SKIPPED", DistributionStatus::kSkipped)
      .finalize();
}

}  // namespace nao_coop
