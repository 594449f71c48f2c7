// Geometry, masses and cable data of one CDPR, loaded from ../shared/data/<robot>.json (no numbers in code).
// Conventions: world (base) frame z up; exit points A_i in the world frame; attachment points B_i in the
// platform frame (origin P). A point-mass robot (camera robot) has every B_i at P and 3 DOF.
#pragma once

#include <string>
#include <string_view>

#include "robot/status.h"
#include "robot/types.h"

namespace cdpr::robot {

struct CableSpec {
  double linear_density_kg_per_m = 0;
  double weight_per_length_n_per_m = 0;  // w
  double young_modulus_pa = 0;           // E; +inf for an inextensible cable (camera robot)
  double cross_section_m2 = 0;           // A0; 0 when unknown (inextensible)
  double axial_stiffness_n = 0;          // EA0 = E A0; +inf for an inextensible cable
  double tension_min_n = 0;              // bounds used by tension distribution
  double tension_max_n = 0;
};

struct WinchSpec {
  bool present = false;
  double drum_radius_m = 0;
  double belt_ratio = 0;
  double inertia_at_drum_axis_kg_m2 = 0;
  double inertia_at_motor_axis_kg_m2 = 0;
};

// What damps the moving plant (the simulator's lumped-mass cables, docs/cable_dynamics.md "the plant on lumped
// cables"): the robot file's optional "damping" object. The defaults and their sources are in docs/cable_dynamics.md
// section 6.
struct DampingSpec {
  double air_density_kg_per_m3 = 1.2;   // dry air at 20 C, 1 atm
  double cable_diameter_m = 0;          // 0: the cable's "diameter" key; no drag on the cables if neither
  double cable_drag_coefficient = 1.2;  // a circular cylinder across the flow, Re ~ 1e2..1e5
  // Kelvin-Voigt internal damping: the axial damping ratio of the cable at cable_damping_frequency_hz (the
  // ratio of a Kelvin-Voigt cable grows with the frequency).
  double cable_damping_ratio = 0.01;
  double cable_damping_frequency_hz = 5;
  double platform_drag_area_m2 = 0;         // frontal area; 0: no drag on the platform
  double platform_drag_coefficient = 1.05;  // a cube face-on
};

// Mass of a rigid body carried by the cables, centre of mass in the platform frame.
struct MassProperties {
  double mass_kg = 0;
  Vector3 center_of_mass_m = Vector3::Zero();
  Matrix3 inertia_at_com_kg_m2 = Matrix3::Zero();  // the tensor (products of inertia negated from the JSON)
};

struct RobotModel {
  std::string name;
  int cable_count = 0;
  bool point_mass = false;  // 3 DOF, all B_i = P
  Eigen::Matrix<double, 3, kMaxCables> exit_points_m = Eigen::Matrix<double, 3, kMaxCables>::Zero();        // A_i
  Eigen::Matrix<double, 3, kMaxCables> attachment_points_m = Eigen::Matrix<double, 3, kMaxCables>::Zero();  // B_i
  MassProperties platform;  // the platform's own mass (CoGiRo: CAD mass; camera robot: end effector mass)
  CableSpec cable;
  // Per cable, its EA0 as a factor on cable.axial_stiffness_n: 1 in every robot file; a simulated plant's
  // truth differs per cable (sim/tolerance_envelope.h). AxialStiffnessN(i) is what the cable has.
  Eigen::Array<double, kMaxCables, 1> axial_stiffness_factor = Eigen::Array<double, kMaxCables, 1>::Ones();
  // Per cable, its weight per length as a factor on cable.weight_per_length_n_per_m, likewise (1 in every robot
  // file; a plant's truth, sim/plant_errors.h). WeightPerLengthNPerM(i) is what the cable weighs.
  Eigen::Array<double, kMaxCables, 1> weight_per_length_factor = Eigen::Array<double, kMaxCables, 1>::Ones();
  // Per cable, how much more than the cable's unstrained length its encoder reads at zero counts: 0 in every
  // robot file; a calibrated file's "calibration": {"encoder_zero_m": [...]} (docs/calibration.md). A winch
  // configured from the model takes its length at zero count that much shorter.
  Eigen::Array<double, kMaxCables, 1> encoder_zero_m = Eigen::Array<double, kMaxCables, 1>::Zero();
  // Per cable, its gauges' calibration likewise ("calibration": "tension_offset_n", "tension_gain_error",
  // "slope_offset_rad"): the tension gauge reads (1 + gain error) T + offset, the slope sensor the slope +
  // offset. A winch configured from the model takes its readings back by them (winch/config.h).
  Eigen::Array<double, kMaxCables, 1> tension_offset_n = Eigen::Array<double, kMaxCables, 1>::Zero();
  Eigen::Array<double, kMaxCables, 1> tension_gain_error = Eigen::Array<double, kMaxCables, 1>::Zero();
  Eigen::Array<double, kMaxCables, 1> slope_offset_rad = Eigen::Array<double, kMaxCables, 1>::Zero();
  // One sigma of each, where a calibrated file states them ("tension_offset_sigma_n", "tension_gain_sigma",
  // "slope_offset_sigma_rad"): how well the calibration knows them. -1 on every cable: not stated.
  Eigen::Array<double, kMaxCables, 1> tension_offset_sigma_n = Eigen::Array<double, kMaxCables, 1>::Constant(-1);
  Eigen::Array<double, kMaxCables, 1> tension_gain_sigma = Eigen::Array<double, kMaxCables, 1>::Constant(-1);
  Eigen::Array<double, kMaxCables, 1> slope_offset_sigma_rad = Eigen::Array<double, kMaxCables, 1>::Constant(-1);
  WinchSpec winch;
  DampingSpec damping;
  double gravity_m_per_s2 = 0;  // "gravity" key, else weight_per_length / linear_density
  // The plane z = 0 is the floor, which the platform cannot go below: the convention of the robot files (z up
  // from the ground; cogiro.json says so, camera_robot.json's poles stand on it). A file whose frame is
  // elsewhere says "base_frame_on_ground": false.
  bool base_frame_on_ground = true;

  int dof() const { return point_mass ? 3 : 6; }
  Vector3 exit_point(int i) const { return exit_points_m.col(i); }
  Vector3 attachment_point(int i) const { return attachment_points_m.col(i); }
  double AxialStiffnessN(int i) const { return cable.axial_stiffness_n * axial_stiffness_factor(i); }
  double WeightPerLengthNPerM(int i) const { return cable.weight_per_length_n_per_m * weight_per_length_factor(i); }
};

// Reads one robot description. On failure `error` names the key or value at fault; `out` is untouched.
Status LoadRobotModel(const std::string& json_path, RobotModel* out, std::string* error);
// The same from the file's text; `source_name` (say "'cogiro.json'") starts the message of a parse error.
Status ParseRobotModel(std::string_view json_text, const std::string& source_name, RobotModel* out, std::string* error);

// <CDPR_SHARED_DATA_DIR>/<file_name>, the directory CMake passes in (top CMakeLists.txt).
std::string SharedDataPath(const std::string& file_name);

}  // namespace cdpr::robot
