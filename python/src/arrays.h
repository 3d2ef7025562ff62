// python/src/arrays.h — reading numpy arrays without copying them: float32 or float64, any
// strides (a transposed or sliced view is read in place), as rows of 1 or 3 values; and the
// broadcasting rule of facet's batch functions (every argument has N rows or 1).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>

#include "facet/math/vec.h"

namespace facet::py_arrays {

namespace py = pybind11;

// A read-only view of an array of `width` columns (width 1: a 1-D array of N values; width 3:
// N×3, or one row of 3 broadcast to every row). The values are read as their own type and
// rounded to float, as the CSV reader rounds its doubles.
class Rows {
 public:
  Rows(const py::handle& obj, const char* name, int width) : name_(name), width_(width) {
    array_ = py::array::ensure(obj);
    if (!array_) throw py::type_error(std::string(name) + ": expected a numpy array or a sequence of numbers");
    const auto kind = array_.dtype().kind();
    const auto size = array_.dtype().itemsize();
    if (kind == 'f' && size == 8) f64_ = true;
    else if (kind == 'f' && size == 4) f64_ = false;
    else if (kind == 'i' || kind == 'u') {
      // Integers (a literal like [0, 0, 1]) are converted once to float64: exact for these values.
      array_ = py::array_t<double, py::array::forcecast>::ensure(array_);
      f64_ = true;
    } else {
      throw py::type_error(std::string(name) + ": dtype " + std::string(py::str(array_.dtype())) +
                           " is not float32 or float64");
    }
    const auto nd = array_.ndim();
    if (width == 1) {
      if (nd == 0) rows_ = 1, broadcast_ = true, stride0_ = 0;
      else if (nd == 1) rows_ = array_.shape(0), stride0_ = array_.strides(0);
      else throw py::value_error(std::string(name) + ": expected a number or a 1-D array, got " + std::to_string(nd) + " dimensions");
    } else {
      if (nd == 1 && array_.shape(0) == width) rows_ = 1, broadcast_ = true, stride0_ = 0, stride1_ = array_.strides(0);
      else if (nd == 2 && array_.shape(1) == width) rows_ = array_.shape(0), stride0_ = array_.strides(0), stride1_ = array_.strides(1);
      else throw py::value_error(std::string(name) + ": expected shape (N, " + std::to_string(width) + ") or (" +
                                 std::to_string(width) + ",), got " + shape_text());
    }
    if (rows_ == 1) broadcast_ = true;  // shape (1, 3) broadcasts like (3,)
    data_ = static_cast<const char*>(array_.data());
  }

  const char* name() const { return name_; }
  py::ssize_t rows() const { return rows_; }
  bool broadcast() const { return broadcast_; }

  float value(py::ssize_t row, int col = 0) const {
    const char* p = data_ + (broadcast_ ? 0 : row * stride0_) + col * stride1_;
    return f64_ ? static_cast<float>(*reinterpret_cast<const double*>(p)) : *reinterpret_cast<const float*>(p);
  }
  Vec3 vec3(py::ssize_t row) const { return {value(row, 0), value(row, 1), value(row, 2)}; }

 private:
  std::string shape_text() const {
    std::string s = "(";
    for (py::ssize_t i = 0; i < array_.ndim(); ++i) s += (i ? ", " : "") + std::to_string(array_.shape(i));
    return s + (array_.ndim() == 1 ? ",)" : ")");
  }

  const char* name_;
  int width_;
  py::array array_;
  const char* data_ = nullptr;
  bool f64_ = true, broadcast_ = false;
  py::ssize_t rows_ = 0, stride0_ = 0, stride1_ = 0;
};

// The common row count of the arguments: each has N rows or 1 (broadcast); N = 1 when all do.
inline py::ssize_t common_rows(std::initializer_list<py::ssize_t> counts, std::initializer_list<const char*> names) {
  py::ssize_t n = 1;
  const char* first = nullptr;
  auto name = names.begin();
  for (py::ssize_t c : counts) {
    if (c != 1) {
      if (n != 1 && c != n)
        throw py::value_error(std::string(*name) + " has " + std::to_string(c) + " rows, " + first + " has " +
                              std::to_string(n) + ": expected equal counts or 1 (broadcast)");
      if (n == 1) n = c, first = *name;
    }
    ++name;
  }
  return n;
}

}  // namespace facet::py_arrays
