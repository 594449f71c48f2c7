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

template <typename T>
py::dict EvaluateArrays(std::size_t n, const FlatArray<T>& tbx, const FlatArray<T>& xb, const FlatArray<T>& zb,
                        const FlatArray<T>& w, const FlatArray<T>& ea, const FlatArray<std::int64_t>& order) {
  const FlatInput<T> in_tbx = CheckedInput(tbx, "tbx", n), in_xb = CheckedInput(xb, "xb", n),
                     in_zb = CheckedInput(zb, "zb", n), in_w = CheckedInput(w, "w", n),
                     in_ea = CheckedInput(ea, "EA0", n);
  const FlatInput<std::int64_t> in_order = CheckedInput(order, "order", n);
  const auto count = static_cast<py::ssize_t>(n);
  FlatArray<T> length(count), tan_b(count), tan_a(count), vertical_b(count), tension_b(count), max_tension(count),
      nu(count), eta(count);
  FlatArray<std::uint8_t> status(count);
  T* const out[8] = {length.mutable_data(),    tan_b.mutable_data(),      tan_a.mutable_data(),
                     vertical_b.mutable_data(), tension_b.mutable_data(), max_tension.mutable_data(),
                     nu.mutable_data(),         eta.mutable_data()};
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
  py::dict result;
  result["unstrained_length"] = length;
  result["tan_beta_b"] = tan_b;
  result["tan_beta_a"] = tan_a;
  result["vertical_force_b"] = vertical_b;
  result["tension_b"] = tension_b;
  result["max_tension"] = max_tension;
  result["nu"] = nu;
  result["eta"] = eta;
  result["status"] = status;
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
  m.attr("STATUS_NAMES") = StatusNames(Status::kNullOutput, cable::StatusName);
  m.def("evaluate_float32", &EvaluateArrays<float>, py::arg("n"), py::arg("tbx"), py::arg("xb"), py::arg("zb"),
        py::arg("w"), py::arg("ea"), py::arg("order"), "cable::Evaluate<float> per point; see cdpr.cable.evaluate");
  m.def("evaluate_float64", &EvaluateArrays<double>, py::arg("n"), py::arg("tbx"), py::arg("xb"), py::arg("zb"),
        py::arg("w"), py::arg("ea"), py::arg("order"), "cable::Evaluate<double> per point; see cdpr.cable.evaluate");
  m.def("c1_float32", &C1Arrays<float>, py::arg("n"), py::arg("tbx"), py::arg("xb"), py::arg("zb"), py::arg("w"));
  m.def("c1_float64", &C1Arrays<double>, py::arg("n"), py::arg("tbx"), py::arg("xb"), py::arg("zb"), py::arg("w"));
}

}  // namespace cdpr::python
