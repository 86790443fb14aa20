// Result structs bound as Python classes with named, read-only fields that pickle (they travel
// through Dask). Each field is listed once (Struct::field): its property, its slot in the pickled
// state and the struct's repr come from that one list. A field reads as a fresh numpy array
// (Eigen members), a Python enum member (status enums), a bound struct (nested results) or a
// number; an optional field (Struct::optional) reads as None when its matrix is empty.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "../core/types.hpp"
#include "numpy_io.hpp"

namespace nao_coop {
namespace fields {

namespace py = pybind11;

// Convert<T>::out (T -> Python) and ::in (Python -> T, for unpickling), per member type.
template <typename T, typename = void>
struct Convert {  // numbers and bound types (nested structs, enums)
  static py::object out(const T & value) { return py::cast(value); }
  static void in(py::handle h, T & value) { value = h.cast<T>(); }
};

template <typename Scalar, int Rows, int Cols, int Options, int MaxRows, int MaxCols>
struct Convert<Eigen::Matrix<Scalar, Rows, Cols, Options, MaxRows, MaxCols>> {
  using M = Eigen::Matrix<Scalar, Rows, Cols, Options, MaxRows, MaxCols>;
  static constexpr bool kVector = Cols == 1;
  static py::object out(const M & m) {
    if constexpr (kVector) {
      py::array_t<Scalar> a(m.rows());
      for (Eigen::Index i = 0; i < m.rows(); ++i) a.mutable_data()[i] = m(i);
      return std::move(a);
    } else {
      py::array_t<Scalar> a({m.rows(), m.cols()});
      Scalar * p = a.mutable_data();
      for (Eigen::Index i = 0; i < m.rows(); ++i)
        for (Eigen::Index j = 0; j < m.cols(); ++j) p[i * m.cols() + j] = m(i, j);
      return std::move(a);
    }
  }
  static void in(py::handle h, M & m) {
    const auto a = py::array_t<Scalar, py::array::c_style | py::array::forcecast>::ensure(h);
    const bool shaped = a && (kVector ? a.ndim() == 1 : a.ndim() == 2);
    const Eigen::Index rows = shaped ? a.shape(0) : -1, cols = shaped ? (kVector ? 1 : a.shape(1)) : -1;
    if (!shaped || (Rows != Eigen::Dynamic && rows != Rows) || (Cols != Eigen::Dynamic && cols != Cols)) {
      throw std::invalid_argument("a pickled field: an array of the wrong shape");
    }
    m.resize(rows, cols);
    for (Eigen::Index i = 0; i < rows; ++i)
      for (Eigen::Index j = 0; j < cols; ++j) m(i, j) = a.data()[i * cols + j];
  }
};

// A status enum: its Python member, looked up once per code. Calling the Python enum class for
// every result costs about 0.75 us, as much as the rest of a control cycle's conversion.
template <typename Enum>
struct Convert<Enum, std::enable_if_t<std::is_enum_v<Enum>>> {
  static py::object out(const Enum & value) {
    // leaked on purpose: a static py::object would be released after the interpreter is gone
    static auto * members = new std::vector<py::object>();
    const auto code = static_cast<std::size_t>(value);
    if (code >= members->size()) members->resize(code + 1);
    py::object & member = (*members)[code];
    if (!member) member = py::cast(value);
    return member;
  }
  static void in(py::handle h, Enum & value) { value = h.cast<Enum>(); }
};

template <typename Enum>
struct Convert<std::vector<Enum>, std::enable_if_t<std::is_enum_v<Enum>>> {  // per-sample statuses: their codes
  static py::object out(const std::vector<Enum> & v) { return numpy_io::out_codes(v); }
  static void in(py::handle h, std::vector<Enum> & v) {
    const auto a = py::array_t<int, py::array::c_style | py::array::forcecast>::ensure(h);
    if (!a || a.ndim() != 1) throw std::invalid_argument("a pickled field: codes expected");
    v.resize(a.shape(0));
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<Enum>(a.data()[i]);
  }
};

template <>
struct Convert<JointMask> {
  static py::object out(const JointMask & mask) {
    py::array_t<bool> a(kJoints);
    for (int j = 0; j < kJoints; ++j) a.mutable_data()[j] = mask[j];
    return std::move(a);
  }
  static void in(py::handle h, JointMask & mask) {
    const auto a = py::array_t<bool, py::array::c_style | py::array::forcecast>::ensure(h);
    if (!a || a.ndim() != 1 || a.shape(0) != kJoints) throw std::invalid_argument("a pickled field: 10 booleans");
    for (int j = 0; j < kJoints; ++j) mask[j] = a.data()[j];
  }
};

// A bound result struct T; call field/optional for each member, then done().
template <typename T>
class Struct {
 public:
  Struct(py::module_ & m, const char * name, const char * doc) : cls_(m, name, doc), slots_(std::make_shared<Slots>()) {}

  template <typename Member>
  Struct & field(const char * name, Member T::*member, const char * doc) {
    return add(name, member, doc, false);
  }
  // A matrix that may be absent (empty): None then.
  template <typename Member>
  Struct & optional(const char * name, Member T::*member, const char * doc) {
    return add(name, member, doc, true);
  }

  // __getstate__/__setstate__ (the fields in order), _fields and __repr__.
  py::class_<T> & done() {
    const std::shared_ptr<Slots> slots = slots_;
    py::tuple names(slots->names.size());
    for (std::size_t i = 0; i < slots->names.size(); ++i) names[i] = py::str(slots->names[i]);
    cls_.attr("_fields") = names;
    cls_.def(py::pickle(
        [slots](const T & value) {
          py::tuple state(slots->get.size());
          for (std::size_t i = 0; i < slots->get.size(); ++i) state[i] = slots->get[i](value);
          return state;
        },
        [slots](const py::tuple & state) {
          if (state.size() != slots->set.size()) throw std::invalid_argument("a pickled result of another layout");
          T value;
          for (std::size_t i = 0; i < slots->set.size(); ++i) slots->set[i](value, state[i]);
          return value;
        }));
    cls_.def("__repr__", [slots](py::handle self) {
      std::string text = py::str(py::type::handle_of(self).attr("__name__")).cast<std::string>() + "(";
      for (std::size_t i = 0; i < slots->names.size(); ++i) {
        if (i) text += ", ";
        const py::object value = self.attr(slots->names[i].c_str());
        text += slots->names[i] + "=" + py::repr(value).cast<std::string>();
      }
      return text + ")";
    });
    return cls_;
  }

 private:
  struct Slots {
    std::vector<std::string> names;
    std::vector<std::function<py::object(const T &)>> get;
    std::vector<std::function<void(T &, py::handle)>> set;
  };

  template <typename Member>
  Struct & add(const char * name, Member T::*member, const char * doc, bool optional) {
    auto get = [member, optional](const T & value) -> py::object {
      if constexpr (std::is_base_of_v<Eigen::EigenBase<Member>, Member>) {
        if (optional && (value.*member).size() == 0) return py::none();
      }
      return Convert<Member>::out(value.*member);
    };
    cls_.def_property_readonly(name, get, doc);
    slots_->names.emplace_back(name);
    slots_->get.emplace_back(get);
    slots_->set.emplace_back([member, optional](T & value, py::handle h) {
      if constexpr (std::is_base_of_v<Eigen::EigenBase<Member>, Member>) {
        if (optional && h.is_none()) return;  // stays empty
      }
      Convert<Member>::in(h, value.*member);
    });
    return *this;
  }

  py::class_<T> cls_;
  std::shared_ptr<Slots> slots_;
};

}  // namespace fields
}  // namespace nao_coop
