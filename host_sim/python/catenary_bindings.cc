// cdpr._core.catenary: the exact elastic catenary (host_sim/catenary SolveForward / SolveInverse, double)
// over arrays, each point a cold solve (no warm start, so a result never depends on the order of the points).
#include <cstdint>
#include <limits>

#include "array_args.h"
#include "bindings.h"
#include "catenary/catenary.h"

namespace cdpr::python {
namespace {

namespace py = pybind11;
using catenary::Status;

enum class Direction { kForward, kInverse };

// `given`: L0 (forward) or H (inverse).
template <Direction kDirection>
py::dict SolveArrays(std::size_t n, const FlatArray<double>& span, const FlatArray<double>& height,
                     const FlatArray<double>& given, const FlatArray<double>& ea, const FlatArray<double>& w) {
  const char* given_name = kDirection == Direction::kForward ? "length" : "horizontal_force";
  const FlatInput<double> in_span = CheckedInput(span, "span", n), in_height = CheckedInput(height, "height", n),
                          in_given = CheckedInput(given, given_name, n), in_ea = CheckedInput(ea, "EA0", n),
                          in_w = CheckedInput(w, "w", n);
  const auto count = static_cast<py::ssize_t>(n);
  FlatArray<double> h(count), fa(count), fb(count), l0(count), ta(count), tb(count);
  FlatArray<std::int32_t> iterations(count);
  FlatArray<std::uint8_t> status(count);
  double* const out[6] = {h.mutable_data(),  fa.mutable_data(), fb.mutable_data(),
                          l0.mutable_data(), ta.mutable_data(), tb.mutable_data()};
  std::int32_t* const out_iterations = iterations.mutable_data();
  std::uint8_t* const out_status = status.mutable_data();
  {
    py::gil_scoped_release release;
    constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t i = 0; i < n; ++i) {
      catenary::CatenarySolution<double> s;
      s.horizontal_force_n = s.vertical_force_a_n = s.vertical_force_b_n = kNaN;  // kept on failure
      s.unstrained_length_m = s.tension_a_n = s.tension_b_n = kNaN;
      const catenary::PlaneEndpoint<double> end{in_span[i], in_height[i]};
      const catenary::CableProperties<double> cable{in_w[i], in_ea[i]};
      const Status st = kDirection == Direction::kForward
                            ? catenary::SolveForward<double>(end, in_given[i], cable, nullptr, &s)
                            : catenary::SolveInverse<double>(end, in_given[i], cable, nullptr, &s);
      out[0][i] = s.horizontal_force_n;
      out[1][i] = s.vertical_force_a_n;
      out[2][i] = s.vertical_force_b_n;
      out[3][i] = s.unstrained_length_m;
      out[4][i] = s.tension_a_n;
      out[5][i] = s.tension_b_n;
      out_iterations[i] = st == Status::kOk ? s.iterations : -1;
      out_status[i] = static_cast<std::uint8_t>(st);
    }
  }
  py::dict result;
  result["horizontal_force"] = h;
  result["vertical_force_a"] = fa;
  result["vertical_force_b"] = fb;
  result["unstrained_length"] = l0;
  result["tension_a"] = ta;
  result["tension_b"] = tb;
  result["iterations"] = iterations;
  result["status"] = status;
  return result;
}

}  // namespace

void RegisterCatenary(py::module_& m) {
  // code -> name (catenary/status.h)
  m.attr("STATUS_NAMES") = StatusNames(Status::kNullOutput, catenary::Name);
  m.def("forward", &SolveArrays<Direction::kForward>, py::arg("n"), py::arg("span"), py::arg("height"),
        py::arg("length"), py::arg("ea"), py::arg("w"), "SolveForward<double> per point; see cdpr.catenary.forward");
  m.def("inverse", &SolveArrays<Direction::kInverse>, py::arg("n"), py::arg("span"), py::arg("height"),
        py::arg("horizontal_force"), py::arg("ea"), py::arg("w"),
        "SolveInverse<double> per point; see cdpr.catenary.inverse");
}

}  // namespace cdpr::python
