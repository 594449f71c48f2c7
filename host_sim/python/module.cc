// cdpr._core: the extension module behind the Python package cdpr (see bindings.h).
#include "bindings.h"

PYBIND11_MODULE(_core, m) {
  m.doc() =
      "C++ core of the cdpr package; use the cdpr.cable, cdpr.catenary, cdpr.robot, cdpr.tension, cdpr.sim modules";
  pybind11::module_ cable = m.def_submodule("cable", "firmware/cable: the closed-form hefty-cable model");
  pybind11::module_ catenary = m.def_submodule("catenary", "host_sim/catenary: the exact elastic catenary");
  pybind11::module_ robot = m.def_submodule("robot", "host_sim/robot and host_sim/statics");
  pybind11::module_ tension = m.def_submodule("tension", "host_sim/tension: tension distribution");
  cdpr::python::RegisterCable(cable);
  cdpr::python::RegisterCatenary(catenary);
  cdpr::python::RegisterRobot(robot);
  cdpr::python::RegisterTension(tension);
  pybind11::module_ sim = m.def_submodule("sim", "host_sim/sim: the lockstep simulation in this process");
  cdpr::python::RegisterSim(sim);
}
