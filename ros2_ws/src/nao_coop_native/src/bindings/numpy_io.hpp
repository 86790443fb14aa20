// numpy arrays in and out of the compiled kernel's calls. Arrays cross as numpy arrays read
// in place (py::array_t + Eigen::Map) and fresh numpy arrays out: pybind11's Eigen casters
// cost 1-2 us per argument, more than the numerics of a CLIDM. A wrong size raises ValueError naming the
// argument.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "../core/types.hpp"

namespace nao_coop {
namespace numpy_io {

namespace py = pybind11;
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

template <int N>
Eigen::Matrix<double, N, 1> in(const Array & a, const char * name) {
  if (a.ndim() != 1 || a.shape(0) != N) {
    throw std::invalid_argument(std::string(name) + ": expected " + std::to_string(N) + " values");
  }
  return Eigen::Map<const Eigen::Matrix<double, N, 1>>(a.data());
}

// A (rows, cols) C-ordered array as a row-major matrix; cols fixed, rows any (>= min_rows).
inline RowMatrix in_rows(const Array & a, Eigen::Index cols, const char * name, Eigen::Index min_rows = 1) {
  if (a.ndim() != 2 || a.shape(1) != cols || a.shape(0) < min_rows) {
    throw std::invalid_argument(std::string(name) + ": expected (samples, " + std::to_string(cols) + ")");
  }
  return Eigen::Map<const RowMatrix>(a.data(), a.shape(0), a.shape(1));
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

inline py::array_t<int> out_int(const Eigen::VectorXi & v) {
  py::array_t<int> a(v.size());
  for (Eigen::Index i = 0; i < v.size(); ++i) a.mutable_data()[i] = v(i);
  return a;
}

// Per-sample statuses as an array of their codes (the enum's values: Enum(code) is the member).
template <typename Enum>
py::array_t<int> out_codes(const std::vector<Enum> & v) {
  py::array_t<int> a(static_cast<py::ssize_t>(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) a.mutable_data()[i] = static_cast<int>(v[i]);
  return a;
}

inline Matrix6x10 in_matrix(const Array & a, const char * name) {
  if (a.ndim() != 2 || a.shape(0) != 6 || a.shape(1) != kJoints) {
    throw std::invalid_argument(std::string(name) + ": expected a 6x10 matrix");
  }
  Matrix6x10 m;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < kJoints; ++j) m(i, j) = a.data()[i * kJoints + j];
  return m;
}

}  // namespace numpy_io
}  // namespace nao_coop
