// The plant's geometric and cable truth where it differs from the robot file (scenario key "plant_errors"):
// per cable, its exit point's offset, its encoder's zero error, its EA0 factor and its weight-per-length
// factor, given explicitly or drawn from a seed and stated sigmas. Only the plant uses them; the coordinator
// and the winches keep the robot file's values, so the errors are what a calibration has to find.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "robot/robot_model.h"
#include "robot/types.h"
#include "sim/sensor_model.h"

namespace cdpr::sim {

inline constexpr int kMaxPlantErrorCables = robot::kMaxCables;

struct CableError {
  robot::Vector3 exit_point_offset_m = robot::Vector3::Zero();  // truth A_i = robot file's A_i + this
  double encoder_zero_error_m = 0;  // > 0: the encoder reads that much more cable paid out than there is
  double axial_stiffness_factor = 1;
  double weight_per_length_factor = 1;
};

struct PlantErrors {
  bool given = false;
  std::string source;            // "explicit" or "seed N": for the summary and messages
  int explicit_cable_count = 0;  // explicit: the number of entries (each cable of the robot must have one)
  std::array<CableError, kMaxPlantErrorCables> cable{};
};

// The stated sigmas of a drawn set: each offset coordinate and encoder zero Gaussian with its sigma, the EA0
// factor uniform in its range, the weight factor Gaussian about 1.
struct PlantErrorSigmas {
  double exit_point_sigma_m = 0;
  double encoder_zero_sigma_m = 0;
  double axial_stiffness_factor_min = 1, axial_stiffness_factor_max = 1;
  double weight_per_length_factor_sigma = 0;
};

// Reads the scenario's "plant_errors" object (its JSON text), one of
//   {"cables": [{"exit_point_offset_m": [x, y, z], "encoder_zero_m": e, "axial_stiffness_factor": f,
//                "weight_per_length_factor": g}, ...]}   (each key of an entry optional: no error)
//   {"seed": N, "exit_point_sigma_m": s, "encoder_zero_sigma_m": s, "axial_stiffness_factor_range": [min, max],
//    "weight_per_length_factor_sigma": s}                 (each sigma optional: 0)
// false with `error` naming the key or value at fault; `out` is untouched then.
bool ParsePlantErrors(const std::string& json_text, PlantErrors* out, std::string* error);

// The same seed and sigmas give the same errors on every platform (sim/random.h); each cable and quantity has
// its own stream, so a robot with fewer cables draws the same errors for the cables it has.
PlantErrors DrawPlantErrors(const PlantErrorSigmas& sigmas, std::uint64_t seed);

// Makes `plant` (a copy of the robot file) the truth: exit points moved, EA0 and weight factors applied.
// false with `error` when the errors name fewer cables than the robot has or a factor is not positive.
bool ApplyPlantErrors(const PlantErrors& errors, robot::RobotModel* plant, std::string* error);

// The encoder zero errors added to the plant's per-winch sensor truth (`nominal` when the plant had none yet).
void ApplyEncoderZeroErrors(const PlantErrors& errors, int cable_count, const WinchSensorTruth& nominal,
                            bool* per_winch_sensors, WinchSensorTruth* sensors);

}  // namespace cdpr::sim
