// The Python methods of a compiled closure: this package's native.Closure and
// nao_coop_dynamics' native.Chain (which is a Closure too) bind the same ones.
#pragma once

#include <limits>
#include <vector>

#include "closure.hpp"
#include "numpy_io.hpp"

namespace nao_coop {

template <typename Class, typename PyClass>
void bind_closure(PyClass & cls) {
  namespace py = pybind11;
  using namespace numpy_io;
  cls.def("closure_error", [](Class & c, const Array & q) { return out(c.closure_error(in<10>(q, "q"))); })
      .def("constraint_jacobian",
           [](Class & c, const Array & q) { return out(c.constraint_jacobian(in<10>(q, "q"))); })
      .def("drift",
           [](Class & c, const Array & q, const Array & qd) { return out(c.drift(in<10>(q, "q"), in<10>(qd, "qd"))); })
      .def("dependent_sigma",
           [](const Class & c, const Array & constraint, const std::vector<int> & act) {
             return c.dependent_sigma(in_matrix(constraint, "constraint"), make_scheme(act));
           })
      .def("solve_positions",
           [](Class & c, const std::vector<int> & act, const Array & q_act, const Array & q_warm, double tol,
              int max_iterations) {
             const ClosureSolution s = c.solve_positions(make_scheme(act), in<4>(q_act, "q_act"),
                                                         in<10>(q_warm, "q_warm"), tol, max_iterations);
             return py::make_tuple(out(s.q), s.residual, s.iterations, s.status, s.sigma);
           })
      .def("closure_state",
           [](Class & c, const std::vector<int> & act, const Array & q_act, const Array & qd_act,
              const Array & q_warm, double tol, int max_iterations) {
             Vector10 qd;
             const ClosureSolution s = c.closure_state(make_scheme(act), in<4>(q_act, "q_act"),
                                                       in<4>(qd_act, "qd_act"), in<10>(q_warm, "q_warm"), tol,
                                                       max_iterations, qd);
             return py::make_tuple(out(s.q), out(qd), s.residual, s.iterations, s.status, s.sigma);
           })
      .def("solve_path",
           [](Class & c, const std::vector<int> & act, const Array & q_act, const py::object & qd_act,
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
             PathClosure p;
             {
               py::gil_scoped_release release;
               p = c.solve_path(scheme, positions, rates, accelerations, with_rates, start, dt, tol, max_iterations);
             }
             py::dict d;
             d["q"] = out(p.q);
             if (with_rates) {
               d["qd"] = out(p.qd);
               d["qdd"] = out(p.qdd);
             }
             d["residual"] = out(p.residual);
             d["sigma"] = out(p.sigma);
             d["iterations"] = out_int(p.iterations);
             d["status"] = out_int(p.status);
             d["solved"] = p.solved;
             return d;
           })
      .def("rates", [](Class & c, const Array & q, const std::vector<int> & act, const Array & qd_act,
                       const Array & qdd_act) {
        Vector10 qd, qdd;
        double sigma;
        const bool ok = c.rates(in<10>(q, "q"), make_scheme(act), in<4>(qd_act, "qd_act"), in<4>(qdd_act, "qdd_act"),
                                qd, qdd, sigma);
        return py::make_tuple(ok, out(qd), out(qdd), sigma);
      });
}

}  // namespace nao_coop
