// A plant whose truth differs from the robot file, held at poses, and what its sensors read there: the data
// of a calibration without the whole simulator (tests, the Monte Carlo of docs/calibration.md). At each
// commanded pose the coordinator's lengths come from the robot file (coordinator::SetpointPlanner, the
// order-3 model); the platform settles where the truth's exact catenaries balance the carried body
// (host_sim/statics); the sensors read the truth there plus white Gaussian noise.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "calibration/gauge.h"
#include "calibration/measurements.h"
#include "robot/robot_model.h"

namespace cdpr::calibration {

// A tension gauge's and a slope sensor's systematic errors (the robustness envelope's, docs/robustness.md):
// the gauge reads (1 + tension_gain_error) T + tension_offset_n, the slope sensor the slope + slope_offset_rad.
struct SensorBias {
  double tension_offset_n = 0;
  double tension_gain_error = 0;
  double slope_offset_rad = 0;
};

struct PlantTruth {
  robot::RobotModel robot;  // exit points, EA0 and weight factors of the plant
  std::array<double, robot::kMaxCables> encoder_zero_m{};
  std::array<SensorBias, robot::kMaxCables> sensor_bias{};
  robot::MassProperties body;  // what the cables carry
};

struct Hold {
  robot::Pose commanded;
  robot::Pose settled;  // the plant's equilibrium
  PoseSamples samples;
};

// false with `error` naming the pose when the planner or the plant's statics fails there.
bool SimulateHolds(const robot::RobotModel& nominal, const PlantTruth& truth, const std::vector<robot::Pose>& commanded,
                   const SensorNoise& noise, std::uint64_t seed, std::vector<Hold>* out, std::string* error);

// The same, holding at every commanded pose once per internal-force level: the planned lengths shortened
// along the null space of the wrench matrix (coordinator::NullSpaceLengthCorrection) so that the cables'
// horizontal forces rise by the projection of a uniform `level` N onto the forces that leave the platform's
// wrench unchanged. At one position the tensions then change while the geometry barely does, which tells each
// cable's EA0 from its zero. A redundant robot only (CoGiRo: 8 cables, 6 DOF); false naming the pose
// otherwise. With `skipped` given, a pose where the plant finds no equilibrium (a cable slack under the plant's
// errors) is left out and named there, as a coordinator leaves out a hold it cannot make, instead of failing.
bool SimulateHolds(const robot::RobotModel& nominal, const PlantTruth& truth, const std::vector<robot::Pose>& commanded,
                   const std::vector<double>& internal_force_levels_n, const SensorNoise& noise, std::uint64_t seed,
                   std::vector<Hold>* out, std::string* error, std::vector<std::string>* skipped = nullptr);

// The observability pose set for CoGiRo-like robots: a grid over the box [lo, hi] of the centre of mass
// (grid(0) x grid(1) x grid(2) positions, at least 2 per axis), each at a tilt that changes from pose to pose (+-tilt
// about x, y, z in turn), so that every cable's length, direction and tension vary independently of the others'.
std::vector<robot::Pose> ObservabilityPoses(const robot::RobotModel& nominal, const robot::Vector3& lo,
                                            const robot::Vector3& hi, double tilt_rad,
                                            const Eigen::Vector3i& grid = Eigen::Vector3i(3, 3, 2));

std::vector<PoseSamples> SamplesOf(const std::vector<Hold>& holds);

// `count` poses uniform in the box of the centre of mass, each tilted by up to tilt_rad about each axis,
// drawn from `seed`: poses the calibration has not seen.
std::vector<robot::Pose> HeldOutPoses(const robot::RobotModel& nominal, const robot::Vector3& lo,
                                      const robot::Vector3& hi, double tilt_rad, int count, std::uint64_t seed);

// The truth moved by a rigid motion that keeps the vertical (gauge.h): the same plant in another frame.
PlantTruth TruthInFrame(const PlantTruth& truth, const GaugeTransform& t);

// What the coordinator plans with and what each winch takes as its encoder's zero error.
struct CoordinatorModel {
  robot::RobotModel robot;
  std::array<double, robot::kMaxCables> encoder_zero_m{};
};

// The coordinator's model a calibration implies: the robot file with its exit points and EA0 factors
// replaced (CalibratedRobot), and its encoder zeros.
CoordinatorModel CoordinatorModelOf(const robot::RobotModel& file, const CalibrationParameters& p);

// The largest errors of a calibration against the truth in its frame (TruthInFrame): the exit point's
// distance, the encoder zero's, and the EA0 factor's relative error.
// The largest error of each kind over the cables. The sensor-bias errors count every gauge whether or not the
// fit solved for it (an unsolved bias is then its whole truth).
struct ParameterErrors {
  double exit_point_max_m = 0, encoder_zero_max_m = 0, axial_stiffness_max = 0;
  double tension_offset_max_n = 0, slope_offset_max_rad = 0, tension_gain_max = 0;
};
ParameterErrors CompareWithTruth(const CalibrationParameters& got, const PlantTruth& truth_in_frame);

// The static platform error at each commanded pose: the coordinator plans the lengths with `model`, each
// winch drives its encoder to the length plus its zero error, and the truth settles; the distance between
// the commanded and the settled centre of mass (`error_vectors_m`, optional: settled minus commanded). false with
// `error` naming the pose that fails.
bool StaticPositionErrors(const CoordinatorModel& model, const PlantTruth& truth,
                          const std::vector<robot::Pose>& commanded, std::vector<double>* error_m, std::string* error,
                          std::vector<robot::Vector3>* error_vectors_m = nullptr);

}  // namespace cdpr::calibration
