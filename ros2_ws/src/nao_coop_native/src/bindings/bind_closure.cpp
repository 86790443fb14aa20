// nao_coop_native.Closure and its results (closure.hpp).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <vector>

#include "../core/closure.hpp"
#include "bindings.hpp"
#include "fields.hpp"
#include "numpy_io.hpp"

namespace py = pybind11;

namespace nao_coop {

void bind_closure(py::module_ & m) {
  using namespace numpy_io;
  using fields::Struct;
  Struct<ClosureSolution>(m, "ClosureSolution", "A position solve (Closure.solve_positions).")
      .field("q", &ClosureSolution::q, "all 10 positions")
      .field("residual", &ClosureSolution::residual, "norm of the closure error log6 (m and rad)")
      .field("iterations", &ClosureSolution::iterations, "Newton / Levenberg-Marquardt steps taken")
      .field("status", &ClosureSolution::status, "a ClosureStatus")
      .field("sigma", &ClosureSolution::sigma, "smallest singular value of J_s,dep at q")
      .done();
  Struct<ClosureState>(m, "ClosureState", "The kinematics node's cycle (Closure.closure_state).")
      .field("solution", &ClosureState::solution, "the position solve (a ClosureSolution)")
      .field("qd", &ClosureState::qd, "all 10 rates, NaN unless the solve is ok")
      .done();
  Struct<ClosureRates>(m, "ClosureRates", "All rates and accelerations by closure (Closure.rates).")
      .field("ok", &ClosureRates::ok, "False at a singularity of J_s,dep (qd, qdd then undefined)")
      .field("qd", &ClosureRates::qd, "all 10 rates")
      .field("qdd", &ClosureRates::qdd, "all 10 accelerations")
      .field("sigma", &ClosureRates::sigma, "smallest singular value of J_s,dep at q")
      .done();
  Struct<PathClosure>(m, "PathClosure", "The closure along a path (Closure.solve_path), one row per sample.")
      .field("q", &PathClosure::q, "(samples, 10) positions, NaN after a failure")
      .optional("qd", &PathClosure::qd, "(samples, 10) rates, or None without rates")
      .optional("qdd", &PathClosure::qdd, "(samples, 10) accelerations, or None without rates")
      .field("residual", &PathClosure::residual, "(samples,)")
      .field("sigma", &PathClosure::sigma, "(samples,)")
      .field("iterations", &PathClosure::iterations, "(samples,)")
      .field("status", &PathClosure::status, "(samples,) ClosureStatus codes")
      .field("solved", &PathClosure::solved, "samples solved before the first failure (all when none)")
      .done();

  py::class_<Closure, std::unique_ptr<Closure>>(m, "Closure", "The compiled loop closure of one grasped model.")
      .def(py::init(&make_closure), py::arg("model_text"), py::arg("frame_10"), py::arg("frame_11"),
           py::arg("length_scale"), py::arg("singular_sigma"))
      .def("closure_error", [](Closure & c, const Array & q) { return out(c.closure_error(in<10>(q, "q"))); })
      .def("constraint_jacobian",
           [](Closure & c, const Array & q) { return out(c.constraint_jacobian(in<10>(q, "q"))); })
      .def("drift",
           [](Closure & c, const Array & q, const Array & qd) { return out(c.drift(in<10>(q, "q"), in<10>(qd, "qd"))); })
      .def("dependent_sigma",
           [](const Closure & c, const Array & constraint, const std::vector<int> & act) {
             return c.dependent_sigma(in_matrix(constraint, "constraint"), make_scheme(act));
           })
      .def("solve_positions",
           [](Closure & c, const std::vector<int> & act, const Array & q_act, const Array & q_warm, double tol,
              int max_iterations) {
             return c.solve_positions(make_scheme(act), in<4>(q_act, "q_act"), in<10>(q_warm, "q_warm"), tol,
                                      max_iterations);
           })
      .def("closure_state",
           [](Closure & c, const std::vector<int> & act, const Array & q_act, const Array & qd_act,
              const Array & q_warm, double tol, int max_iterations) {
             return c.closure_state(make_scheme(act), in<4>(q_act, "q_act"), in<4>(qd_act, "qd_act"),
                                    in<10>(q_warm, "q_warm"), tol, max_iterations);
           })
      .def("solve_path",
           [](Closure & c, const std::vector<int> & act, const Array & q_act, const py::object & qd_act,
              const py::object & qdd_act, const Array & q_start, double dt, double tol, int max_iterations) {
             const bool with_rates = !qd_act.is_none();
             const RowMatrix positions = in_rows(q_act, kActuated, "q_act");
             RowMatrix rates, accelerations;
             if (with_rates) {
               rates = in_rows(qd_act.cast<Array>(), kActuated, "qd_act");
               accelerations = in_rows(qdd_act.cast<Array>(), kActuated, "qdd_act");
             }
             const Scheme scheme = make_scheme(act);
             const Vector10 start = in<10>(q_start, "q_start");
             py::gil_scoped_release release;
             return c.solve_path(scheme, positions, rates, accelerations, with_rates, start, dt, tol, max_iterations);
           })
      .def("rates", [](Closure & c, const Array & q, const std::vector<int> & act, const Array & qd_act,
                       const Array & qdd_act) {
        return c.rates(in<10>(q, "q"), make_scheme(act), in<4>(qd_act, "qd_act"), in<4>(qdd_act, "qdd_act"));
      });
}

}  // namespace nao_coop
