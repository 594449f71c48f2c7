// Flat input arrays as the Python half passes them: 1-D, C-contiguous, of the exact dtype, each of length n
// (one value per point) or 1 (the same value for every point, a broadcast scalar not copied n times).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstddef>
#include <string>

namespace cdpr::python {

template <typename T>
using FlatArray = pybind11::array_t<T, pybind11::array::c_style>;

// A read-only view with stride 0 for a length-1 array: element i is data[i * step].
template <typename T>
struct FlatInput {
  const T* data;
  std::size_t step;
  T operator[](std::size_t i) const { return data[i * step]; }
};

template <typename T>
FlatInput<T> CheckedInput(const FlatArray<T>& a, const char* name, std::size_t n) {
  if (a.ndim() != 1) throw pybind11::value_error(std::string(name) + ": expected a 1-D array");
  const auto size = static_cast<std::size_t>(a.shape(0));
  if (size != n && size != 1) {
    throw pybind11::value_error(std::string(name) + ": " + std::to_string(size) + " values for " + std::to_string(n) +
                                " points (want " + std::to_string(n) + " or 1)");
  }
  return FlatInput<T>{a.data(), size == 1 ? 0u : 1u};
}

// {code: name} of a status enum whose codes run from 0 to `last` (cdpr.cable.STATUS_NAMES and the like).
template <typename Status, typename NameOf>
pybind11::dict StatusNames(Status last, NameOf name_of) {
  pybind11::dict names;
  for (int code = 0; code <= static_cast<int>(last); ++code) {
    names[pybind11::int_(code)] = name_of(static_cast<Status>(code));
  }
  return names;
}

}  // namespace cdpr::python
