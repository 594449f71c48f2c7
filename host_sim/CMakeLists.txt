# Host simulator: physics (exact elastic catenary, statics), coordinator math, the simulation. Eigen allowed.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
add_subdirectory(tools/cable_eval)
add_subdirectory(robot)
add_subdirectory(coordinator)
add_subdirectory(tension)
add_subdirectory(catenary)
add_subdirectory(cable_dynamics)  # the lumped-mass elastic cable (dynamics), checked against MoorDyn
add_subdirectory(statics)
add_subdirectory(sim)
add_subdirectory(realtime)  # cdpr_coordinator and cdpr_robot_emulator on the wall clock
add_subdirectory(calibration)  # exit points, encoder zeros, EA0 from the robot's own sensors
add_subdirectory(pil)        # the cross-compiled winch images in the loop (cdpr_sim --winch-image)
add_subdirectory(tools/catenary_cli)
add_subdirectory(tools/cable_dynamics)
add_subdirectory(model_compare)
add_subdirectory(python)     # the Python package cdpr (pybind11); not in sanitized builds
