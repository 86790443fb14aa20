// nao_coop_dynamics.native: the Python binding of chain.hpp. Called through
// nao_coop_dynamics.kernel (typed wrapper), never directly.
//
// Arrays cross as numpy arrays read in place (py::array_t + Eigen::Map) and fresh numpy
// arrays out: pybind11's Eigen casters cost 1-2 us per argument, more than the numerics
// of a CLIDM. A wrong size raises ValueError naming the argument.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>

#include "chain.hpp"

namespace py = pybind11;
using namespace nao_coop;

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

template <int N>
Eigen::Matrix<double, N, 1> in(const Array & a, const char * name) {
  if (a.ndim() != 1 || a.shape(0) != N) {
    throw std::invalid_argument(std::string(name) + ": expected " + std::to_string(N) + " values");
  }
  return Eigen::Map<const Eigen::Matrix<double, N, 1>>(a.data());
}

// A column-major Eigen matrix (or vector) as a new C-ordered numpy array.
template <typename Derived>
py::array_t<double> out(const Eigen::MatrixBase<Derived> & m) {
  if (m.cols() == 1) {
    py::array_t<double> a(m.rows());
    double * p = a.mutable_data();
    for (Eigen::Index i = 0; i < m.rows(); ++i) p[i] = m(i, 0);
    return a;
  }
  py::array_t<double> a({m.rows(), m.cols()});
  double * p = a.mutable_data();
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) p[i * m.cols() + j] = m(i, j);
  return a;
}

Matrix6x10 in_matrix(const Array & a, const char * name) {
  if (a.ndim() != 2 || a.shape(0) != 6 || a.shape(1) != kJoints) {
    throw std::invalid_argument(std::string(name) + ": expected a 6x10 matrix");
  }
  Matrix6x10 m;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < kJoints; ++j) m(i, j) = a.data()[i * kJoints + j];
  return m;
}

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
      .def(py::init(&make_chain), py::arg("model_text"), py::arg("frame_10"), py::arg("frame_11"),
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
      .def("closure_error", [](Chain & c, const Array & q) { return out(c.closure_error(in<10>(q, "q"))); })
      .def("constraint_jacobian",
           [](Chain & c, const Array & q) { return out(c.constraint_jacobian(in<10>(q, "q"))); })
      .def("drift",
           [](Chain & c, const Array & q, const Array & qd) { return out(c.drift(in<10>(q, "q"), in<10>(qd, "qd"))); })
      .def("rnea",
           [](Chain & c, const Array & q, const Array & qd, const Array & qdd) {
             return out(c.rnea(in<10>(q, "q"), in<10>(qd, "qd"), in<10>(qdd, "qdd")));
           })
      .def("frame_placement",
           [](Chain & c, const Array & q, const std::string & frame) {
             return out(c.frame_placement(in<10>(q, "q"), frame));
           })
      .def("dependent_sigma",
           [](const Chain & c, const Array & constraint, const std::vector<int> & act) {
             return c.dependent_sigma(in_matrix(constraint, "constraint"), make_scheme(act));
           })
      .def("solve_positions",
           [](Chain & c, const std::vector<int> & act, const Array & q_act, const Array & q_warm, double tol,
              int max_iterations) {
             const ClosureSolution s = c.solve_positions(make_scheme(act), in<4>(q_act, "q_act"),
                                                         in<10>(q_warm, "q_warm"), tol, max_iterations);
             return py::make_tuple(out(s.q), s.residual, s.iterations, s.status, s.sigma);
           })
      .def("closure_state",
           [](Chain & c, const std::vector<int> & act, const Array & q_act, const Array & qd_act,
              const Array & q_warm, double tol, int max_iterations) {
             // the kinematics node's cycle: dependent joints by closure, then all rates
             const Scheme scheme = make_scheme(act);
             const Vector4 rates_act = in<4>(qd_act, "qd_act");
             const ClosureSolution s =
                 c.solve_positions(scheme, in<4>(q_act, "q_act"), in<10>(q_warm, "q_warm"), tol, max_iterations);
             Vector10 qd = Vector10::Constant(std::numeric_limits<double>::quiet_NaN()), qdd;
             double sigma = s.sigma;
             if (s.status == kClosureOk) c.rates(s.q, scheme, rates_act, Vector4::Zero(), qd, qdd, sigma);
             return py::make_tuple(out(s.q), out(qd), s.residual, s.iterations, s.status, s.sigma);
           })
      .def("rates",
           [](Chain & c, const Array & q, const std::vector<int> & act, const Array & qd_act, const Array & qdd_act) {
             Vector10 qd, qdd;
             double sigma;
             const bool ok = c.rates(in<10>(q, "q"), make_scheme(act), in<4>(qd_act, "qd_act"),
                                     in<4>(qdd_act, "qdd_act"), qd, qdd, sigma);
             return py::make_tuple(ok, out(qd), out(qdd), sigma);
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
      .def("evaluate_path",
           [](Chain & c, const Array & q_start, const Array & q_end, const std::vector<int> & act, double t_final,
              int samples, double viscous, double coulomb, double near_singular_sigma, double branch_jump,
              const Array & lower, const Array & upper, const Array & peak, const Array & nominal,
              const Array & speed, bool keep_samples) {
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
             return d;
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
}
