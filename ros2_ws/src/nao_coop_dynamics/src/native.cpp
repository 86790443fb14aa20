// nao_coop_dynamics.native: the Python binding of chain.hpp. Called through
// nao_coop_dynamics.kernel (typed wrapper), never directly.
#include <pybind11/eigen/matrix.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "chain.hpp"

namespace py = pybind11;
using namespace nao_coop;

namespace {

std::array<bool, kJoints> mask(const std::vector<bool> & values) {
  if (values.size() != kJoints) throw std::invalid_argument("passive: 10 booleans expected");
  std::array<bool, kJoints> out;
  for (int j = 0; j < kJoints; ++j) out[j] = values[j];
  return out;
}

}  // namespace

PYBIND11_MODULE(native, m) {
  m.doc() = "Compiled kernel of the closed two-arm chain (see nao_coop_dynamics.kernel).";

  py::class_<Chain, std::unique_ptr<Chain>>(m, "Chain")
      .def(py::init(&make_chain), py::arg("model_text"), py::arg("frame_10"), py::arg("frame_11"), py::arg("length_scale"),
           py::arg("singular_sigma"))
      .def_property_readonly("nv", &Chain::nv)
      .def_property_readonly("nframes", &Chain::nframes)
      .def("inertia", [](const Chain & c, int joint) {
        double mass;
        Eigen::Vector3d lever;
        Eigen::Matrix3d rotational;
        c.inertia(joint, mass, lever, rotational);
        return py::make_tuple(mass, lever, rotational);
      })
      .def("closure_error", &Chain::closure_error)
      .def("constraint_jacobian", &Chain::constraint_jacobian)
      .def("drift", &Chain::drift)
      .def("rnea", &Chain::rnea)
      .def("frame_placement", &Chain::frame_placement)
      .def("dependent_sigma", [](const Chain & c, const Matrix6x10 & constraint, const std::vector<int> & act) {
        return c.dependent_sigma(constraint, make_scheme(act));
      })
      .def("solve_positions",
           [](Chain & c, const std::vector<int> & act, const Vector4 & q_act, const Vector10 & q_warm, double tol,
              int max_iterations) {
             const ClosureSolution s = c.solve_positions(make_scheme(act), q_act, q_warm, tol, max_iterations);
             return py::make_tuple(s.q, s.residual, s.iterations, s.status, s.sigma);
           })
      .def("closure_state",
           [](Chain & c, const std::vector<int> & act, const Vector4 & q_act, const Vector4 & qd_act,
              const Vector10 & q_warm, double tol, int max_iterations) {
             // the kinematics node's cycle: dependent joints by closure, then all rates
             const Scheme scheme = make_scheme(act);
             const ClosureSolution s = c.solve_positions(scheme, q_act, q_warm, tol, max_iterations);
             Vector10 qd = Vector10::Constant(std::numeric_limits<double>::quiet_NaN()), qdd;
             double sigma = s.sigma;
             if (s.status == kClosureOk) c.rates(s.q, scheme, qd_act, Vector4::Zero(), qd, qdd, sigma);
             return py::make_tuple(s.q, qd, s.residual, s.iterations, s.status, s.sigma);
           })
      .def("rates",
           [](Chain & c, const Vector10 & q, const std::vector<int> & act, const Vector4 & qd_act,
              const Vector4 & qdd_act) {
             Vector10 qd, qdd;
             double sigma;
             const bool ok = c.rates(q, make_scheme(act), qd_act, qdd_act, qd, qdd, sigma);
             return py::make_tuple(ok, qd, qdd, sigma);
           })
      .def("clidm",
           [](Chain & c, const Vector10 & q, const Vector10 & qd, const Vector10 & qdd, const std::vector<int> & act,
              double viscous, double coulomb, double near_singular_sigma) {
             Vector10 tau, gamma;
             double sigma;
             const int status = c.clidm(q, qd, qdd, make_scheme(act), viscous, coulomb, near_singular_sigma, tau,
                                        gamma, sigma);
             return py::make_tuple(tau, status, sigma, gamma);
           })
      .def("evaluate_path",
           [](Chain & c, const Vector10 & q_start, const Vector10 & q_end, const std::vector<int> & act,
              double t_final, int samples, double viscous, double coulomb, double near_singular_sigma,
              double branch_jump, const Vector10 & lower, const Vector10 & upper, const Vector10 & peak,
              const Vector10 & nominal, const Vector10 & speed, bool keep_samples) {
             if (samples < 3) throw std::invalid_argument("samples: at least 3");
             PathSettings s;
             s.t_final = t_final;
             s.samples = samples;
             s.viscous = viscous;
             s.coulomb = coulomb;
             s.near_singular_sigma = near_singular_sigma;
             s.branch_jump = branch_jump;
             s.lower = lower;
             s.upper = upper;
             s.peak = peak;
             s.nominal = nominal;
             s.speed = speed;
             s.keep_samples = keep_samples;
             PathOutcome o;
             {
               py::gil_scoped_release release;
               o = c.evaluate_path(q_start, q_end, make_scheme(act), s);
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
               d["q"] = o.q;
               d["qd"] = o.qd;
               d["qdd"] = o.qdd;
               d["tau"] = o.tau;
             }
             return d;
           })
      .def("control_cycle",
           [](Chain & c, const Vector10 & q, const Vector10 & qd, const Vector10 & q_ref, const Vector10 & qd_ref,
              const Vector10 & qdd_ref, const std::vector<int> & act, double kp, double kd, const Vector10 & peak,
              double near_singular_sigma) {
             const ControlOutcome o =
                 c.control_cycle(q, qd, q_ref, qd_ref, qdd_ref, make_scheme(act), kp, kd, peak, near_singular_sigma);
             return py::make_tuple(o.tau, o.saturated, o.tracking_error, o.status, o.sigma);
           })
      .def("kkt",
           [](Chain & c, const Vector10 & q, const Vector10 & qd, const Vector10 & tau, const std::vector<bool> & passive,
              double viscous, double coulomb) {
             const KktOutcome o = c.kkt(q, qd, tau, mask(passive), viscous, coulomb);
             return py::make_tuple(o.qdd, o.constraint_force);
           })
      .def("project",
           [](Chain & c, Vector10 q, Vector10 qd, double tol, int max_iterations) {
             double residual;
             c.project(q, qd, residual, tol, max_iterations);
             return py::make_tuple(q, qd, residual);
           })
      .def("step",
           [](Chain & c, Vector10 q, Vector10 qd, const Vector10 & tau, double dt, const std::vector<bool> & passive,
              double viscous, double coulomb, int steps) {
             // ``steps`` RK4 steps under constant tau, each projected: one call per driver cycle
             double residual = 0.0;
             for (int i = 0; i < steps; ++i) residual = c.step(q, qd, tau, dt, mask(passive), viscous, coulomb);
             return py::make_tuple(q, qd, residual);
           });
}
