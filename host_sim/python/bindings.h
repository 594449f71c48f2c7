// The C++ half of the Python package `cdpr` (host_sim/python/cdpr): one registration function per
// submodule of the extension module cdpr._core. The Python half adds broadcasting, dtype rules and the
// exceptions; this half only calls the project's public APIs on arrays it has checked.
#pragma once

#include <pybind11/pybind11.h>

namespace cdpr::python {

void RegisterCable(pybind11::module_& m);     // firmware/cable: cdpr::cable::Evaluate<float|double>
void RegisterCatenary(pybind11::module_& m);  // host_sim/catenary: SolveForward / SolveInverse<double>
void RegisterRobot(pybind11::module_& m);     // host_sim/robot + host_sim/statics
void RegisterTension(pybind11::module_& m);   // host_sim/tension
void RegisterSim(pybind11::module_& m);       // host_sim/sim: one simulation run, its cdpr_sim --json summary

}  // namespace cdpr::python
