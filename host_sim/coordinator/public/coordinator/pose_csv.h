// A user's own trajectory: time-stamped poses of the platform from a CSV file, one row per pose,
//   t_s, x_m, y_m, z_m, roll_deg, pitch_deg, yaw_deg
// with the units in the column names (x_mm, roll_rad, ... also accepted; columns in any order, '#' lines are
// comments). Position: the platform frame's origin P (robot/pose.h, the reference point the robot file's
// attachment points B are given in). Orientation: the project's X-Y-Z Euler angles, R = Rx(roll) Ry(pitch)
// Rz(yaw) (robot/pose.h, papers/000 Section VI-A).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "robot/types.h"

namespace cdpr::coordinator {

struct PoseSample {
  double time_s = 0;
  robot::Vector3 position_m = robot::Vector3::Zero();     // of P
  robot::Vector3 xyz_euler_rad = robot::Vector3::Zero();  // roll, pitch, yaw
  int line = 0;                                           // in the file, for messages
};

// false with `error` = "SOURCE:LINE: ..." naming the column and the value at fault: no header, a missing or
// unknown column, a value that is not a finite decimal number (hexadecimal too), time not strictly increasing
// or negative, fewer than two rows, a row with too few or too many fields.
bool ParsePoseCsv(std::string_view text, const std::string& source_name, std::vector<PoseSample>* out,
                  std::string* error);
bool LoadPoseCsv(const std::string& path, std::vector<PoseSample>* out, std::string* error);

}  // namespace cdpr::coordinator
