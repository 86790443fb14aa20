// nao_coop_dynamics.native: the Python binding of chain.hpp. Called through
// nao_coop_dynamics.kernel (typed wrapper), never directly. The closure's methods are
// bound by nao_coop_kinematics' closure_bindings.hpp, as in its own native module; arrays
// cross as in its numpy_io.hpp.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>

#include "chain.hpp"
#include "closure_bindings.hpp"
#include "numpy_io.hpp"
#include "torque_distribution.hpp"

namespace py = pybind11;
using namespace nao_coop;

namespace {

using namespace numpy_io;

std::array<bool, kJoints> mask(const std::vector<bool> & values) {
  if (values.size() != kJoints) throw std::invalid_argument("passive: 10 booleans expected");
  std::array<bool, kJoints> out;
  for (int j = 0; j < kJoints; ++j) out[j] = values[j];
  return out;
}

// object: (mass, lever (3), rotational (3x3)) in frame_11's joint
BodyInertia body_inertia(const py::object & object) {
  BodyInertia inertia;
  const py::tuple t = object.cast<py::tuple>();
  inertia.mass = t[0].cast<double>();
  inertia.lever = in<3>(t[1].cast<Array>(), "lever");
  const Array rotational = t[2].cast<Array>();
  if (rotational.ndim() != 2 || rotational.shape(0) != 3 || rotational.shape(1) != 3) {
    throw std::invalid_argument("rotational: expected a 3x3 matrix");
  }
  inertia.rotational = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(rotational.data());
  return inertia;
}

}  // namespace

