// Fuzzes the simulation scenario loader (host_sim/sim ParseScenario, the text half of LoadScenario) with any
// bytes as the JSON file.
// Properties: no crash, no UB, no exception out of the loader (a wrong JSON type is a bad value like any
// other); false comes with a message naming the problem; a loaded scenario has a positive finite mass, at
// least one finite waypoint, positive finite speed and acceleration limits, finite non-negative times and
// gains, and positive finite sweep masses.
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz_input.h"
#include "sim/scenario.h"

namespace {

bool NonNegativeFinite(double v) { return std::isfinite(v) && v >= 0; }
bool PositiveFinite(double v) { return std::isfinite(v) && v > 0; }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  cdpr::sim::Scenario scenario;
  scenario.name = "untouched";
  std::string error;
  if (!cdpr::sim::ParseScenario(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz input", &scenario,
                                &error)) {
    CDPR_FUZZ_REQUIRE(!error.empty());
    CDPR_FUZZ_REQUIRE(scenario.name == "untouched");
    return 0;
  }
  CDPR_FUZZ_REQUIRE(PositiveFinite(scenario.mass_kg));
  if (scenario.self_calibration.enabled) {
    // The run makes its path from the poses it chooses: no waypoints nor trajectory file with it.
    CDPR_FUZZ_REQUIRE(scenario.waypoints_com_m.empty() && scenario.trajectory_csv.empty());
  } else {
    CDPR_FUZZ_REQUIRE(!scenario.waypoints_com_m.empty());
  }
  for (const auto& p : scenario.waypoints_com_m) CDPR_FUZZ_REQUIRE(p.allFinite());
  CDPR_FUZZ_REQUIRE(PositiveFinite(scenario.limits.velocity_max_m_per_s) &&
                    PositiveFinite(scenario.limits.acceleration_max_m_per_s2));
  CDPR_FUZZ_REQUIRE(NonNegativeFinite(scenario.limits.smoothing_s) && NonNegativeFinite(scenario.dwell_s) &&
                    NonNegativeFinite(scenario.start_hold_s) && NonNegativeFinite(scenario.end_hold_s) &&
                    NonNegativeFinite(scenario.internal_force_gain) && PositiveFinite(scenario.sweep_step_s));
  for (double m : scenario.mass_sweep_kg) CDPR_FUZZ_REQUIRE(PositiveFinite(m));
  return 0;
}
