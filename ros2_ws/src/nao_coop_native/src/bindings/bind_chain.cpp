// nao_coop_native.Chain and its results (chain.hpp and its parts).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "../core/chain.hpp"
#include "bindings.hpp"
#include "fields.hpp"
#include "numpy_io.hpp"

namespace py = pybind11;

namespace nao_coop {

namespace {

using namespace numpy_io;

JointMask mask(const std::vector<bool> & values) {
  if (values.size() != kJoints) throw std::invalid_argument("passive: 10 booleans expected");
  JointMask out;
  for (int j = 0; j < kJoints; ++j) out[j] = values[j];
  return out;
}

// object: (mass, lever (3), rotational (3x3)) in frame_11's joint
BodyInertia body_inertia(const py::object & object) {
  BodyInertia inertia;
  const py::tuple t = object.cast<py::tuple>();
  if (t.size() != 3) throw std::invalid_argument("object: (mass, lever, rotational) expected");
  inertia.mass = t[0].cast<double>();
  inertia.lever = in<3>(t[1].cast<Array>(), "lever");
  const Array rotational = t[2].cast<Array>();
  if (rotational.ndim() != 2 || rotational.shape(0) != 3 || rotational.shape(1) != 3) {
    throw std::invalid_argument("rotational: expected a 3x3 matrix");
  }
  inertia.rotational = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(rotational.data());
  return inertia;
}

// (rows, 10) each, with the same number of rows (``what``: samples, states)
void same_rows(const RowMatrix & a, const RowMatrix & b, const RowMatrix & c, const char * names, const char * what) {
  if (b.rows() != a.rows() || c.rows() != a.rows()) {
    throw std::invalid_argument(std::string(names) + ": expected the same number of " + what);
  }
}

void bind_results(py::module_ & m) {
  using fields::Struct;
  Struct<BodyInertia>(m, "BodyInertia", "A rigid body's inertia (Chain.inertia).")
      .field("mass", &BodyInertia::mass, "kg")
      .field("lever", &BodyInertia::lever, "the centre of mass (3), m")
      .field("rotational", &BodyInertia::rotational, "the rotational inertia about it (3x3)")
      .done();
  Struct<ClidmOutcome>(m, "ClidmOutcome", "CLIDM at one state (Chain.clidm).")
      .field("tau", &ClidmOutcome::tau, "the 10 torques (zero on passive joints, NaN when singular)")
      .field("gamma", &ClidmOutcome::gamma, "the tree's RNEA torques")
      .field("status", &ClidmOutcome::status, "a DynamicsStatus")
      .field("sigma", &ClidmOutcome::sigma, "smallest singular value of J_s,dep")
      .done();
  Struct<ClidmPath>(m, "ClidmPath", "The CLIDM at every sample of a path (Chain.clidm_path).")
      .field("tau", &ClidmPath::tau, "(samples, 10)")
      .field("status", &ClidmPath::status, "(samples,) DynamicsStatus codes")
      .field("sigma", &ClidmPath::sigma, "(samples,)")
      .done();
  Struct<KktOutcome>(m, "KktOutcome", "The KKT direct dynamics (Chain.kkt).")
      .field("qdd", &KktOutcome::qdd, "the 10 accelerations")
      .field("constraint_force", &KktOutcome::constraint_force, "the constraint wrench on frame 10 (world axes)")
      .done();
  Struct<ProjectedState>(m, "ProjectedState", "A state on the closure (Chain.project, Chain.step).")
      .field("q", &ProjectedState::q, "10 positions")
      .field("qd", &ProjectedState::qd, "10 rates")
      .field("residual", &ProjectedState::residual, "the closure residual at q (m and rad)")
      .done();
  Struct<ControlOutcome>(m, "ControlOutcome", "One control cycle (Chain.control_cycle).")
      .field("tau", &ControlOutcome::tau, "10 torques, zero on passive joints, clamped at the peak")
      .field("saturated", &ControlOutcome::saturated, "10 booleans: which joints the clamp cut")
      .field("tracking_error", &ControlOutcome::tracking_error, "|q_ref - q| over the actuated joints (rad)")
      .field("status", &ControlOutcome::status, "a DynamicsStatus (SINGULAR: tau is zero)")
      .field("sigma", &ControlOutcome::sigma, "smallest singular value of J_s,dep")
      .done();
  Struct<RedundantPathArrays>(m, "RedundantPathArrays", "The redundant study's arrays along a path.")
      .field("basis", &RedundantPathArrays::basis, "(samples, 40): N = [I; W] (10x4) row-major")
      .optional("offset", &RedundantPathArrays::offset, "(samples, 6), or None without the internal model")
      .optional("left_map", &RedundantPathArrays::left_map, "(samples, 60), or None without the internal model")
      .done();
  Struct<PathOutcome>(m, "PathOutcome", "The study's evaluation of one path (Chain.evaluate_path).")
      .field("status", &PathOutcome::status, "a PathStatus")
      .field("failed_sample", &PathOutcome::failed_sample, "where a closure failure or a jump happened, else -1")
      .field("jump", &PathOutcome::jump, "the jump's size (rad)")
      .field("end_on_other_branch", &PathOutcome::end_on_other_branch, "the path ends on another branch")
      .field("near_singular", &PathOutcome::near_singular, "sigma fell below the near-singular threshold")
      .field("out_of_range", &PathOutcome::out_of_range, "a joint left its range")
      .field("min_sigma", &PathOutcome::min_sigma, "smallest sigma along the path")
      .field("eta", &PathOutcome::eta, "the power loss (eq. 48)")
      .field("peak_exceeded", &PathOutcome::peak_exceeded, "a torque above its peak")
      .field("nominal_exceeded", &PathOutcome::nominal_exceeded, "a torque above its nominal value")
      .field("speed_exceeded", &PathOutcome::speed_exceeded, "a rate above its limit")
      .field("max_torque_ratio", &PathOutcome::max_torque_ratio, "largest |tau| / peak over the actuated joints")
      .optional("q", &PathOutcome::q, "(samples, 10) with keep_samples, else None")
      .optional("qd", &PathOutcome::qd, "(samples, 10) with keep_samples, else None")
      .optional("qdd", &PathOutcome::qdd, "(samples, 10) with keep_samples, else None")
      .optional("tau", &PathOutcome::tau, "(samples, 10) with keep_samples, else None")
      .field("redundant", &PathOutcome::redundant, "a RedundantPathArrays (empty basis without keep_redundant)")
      .done();
}

}  // namespace

void bind_chain(py::module_ & m) {
  bind_results(m);
  py::class_<Chain>(m, "Chain", "The compiled closed chain of one grasped model: closure and dynamics.")
      .def(py::init<const std::string &, const std::string &, const std::string &, double, double>(),
           py::arg("model_text"), py::arg("frame_10"), py::arg("frame_11"), py::arg("length_scale"),
           py::arg("singular_sigma"))
      .def_property_readonly("closure", &Chain::closure, py::return_value_policy::reference_internal,
                             "its Closure (the same workspace)")
      .def_property_readonly("nv", [](Chain & c) { return c.dynamics().nv(); })
      .def_property_readonly("nframes", [](Chain & c) { return c.dynamics().nframes(); })
      .def("inertia", [](Chain & c, int joint) { return c.dynamics().inertia(joint); })
      .def("rnea",
           [](Chain & c, const Array & q, const Array & qd, const Array & qdd) {
             return out(c.dynamics().rnea(in<10>(q, "q"), in<10>(qd, "qd"), in<10>(qdd, "qdd")));
           })
      .def("frame_placement",
           [](Chain & c, const Array & q, const std::string & frame) {
             return out(c.dynamics().frame_placement(in<10>(q, "q"), frame));
           })
      .def("clidm",
           [](Chain & c, const Array & q, const Array & qd, const Array & qdd, const std::vector<int> & act,
              double viscous, double coulomb, double near_singular_sigma) {
             return c.dynamics().clidm(in<10>(q, "q"), in<10>(qd, "qd"), in<10>(qdd, "qdd"), make_scheme(act),
                                       viscous, coulomb, near_singular_sigma);
           })
      .def("clidm_path",
           [](Chain & c, const Array & q_in, const Array & qd_in, const Array & qdd_in, const std::vector<int> & act,
              double viscous, double coulomb, double near_singular_sigma) {
             // the CLIDM at every sample of a path in one call: (samples, 10) each
             const RowMatrix q = in_rows(q_in, kJoints, "q");
             const RowMatrix qd = in_rows(qd_in, kJoints, "qd"), qdd = in_rows(qdd_in, kJoints, "qdd");
             same_rows(q, qd, qdd, "q, qd, qdd", "samples");
             const Scheme scheme = make_scheme(act);
             ClidmPath o{RowMatrix(q.rows(), kJoints), std::vector<DynamicsStatus>(q.rows()),
                         Eigen::VectorXd(q.rows())};
             py::gil_scoped_release release;
             for (Eigen::Index k = 0; k < q.rows(); ++k) {
               const ClidmOutcome one = c.dynamics().clidm(q.row(k).transpose(), qd.row(k).transpose(),
                                                           qdd.row(k).transpose(), scheme, viscous, coulomb,
                                                           near_singular_sigma);
               o.tau.row(k) = one.tau.transpose();
               o.status[k] = one.status;
               o.sigma(k) = one.sigma;
             }
             return o;
           })
      .def(
          "evaluate_path",
          [](Chain & c, const Array & q_start, const Array & q_end, const std::vector<int> & act, double t_final,
             int samples, double viscous, double coulomb, double near_singular_sigma, double branch_jump,
             const Array & lower, const Array & upper, const Array & peak, const Array & nominal, const Array & speed,
             bool keep_samples, bool keep_redundant, bool with_internal, py::object object) {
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
            py::gil_scoped_release release;
            return c.paths().evaluate_path(start, end, scheme, s);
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
             same_rows(q, qd, qdd, "q, qd, qdd", "samples");
             const bool has_object = !object.is_none();
             const BodyInertia inertia = has_object ? body_inertia(object) : BodyInertia();
             const Scheme scheme = make_scheme(act);
             py::gil_scoped_release release;
             return c.paths().redundant_path_arrays(q, qd, qdd, scheme, with_internal, has_object ? &inertia : nullptr);
           })
      .def("control_cycle",
           [](Chain & c, const Array & q, const Array & qd, const Array & q_ref, const Array & qd_ref,
              const Array & qdd_ref, const std::vector<int> & act, double kp, double kd, const Array & peak,
              double near_singular_sigma, const Array & gamma_extra) {
             return c.control().cycle(in<10>(q, "q"), in<10>(qd, "qd"), in<10>(q_ref, "q_ref"),
                                      in<10>(qd_ref, "qd_ref"), in<10>(qdd_ref, "qdd_ref"), make_scheme(act), kp, kd,
                                      in<10>(peak, "peak"), near_singular_sigma, in<10>(gamma_extra, "gamma_extra"));
           })
      .def("kkt",
           [](Chain & c, const Array & q, const Array & qd, const Array & tau, const std::vector<bool> & passive,
              double viscous, double coulomb) {
             return c.dynamics().kkt(in<10>(q, "q"), in<10>(qd, "qd"), in<10>(tau, "tau"), mask(passive), viscous,
                                     coulomb);
           })
      .def("accelerations_path",
           [](Chain & c, const Array & q_in, const Array & qd_in, const Array & tau_in, const std::vector<bool> & passive,
              double viscous, double coulomb) {
             // the KKT direct dynamics at many states in one call
             const RowMatrix q = in_rows(q_in, kJoints, "q");
             const RowMatrix qd = in_rows(qd_in, kJoints, "qd"), tau = in_rows(tau_in, kJoints, "tau");
             same_rows(q, qd, tau, "q, qd, tau", "states");
             const JointMask passive_mask = mask(passive);
             RowMatrix qdd(q.rows(), kJoints);
             {
               py::gil_scoped_release release;
               Dynamics & dynamics = c.dynamics();
               for (Eigen::Index k = 0; k < q.rows(); ++k) {
                 const Vector10 qk = q.row(k).transpose(), vk = qd.row(k).transpose(), tk = tau.row(k).transpose();
                 qdd.row(k) = dynamics.kkt(qk, vk, tk, passive_mask, viscous, coulomb).qdd.transpose();
               }
             }
             return out(qdd);
           })
      .def("project",
           [](Chain & c, const Array & q, const Array & qd, double tol, int max_iterations) {
             return c.integrator().project(in<10>(q, "q"), in<10>(qd, "qd"), tol, max_iterations);
           })
      .def("step",
           [](Chain & c, const Array & q, const Array & qd, const Array & tau, double dt,
              const std::vector<bool> & passive, double viscous, double coulomb, int steps) {
             // ``steps`` RK4 steps under constant tau, each projected: one call per driver cycle
             return c.integrator().step(in<10>(q, "q"), in<10>(qd, "qd"), in<10>(tau, "tau"), dt, steps,
                                        mask(passive), viscous, coulomb);
           });
}

}  // namespace nao_coop
