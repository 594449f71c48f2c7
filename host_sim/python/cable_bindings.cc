// cdpr._core.cable: cdpr::cable::Evaluate (firmware/cable, the model the winches run) over arrays, in float
// or in double. Every point gets a status code; the outputs of a failed point are NaN (the Python half
// raises or hands the status array to the caller, so a NaN never goes unexplained).
#include <cstdint>
#include <limits>

#include "array_args.h"
#include "bindings.h"
#include "cable/catenary.h"

namespace cdpr::python {
namespace {

namespace py = pybind11;
using cable::Status;

// Orders outside int's range are invalid like 0 or 4; clamping keeps the enum cast defined.
cable::SeriesOrder OrderOf(std::int64_t order) {
  return (order < 1 || order > 3) ? static_cast<cable::SeriesOrder>(0) : static_cast<cable::SeriesOrder>(order);
}

constexpr const char* kFields[8] = {"unstrained_length", "tan_beta_b",  "tan_beta_a", "vertical_force_b",
                                    "tension_b",         "max_tension", "nu",         "eta"};

// An output array: the caller's (out=, checked: exact dtype, C-contiguous, writeable, n values) or a new one.
template <typename T>
FlatArray<T> Output(const py::object& out, const char* name, std::size_t n) {
  if (out.is_none()) return FlatArray<T>(static_cast<py::ssize_t>(n));
  const py::dict given = out.cast<py::dict>();
  if (!given.contains(name)) throw py::value_error(std::string("out has no '") + name + "'");
  const py::object a = given[name];
  if (!py::isinstance<FlatArray<T>>(a)) {
    throw py::value_error(std::string("out.") + name + ": want a C-contiguous array of " +
                          py::str(py::dtype::of<T>()).cast<std::string>());
  }
  FlatArray<T> array = a.cast<FlatArray<T>>();
  if (array.ndim() != 1 || static_cast<std::size_t>(array.shape(0)) != n || !array.writeable()) {
    throw py::value_error(std::string("out.") + name + ": want " + std::to_string(n) + " writeable values");
  }
  return array;
}

template <typename T>
py::dict EvaluateArrays(std::size_t n, const FlatArray<T>& tbx, const FlatArray<T>& xb, const FlatArray<T>& zb,
                        const FlatArray<T>& w, const FlatArray<T>& ea, const FlatArray<std::int64_t>& order,
                        const py::object& out_arrays) {
  const FlatInput<T> in_tbx = CheckedInput(tbx, "tbx", n), in_xb = CheckedInput(xb, "xb", n),
                     in_zb = CheckedInput(zb, "zb", n), in_w = CheckedInput(w, "w", n),
                     in_ea = CheckedInput(ea, "EA0", n);
  const FlatInput<std::int64_t> in_order = CheckedInput(order, "order", n);
  py::dict result;
  T* out[8];
  for (int k = 0; k < 8; ++k) {
    FlatArray<T> a = Output<T>(out_arrays, kFields[k], n);
    out[k] = a.mutable_data();
    result[kFields[k]] = a;
  }
  FlatArray<std::uint8_t> status = Output<std::uint8_t>(out_arrays, "status", n);
  result["status"] = status;
  std::uint8_t* const out_status = status.mutable_data();
  {
    py::gil_scoped_release release;  // plain C++ on buffers this call owns or holds references to
    constexpr T kNaN = std::numeric_limits<T>::quiet_NaN();
    for (std::size_t i = 0; i < n; ++i) {
      cable::CableEvaluation<T> e{kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN};  // kept on failure
      const Status s = cable::Evaluate(in_tbx[i], cable::PlaneEndpoint<T>{in_xb[i], in_zb[i]},
                                       cable::CableProperties<T>{in_w[i], in_ea[i]}, OrderOf(in_order[i]), &e);
      out[0][i] = e.unstrained_length_m;
      out[1][i] = e.tan_beta_b;
      out[2][i] = e.tan_beta_a;
      out[3][i] = e.vertical_force_b_n;
      out[4][i] = e.tension_b_n;
      out[5][i] = e.max_tension_n;
      out[6][i] = e.nu;
      out[7][i] = e.eta;
      out_status[i] = static_cast<std::uint8_t>(s);
    }
  }
  return result;
}

template <typename T>
py::tuple C1Arrays(std::size_t n, const FlatArray<T>& tbx, const FlatArray<T>& xb, const FlatArray<T>& zb,
                   const FlatArray<T>& w) {
  const FlatInput<T> in_tbx = CheckedInput(tbx, "tbx", n), in_xb = CheckedInput(xb, "xb", n),
                     in_zb = CheckedInput(zb, "zb", n), in_w = CheckedInput(w, "w", n);
  const auto count = static_cast<py::ssize_t>(n);
  FlatArray<T> c1(count);
  FlatArray<std::uint8_t> status(count);
  T* const out = c1.mutable_data();
  std::uint8_t* const out_status = status.mutable_data();
  {
    py::gil_scoped_release release;
    for (std::size_t i = 0; i < n; ++i) {
      T value = std::numeric_limits<T>::quiet_NaN();  // kept on failure
      const Status s =
          cable::IntegrationConstantC1(in_tbx[i], cable::PlaneEndpoint<T>{in_xb[i], in_zb[i]}, in_w[i], &value);
      out[i] = value;
      out_status[i] = static_cast<std::uint8_t>(s);
    }
  }
  return py::make_tuple(c1, status);
}

}  // namespace

void RegisterCable(py::module_& m) {
  // code -> the firmware's name (cable/status.h)
  m.attr("STATUS_NAMES") = StatusNames(Status::kNullOutput, cable::Name);
  m.def("evaluate_float32", &EvaluateArrays<float>, py::arg("n"), py::arg("tbx"), py::arg("xb"), py::arg("zb"),
        py::arg("w"), py::arg("ea"), py::arg("order"), py::arg("out"),
        "cable::Evaluate<float> per point; see cdpr.cable.evaluate");
  m.def("evaluate_float64", &EvaluateArrays<double>, py::arg("n"), py::arg("tbx"), py::arg("xb"), py::arg("zb"),
        py::arg("w"), py::arg("ea"), py::arg("order"), py::arg("out"),
        "cable::Evaluate<double> per point; see cdpr.cable.evaluate");
  m.def("c1_float32", &C1Arrays<float>, py::arg("n"), py::arg("tbx"), py::arg("xb"), py::arg("zb"), py::arg("w"));
  m.def("c1_float64", &C1Arrays<double>, py::arg("n"), py::arg("tbx"), py::arg("xb"), py::arg("zb"), py::arg("w"));
}

}  // namespace cdpr::python
