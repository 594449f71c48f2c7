# The simulator: plant (drums, exact elastic catenaries, platform), HAL implementations backed by it,
# lockstep time, fault injection, scenarios, and the cdpr_sim executable.
add_library(cdpr_sim_plant STATIC drum_model.cc platform_statics.cc plant.cc)
target_include_directories(cdpr_sim_plant PUBLIC public)
target_link_libraries(cdpr_sim_plant PUBLIC cdpr_robot cdpr_catenary cdpr_hal Eigen3::Eigen PRIVATE cdpr_warnings)
