// What the whole-run tests of tests/sim share: loading a scenario (a failure is a test failure naming the
// loader's message) and running it in-process with the exit code the test expects.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "sim/scenario.h"
#include "sim/simulation.h"

namespace cdpr::sim::test_support {

inline Scenario LoadScenarioOrFail(const std::string& path) {
  Scenario s;
  std::string error;
  EXPECT_TRUE(LoadScenario(path, &s, &error)) << path << ": " << error;
  return s;
}

inline Scenario LoadBuiltInScenarioOrFail(const std::string& name) {
  const std::string path = BuiltInScenarioPath(name);
  EXPECT_FALSE(path.empty()) << "no built-in scenario " << name;
  return LoadScenarioOrFail(path);
}

// Runs on the in-process bus `bus_uri` and checks RunSimulation's exit code (0 clean, 1 faults, 2 refused, 3
// degraded: calibration refused).
inline Summary RunInProcess(const Scenario& s, const std::string& bus_uri, int expected_rc) {
  RunOptions o;
  o.bus_uri = bus_uri;
  Summary sum;
  EXPECT_EQ(RunSimulation(s, o, &sum), expected_rc) << SummaryText(sum) << sum.error;
  return sum;
}

}  // namespace cdpr::sim::test_support
