// nao_coop_native.distribute and its result (torque_distribution.hpp).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <vector>

#include "../core/torque_distribution.hpp"
#include "bindings.hpp"
#include "fields.hpp"
#include "numpy_io.hpp"

namespace py = pybind11;

namespace nao_coop {

void bind_distribution(py::module_ & m) {
  using namespace numpy_io;
  fields::Struct<DistributionBatch>(m, "DistributionBatch", "The torque distribution of a batch, one row per sample.")
      .field("tau", &DistributionBatch::tau, "(n, k) the torques")
      .field("tau_free", &DistributionBatch::tau_free, "(n, k) the torques without the bounds")
      .field("status", &DistributionBatch::status, "(n,) DistributionStatus codes")
      .field("sigma", &DistributionBatch::sigma, "(n,) smallest singular value of N_A / sqrt(w) (NaN unless asked)")
      .field("internal", &DistributionBatch::internal, "(n, 6) the internal wrench reached (NaN without the model)")
      .field("missing", &DistributionBatch::missing, "(n, 6) target minus reached (NaN without a target)")
      .done();
  m.def(
      "distribute",
      [](const Array & n_act_in, const Array & force_in, const Array & weights, py::object lower, py::object upper,
         py::object offset_in, py::object map_in, py::object target_in, bool stop_at_infeasible,
         Eigen::Index path_samples, bool with_sigma, const Array & wrench_scale, double qp_eps,
         double qp_eps_infeasible, int qp_max_iter, double bound_tol, double feasibility_tol, py::object paths_basis,
         py::object paths_map, py::object joints, py::object path_of) {
        // the batched torque distribution (see torque_distribution.hpp); samples in rows; with
        // paths_basis (paths * path_samples, 40), N_A and E are gathered (DistributionGather)
        DistributionSettings s;
        const Eigen::Index k = weights.size();
        if (weights.ndim() != 1 || k < kActuated || k > kJoints) throw std::invalid_argument("weights: 4 to 10 values");
        s.weights = Eigen::Map<const Eigen::VectorXd>(weights.data(), k);
        s.bounded = !lower.is_none();
        if (s.bounded) {
          s.lower = in_rows(lower.cast<Array>(), k, "lower", 0);
          s.upper = in_rows(upper.cast<Array>(), k, "upper", 0);
        }
        if (path_samples < 1) throw std::invalid_argument("path_samples: at least 1");
        s.path_samples = path_samples;
        s.internal = !offset_in.is_none();
        s.target = !target_in.is_none();
        s.stop_at_infeasible = stop_at_infeasible;
        s.with_sigma = with_sigma;
        s.wrench_scale = in<6>(wrench_scale, "wrench_scale");
        s.qp_eps = qp_eps;
        s.qp_eps_infeasible = qp_eps_infeasible;
        s.qp_max_iter = qp_max_iter;
        s.bound_tol = bound_tol;
        s.feasibility_tol = feasibility_tol;
        const bool gathered = !paths_basis.is_none();
        DistributionGather gather;
        Array basis_view, map_view;  // alive for the call: gather points into them
        if (gathered) {
          basis_view = paths_basis.cast<Array>();
          if (basis_view.ndim() != 2 || basis_view.shape(1) != kJoints * kActuated) {
            throw std::invalid_argument("paths_basis: expected (rows, 40)");
          }
          gather.basis = basis_view.data();
          gather.paths = basis_view.shape(0) / path_samples;
          if (gather.paths * path_samples != basis_view.shape(0)) {
            throw std::invalid_argument("paths_basis: whole paths of path_samples rows expected");
          }
          if (s.internal) {
            map_view = paths_map.cast<Array>();
            if (map_view.ndim() != 2 || map_view.shape(0) != basis_view.shape(0) || map_view.shape(1) != 6 * kJoints) {
              throw std::invalid_argument("paths_map: expected (rows of paths_basis, 60)");
            }
            gather.map = map_view.data();
          }
          gather.joints = joints.cast<std::vector<int>>();
          gather.path_of = path_of.cast<std::vector<int>>();
        }
        const RowMatrix n_act = gathered ? RowMatrix() : in_rows(n_act_in, k * kActuated, "n_act", 0);
        const RowMatrix force = in_rows(force_in, kActuated, "force", 0);
        RowMatrix offset, map, target;
        if (s.internal) {
          offset = in_rows(offset_in.cast<Array>(), 6, "offset", 0);
          if (!gathered) map = in_rows(map_in.cast<Array>(), 6 * k, "map", 0);
        }
        if (s.target) target = in_rows(target_in.cast<Array>(), 6, "target", 0);
        DistributionBatch o;
        {
          py::gil_scoped_release release;
          o = distribute(n_act, force, offset, map, target, s, gathered ? &gather : nullptr);
        }
        return o;
      },
      py::arg("n_act"), py::arg("force"), py::arg("weights"), py::arg("lower"), py::arg("upper"), py::arg("offset"),
      py::arg("map"), py::arg("target"), py::arg("stop_at_infeasible"), py::arg("path_samples"), py::arg("with_sigma"),
      py::arg("wrench_scale"), py::arg("qp_eps"), py::arg("qp_eps_infeasible"), py::arg("qp_max_iter"),
      py::arg("bound_tol"), py::arg("feasibility_tol"), py::arg("paths_basis") = py::none(),
      py::arg("paths_map") = py::none(), py::arg("joints") = py::none(), py::arg("path_of") = py::none());
}

}  // namespace nao_coop
