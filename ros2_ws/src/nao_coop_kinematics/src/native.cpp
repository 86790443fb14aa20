// nao_coop_kinematics.native: the Python binding of closure.hpp. Called through
// nao_coop_kinematics.closure_kernel (typed wrapper), never directly.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "closure.hpp"
#include "closure_bindings.hpp"

namespace py = pybind11;

PYBIND11_MODULE(native, m) {
  m.doc() = "Compiled loop closure of the two-arm chain (see nao_coop_kinematics.closure_kernel).";
  py::class_<nao_coop::Closure, std::unique_ptr<nao_coop::Closure>> cls(m, "Closure");
  cls.def(py::init(&nao_coop::make_closure), py::arg("model_text"), py::arg("frame_10"), py::arg("frame_11"),
          py::arg("length_scale"), py::arg("singular_sigma"));
  nao_coop::bind_closure<nao_coop::Closure>(cls);
}
