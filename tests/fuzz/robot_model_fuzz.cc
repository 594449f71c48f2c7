// Fuzzes the robot description loader (host_sim/robot ParseRobotModel, the text half of LoadRobotModel) with
// any bytes as the JSON file.
// Properties: no crash, no UB, no exception out of the loader; a failure has a message and leaves the model
// untouched; a loaded model has 1..kMaxCables cables, finite points, a positive finite mass, cable weight,
// density, gravity and tension bounds with min < max, and an axial stiffness > 0 (+inf: inextensible).
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz_input.h"
#include "robot/robot_model.h"

namespace {

using namespace cdpr::robot;

bool PositiveFinite(double v) { return std::isfinite(v) && v > 0; }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  RobotModel model;
  model.name = "untouched";
  model.cable_count = -1;
  std::string error;
  const Status s =
      ParseRobotModel(std::string_view(reinterpret_cast<const char*>(data), size), "'fuzz input'", &model, &error);
  if (s != Status::kOk) {
    CDPR_FUZZ_REQUIRE(!error.empty());
    CDPR_FUZZ_REQUIRE(model.name == "untouched" && model.cable_count == -1);
    return 0;
  }
  CDPR_FUZZ_REQUIRE(model.cable_count >= 1 && model.cable_count <= kMaxCables);
  CDPR_FUZZ_REQUIRE(model.exit_points_m.allFinite() && model.attachment_points_m.allFinite());
  CDPR_FUZZ_REQUIRE(PositiveFinite(model.platform.mass_kg) && model.platform.center_of_mass_m.allFinite() &&
                    model.platform.inertia_at_com_kg_m2.allFinite());
  const CableSpec& c = model.cable;
  CDPR_FUZZ_REQUIRE(PositiveFinite(c.linear_density_kg_per_m) && PositiveFinite(c.weight_per_length_n_per_m));
  CDPR_FUZZ_REQUIRE(PositiveFinite(model.gravity_m_per_s2));
  CDPR_FUZZ_REQUIRE(c.axial_stiffness_n > 0 && !std::isnan(c.axial_stiffness_n));
  CDPR_FUZZ_REQUIRE(PositiveFinite(c.tension_min_n) && PositiveFinite(c.tension_max_n) &&
                    c.tension_min_n < c.tension_max_n);
  if (model.winch.present) {
    CDPR_FUZZ_REQUIRE(PositiveFinite(model.winch.drum_radius_m) && PositiveFinite(model.winch.belt_ratio));
  }
  return 0;
}