PYBIND11_MODULE(native, m) {
  m.doc() = "Compiled kernel of the closed two-arm chain (see nao_coop_dynamics.kernel).";

  py::class_<Chain, std::unique_ptr<Chain>> cls(m, "Chain");
  bind_closure<Chain>(cls);
  cls.def(py::init(&make_chain), py::arg("model_text"), py::arg("frame_10"), py::arg("frame_11"),
           py::arg("length_scale"), py::arg("singular_sigma"))
      .def_property_readonly("nv", &Chain::nv)
      .def_property_readonly("nframes", &Chain::nframes)
      .def("inertia",
           [](const Chain & c, int joint) {
             double mass;
             Eigen::Vector3d lever;
             Eigen::Matrix3d rotational;
             c.inertia(joint, mass, lever, rotational);
             return py::make_tuple(mass, out(lever), out(rotational));
           })
      .def("rnea",
           [](Chain & c, const Array & q, const Array & qd, const Array & qdd) {
             return out(c.rnea(in<10>(q, "q"), in<10>(qd, "qd"), in<10>(qdd, "qdd")));
           })
      .def("frame_placement",
           [](Chain & c, const Array & q, const std::string & frame) {
             return out(c.frame_placement(in<10>(q, "q"), frame));
           })
      .def("clidm",
           [](Chain & c, const Array & q, const Array & qd, const Array & qdd, const std::vector<int> & act,
              double viscous, double coulomb, double near_singular_sigma) {
             Vector10 tau, gamma;
             double sigma;
             const int status = c.clidm(in<10>(q, "q"), in<10>(qd, "qd"), in<10>(qdd, "qdd"), make_scheme(act),
                                        viscous, coulomb, near_singular_sigma, tau, gamma, sigma);
             return py::make_tuple(out(tau), status, sigma, out(gamma));
           })
      .def("clidm_path",
           [](Chain & c, const Array & q_in, const Array & qd_in, const Array & qdd_in, const std::vector<int> & act,
              double viscous, double coulomb, double near_singular_sigma) {
             // the CLIDM at every sample of a path in one call: (samples, 10) each
             const RowMatrix q = in_rows(q_in, kJoints, "q");
             const RowMatrix qd = in_rows(qd_in, kJoints, "qd"), qdd = in_rows(qdd_in, kJoints, "qdd");
             if (qd.rows() != q.rows() || qdd.rows() != q.rows()) {
               throw std::invalid_argument("q, qd, qdd: expected the same number of samples");
             }
             const Scheme scheme = make_scheme(act);
             RowMatrix tau(q.rows(), kJoints);
             Eigen::VectorXd sigma(q.rows());
             Eigen::VectorXi status(q.rows());
             {
               py::gil_scoped_release release;
               Vector10 tau_k, gamma;
               for (Eigen::Index k = 0; k < q.rows(); ++k) {
                 status(k) = c.clidm(q.row(k).transpose(), qd.row(k).transpose(), qdd.row(k).transpose(), scheme,
                                     viscous, coulomb, near_singular_sigma, tau_k, gamma, sigma(k));
                 tau.row(k) = tau_k.transpose();
               }
             }
             return py::make_tuple(out(tau), out_int(status), out(sigma));
           })
      .def("evaluate_path",
           [](Chain & c, const Array & q_start, const Array & q_end, const std::vector<int> & act, double t_final,
              int samples, double viscous, double coulomb, double near_singular_sigma, double branch_jump,
              const Array & lower, const Array & upper, const Array & peak, const Array & nominal,
              const Array & speed, bool keep_samples, bool keep_redundant, bool with_internal, py::object object) {
             if (samples < 3) throw std::invalid_argument("samples: at least 3");
             PathSettings s;
             s.t_final = t_final;
             s.samples = samples;
             s.viscous = viscous;
             s.coulomb = coulomb;
             s.near_singular_sigma = near_singular_sigma;
             s.branch_jump = branch_jump;
             s.lower = in<10>(lower, "lower");
             s.upper = in<10>(upper, "upper");
             s.peak = in<10>(peak, "peak");
             s.nominal = in<10>(nominal, "nominal");
             s.speed = in<10>(speed, "speed");
             s.keep_samples = keep_samples;
             s.keep_redundant = keep_redundant;
             s.with_internal = with_internal;
             if (!object.is_none()) s.object = body_inertia(object);
             const Vector10 start = in<10>(q_start, "q_start"), end = in<10>(q_end, "q_end");
             const Scheme scheme = make_scheme(act);
             PathOutcome o;
             {
               py::gil_scoped_release release;
               o = c.evaluate_path(start, end, scheme, s);
             }
             py::dict d;
             d["status"] = o.status;
             d["failed_sample"] = o.failed_sample;
             d["jump"] = o.jump;
             d["end_on_other_branch"] = o.end_on_other_branch;
             d["near_singular"] = o.near_singular;
             d["out_of_range"] = o.out_of_range;
             d["min_sigma"] = o.min_sigma;
             d["eta"] = o.eta;
             d["peak_exceeded"] = o.peak_exceeded;
             d["nominal_exceeded"] = o.nominal_exceeded;
             d["speed_exceeded"] = o.speed_exceeded;
             d["max_torque_ratio"] = o.max_torque_ratio;
             if (keep_samples && o.q.size()) {
               d["q"] = out(o.q);
               d["qd"] = out(o.qd);
               d["qdd"] = out(o.qdd);
               d["tau"] = out(o.tau);
             }
             if (keep_redundant && o.redundant.basis.size()) {
               d["basis"] = out(o.redundant.basis);
               if (with_internal) {
                 d["internal_offset"] = out(o.redundant.offset);
                 d["left_map"] = out(o.redundant.left_map);
               }
             }
             return d;
           },
           py::arg("q_start"), py::arg("q_end"), py::arg("act"), py::arg("t_final"), py::arg("samples"),
           py::arg("viscous"), py::arg("coulomb"), py::arg("near_singular_sigma"), py::arg("branch_jump"),
           py::arg("lower"), py::arg("upper"), py::arg("peak"), py::arg("nominal"), py::arg("speed"),
           py::arg("keep_samples"), py::arg("keep_redundant") = false, py::arg("with_internal") = false,
           py::arg("object") = py::none())
      .def("redundant_path_arrays",
           [](Chain & c, const Array & q_in, const Array & qd_in, const Array & qdd_in, const std::vector<int> & act,
              bool with_internal, py::object object) {
             // object: None (massless) or (mass, lever (3), rotational (3x3)) in frame_11's joint
             const RowMatrix q = in_rows(q_in, kJoints, "q");
             const RowMatrix qd = in_rows(qd_in, kJoints, "qd"), qdd = in_rows(qdd_in, kJoints, "qdd");
             if (qd.rows() != q.rows() || qdd.rows() != q.rows()) {
               throw std::invalid_argument("q, qd, qdd: expected the same number of samples");
             }
             const bool has_object = !object.is_none();
             const BodyInertia inertia = has_object ? body_inertia(object) : BodyInertia();
             const Scheme scheme = make_scheme(act);
             RedundantPathArrays o;
             {
               py::gil_scoped_release release;
               o = c.redundant_path_arrays(q, qd, qdd, scheme, with_internal, has_object ? &inertia : nullptr);
             }
             if (!with_internal) return py::tuple(py::make_tuple(out(o.basis), py::none(), py::none()));
             return py::tuple(py::make_tuple(out(o.basis), out(o.offset), out(o.left_map)));
           })
      .def("control_cycle",
           [](Chain & c, const Array & q, const Array & qd, const Array & q_ref, const Array & qd_ref,
              const Array & qdd_ref, const std::vector<int> & act, double kp, double kd, const Array & peak,
              double near_singular_sigma) {
             const ControlOutcome o = c.control_cycle(in<10>(q, "q"), in<10>(qd, "qd"), in<10>(q_ref, "q_ref"),
                                                      in<10>(qd_ref, "qd_ref"), in<10>(qdd_ref, "qdd_ref"),
                                                      make_scheme(act), kp, kd, in<10>(peak, "peak"),
                                                      near_singular_sigma);
             py::array_t<bool> saturated(kJoints);
             for (int j = 0; j < kJoints; ++j) saturated.mutable_data()[j] = o.saturated[j];
             return py::make_tuple(out(o.tau), saturated, o.tracking_error, o.status, o.sigma);
           })
      .def("kkt",
           [](Chain & c, const Array & q, const Array & qd, const Array & tau, const std::vector<bool> & passive,
              double viscous, double coulomb) {
             const KktOutcome o =
                 c.kkt(in<10>(q, "q"), in<10>(qd, "qd"), in<10>(tau, "tau"), mask(passive), viscous, coulomb);
             return py::make_tuple(out(o.qdd), out(o.constraint_force));
           })
      .def("accelerations_path",
           [](Chain & c, const Array & q_in, const Array & qd_in, const Array & tau_in, const std::vector<bool> & passive,
              double viscous, double coulomb, const std::string & method) {
             // the direct dynamics at many states in one call: "kkt" or "constraint_dynamics"
             const RowMatrix q = in_rows(q_in, kJoints, "q");
             const RowMatrix qd = in_rows(qd_in, kJoints, "qd"), tau = in_rows(tau_in, kJoints, "tau");
             if (qd.rows() != q.rows() || tau.rows() != q.rows()) {
               throw std::invalid_argument("q, qd, tau: expected the same number of states");
             }
             const bool kkt = method == "kkt";
             if (!kkt && method != "constraint_dynamics") {
               throw std::invalid_argument("method: kkt or constraint_dynamics, not " + method);
             }
             const std::array<bool, kJoints> passive_mask = mask(passive);
             RowMatrix qdd(q.rows(), kJoints);
             {
               py::gil_scoped_release release;
               for (Eigen::Index k = 0; k < q.rows(); ++k) {
                 const Vector10 qk = q.row(k).transpose(), vk = qd.row(k).transpose(), tk = tau.row(k).transpose();
                 qdd.row(k) = (kkt ? c.kkt(qk, vk, tk, passive_mask, viscous, coulomb).qdd
                                   : c.constrained_accelerations(qk, vk, tk, passive_mask, viscous, coulomb))
                                  .transpose();
               }
             }
             return out(qdd);
           })
      .def("project",
           [](Chain & c, const Array & q_in, const Array & qd_in, double tol, int max_iterations) {
             Vector10 q = in<10>(q_in, "q"), qd = in<10>(qd_in, "qd");
             double residual;
             c.project(q, qd, residual, tol, max_iterations);
             return py::make_tuple(out(q), out(qd), residual);
           })
      .def("step",
           [](Chain & c, const Array & q_in, const Array & qd_in, const Array & tau_in, double dt,
              const std::vector<bool> & passive, double viscous, double coulomb, int steps) {
             // ``steps`` RK4 steps under constant tau, each projected: one call per driver cycle
             Vector10 q = in<10>(q_in, "q"), qd = in<10>(qd_in, "qd");
             const Vector10 tau = in<10>(tau_in, "tau");
             const std::array<bool, kJoints> passive_mask = mask(passive);
             double residual = 0.0;
             for (int i = 0; i < steps; ++i) residual = c.step(q, qd, tau, dt, passive_mask, viscous, coulomb);
             return py::make_tuple(out(q), out(qd), residual);
           });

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
        return py::make_tuple(out(o.tau), out(o.tau_free), out_int(o.status), out(o.sigma),
                              out(o.internal), out(o.missing));
      },
      py::arg("n_act"), py::arg("force"), py::arg("weights"), py::arg("lower"), py::arg("upper"), py::arg("offset"),
      py::arg("map"), py::arg("target"), py::arg("stop_at_infeasible"), py::arg("path_samples"), py::arg("with_sigma"),
      py::arg("wrench_scale"), py::arg("qp_eps"), py::arg("qp_eps_infeasible"), py::arg("qp_max_iter"),
      py::arg("bound_tol"), py::arg("feasibility_tol"), py::arg("paths_basis") = py::none(),
      py::arg("paths_map") = py::none(), py::arg("joints") = py::none(), py::arg("path_of") = py::none());
}
