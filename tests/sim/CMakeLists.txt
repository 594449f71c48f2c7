# Simulator tests: the plant, lockstep runs in-process and over UDP in a private network namespace, and the
# fault-injection outcomes of issue 5 section 4.
cdpr_add_gtest(sim_plant_test SOURCES plant_test.cc LIBS cdpr_sim_plant cdpr_coordinator_planner)
