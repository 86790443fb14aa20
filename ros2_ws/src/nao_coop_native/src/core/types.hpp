// The sizes, the Eigen types, the actuation scheme and the status enums that every part of the
// compiled kernel shares (no Pinocchio here). The enums' names and order are those of the Python
// cores' (closure.ClosureStatus, clidm.DynamicsStatus, path_status.PathStatus,
// torque_distribution's FREE/BOUNDED/INFEASIBLE/SKIPPED); tests/dynamics/test_nao_coop_native.py checks it.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

namespace nao_coop {

constexpr int kJoints = 10;
constexpr int kActuated = 4;
constexpr int kDependent = 6;

using Vector10 = Eigen::Matrix<double, kJoints, 1>;
using Vector6 = Eigen::Matrix<double, 6, 1>;
using Vector4 = Eigen::Matrix<double, kActuated, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Matrix6x10 = Eigen::Matrix<double, 6, kJoints>;
using Matrix6x4 = Eigen::Matrix<double, 6, kActuated>;
using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using JointMask = std::array<bool, kJoints>;

// The outcome of a position solve.
enum class ClosureStatus { kOk = 0, kSingular = 1, kUnreachable = 2 };
// The outcome of an inverse-dynamics evaluation (CLIDM, a control cycle).
enum class DynamicsStatus { kOk = 0, kNearSingular = 1, kSingular = 2 };
// The outcome of one path of the study.
enum class PathStatus { kOk = 0, kClosureFailure = 1, kBranchJump = 2 };
// The outcome of one sample of the torque distribution.
enum class DistributionStatus { kFree = 0, kBounded = 1, kInfeasible = 2, kSkipped = 3 };

// An actuation scheme: the 4 actuated and the 6 dependent joints, 0-based, increasing.
struct Scheme {
  std::array<int, kActuated> act;
  std::array<int, kDependent> dep;
};

// The scheme actuating ``actuated`` (4 distinct joints of 0-9); std::invalid_argument otherwise.
Scheme make_scheme(const std::vector<int> & actuated);

// A rigid body's inertia: mass, centre of mass and rotational inertia about it (pin.Inertia's).
struct BodyInertia {
  double mass = 0.0;
  Eigen::Vector3d lever = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotational = Eigen::Matrix3d::Zero();
};

}  // namespace nao_coop
