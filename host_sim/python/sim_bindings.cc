// cdpr._core.sim: one simulation run in this process (host_sim/sim RunSimulation on the in-process bus, the
// winch controllers in this process), its summary as cdpr_sim --json prints it (sim::SummaryJson). The
// Python half (cdpr/sim.py) resolves the scenario and checks the overrides; this half parses the scenario
// text, applies the run's overrides, and runs with the GIL released, so that threads (a Dask worker's, a
// thread pool's) can run other simulations or Python meanwhile.
#include <pybind11/stl.h>

#include <cstdint>
#include <optional>
#include <string>

#include "bindings.h"
#include "sim/scenario.h"
#include "sim/simulation.h"

namespace cdpr::python {
namespace {

namespace py = pybind11;

struct RunOverrides {
  std::optional<std::uint64_t> seed, tolerance_sample;
  double exchange_rate_hz = 0, control_rate_hz = 0;  // 0: the scenario's
  bool no_stiffness_calibration = false;
};

// (exit code, summary JSON text, error): exit code as cdpr_sim's (sim/simulation.h RunSimulation); -1 with
// `error` when the scenario text does not load or an override does not fit it (nothing ran).
py::tuple Run(const std::string& scenario_json, const std::string& source_name, const RunOverrides& o,
              const std::string& log_dir) {
  int rc = -1;
  std::string error, json;
  {
    py::gil_scoped_release release;
    sim::Scenario scenario;
    if (sim::ParseScenario(scenario_json, source_name, &scenario, &error)) {
      if (o.seed) scenario.seed = *o.seed;
      if (o.tolerance_sample) scenario.tolerance_seed = o.tolerance_sample;
      if (o.exchange_rate_hz > 0) scenario.exchange_rate_hz = o.exchange_rate_hz;
      if (o.control_rate_hz > 0) scenario.control_rate_hz = o.control_rate_hz;
      if (o.no_stiffness_calibration) scenario.stiffness_calibration.duration_s = 0;
      error = sim::CalibrationRefusal(scenario);
      if (error.empty()) {
        sim::RunOptions options;  // cdpr_sim's defaults for the in-process bus: inproc:sim, winches in-process
        options.out_dir = log_dir;
        sim::Summary summary;
        rc = sim::RunSimulation(scenario, options, &summary);
        json = sim::SummaryJson(summary);
      } else {
        error = "scenario '" + scenario.name + "': " + error + " (no_stiffness_calibration=True runs it uncalibrated)";
      }
    }
  }
  return py::make_tuple(rc, json, error);
}

// "" when the scenario text loads, else the loader's message (nothing runs).
std::string CheckScenario(const std::string& scenario_json, const std::string& source_name) {
  sim::Scenario scenario;
  std::string error;
  return sim::ParseScenario(scenario_json, source_name, &scenario, &error) ? "" : error;
}

}  // namespace

void RegisterSim(py::module_& m) {
  py::class_<RunOverrides>(m, "RunOverrides")
      .def(py::init<>())
      .def_readwrite("seed", &RunOverrides::seed)
      .def_readwrite("tolerance_sample", &RunOverrides::tolerance_sample)
      .def_readwrite("exchange_rate_hz", &RunOverrides::exchange_rate_hz)
      .def_readwrite("control_rate_hz", &RunOverrides::control_rate_hz)
      .def_readwrite("no_stiffness_calibration", &RunOverrides::no_stiffness_calibration);
  m.def("run", &Run, py::arg("scenario_json"), py::arg("source_name"), py::arg("overrides"), py::arg("log_dir"));
  m.def("check_scenario", &CheckScenario, py::arg("scenario_json"), py::arg("source_name"));
  m.def("builtin_scenario_path", &sim::BuiltInScenarioPath, py::arg("name"));
}

}  // namespace cdpr::python
