// Reals: an argument taken as a float64 NumPy array of real numbers.
//
// NumPy's own cast (py::array::forcecast) turns a complex array into its
// real parts with no more than a warning, and booleans, strings and objects
// into numbers or NaNs; a Reals argument takes only integer and floating
// point data (a list of numbers too), and pybind11 answers anything else
// with a TypeError that shows the signature.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

namespace polydem::python {

/// A float64 array converted from integer or floating point data (above).
struct Reals : pybind11::array_t<double> {
  Reals() = default;
  explicit Reals(const pybind11::array_t<double>& a) : pybind11::array_t<double>(a) {}
};

}  // namespace polydem::python

namespace pybind11::detail {

template <>
struct type_caster<polydem::python::Reals> {
  PYBIND11_TYPE_CASTER(polydem::python::Reals, const_name("numpy.ndarray[float64]"));

  bool load(handle src, bool) {
    if (!src) return false;
    array a = array::ensure(src);
    if (!a) {
      PyErr_Clear();
      return false;
    }
    const char kind = a.dtype().kind();
    if (kind != 'f' && kind != 'i' && kind != 'u') return false;  // complex, bool, text, objects
    auto d = array_t<double, array::forcecast>::ensure(a);
    if (!d) {
      PyErr_Clear();
      return false;
    }
    value = polydem::python::Reals(d);
    return true;
  }
  static handle cast(const polydem::python::Reals& r, return_value_policy, handle) { return r.inc_ref(); }
};

}  // namespace pybind11::detail
