// Inverse kinematics for cables with sag: from a platform pose to the vertical plane of each cable, in which
// papers/000 (1)-(31) place A at the origin and B at (xb, zb), z up.
#pragma once

#include <array>

#include "robot/pose.h"
#include "robot/robot_model.h"
#include "robot/status.h"
#include "robot/types.h"

namespace cdpr::robot {

struct CableGeometry {
  double azimuth_rad = 0;  // of the horizontal direction A -> B, atan2(dy, dx) in the world frame
  double span_m = 0;       // xb: horizontal distance A -> B (> 0)
  double height_m = 0;     // zb: B_z - A_z, positive when B is above A
  double chord_m = 0;      // ||AB||, the massless-model length
  Vector3 horizontal_direction = Vector3::UnitX();  // unit (cos az, sin az, 0), from A towards B
  Vector3 attachment_offset_m = Vector3::Zero();    // R b_i: P -> B_i in the world frame (moment arm)
  Vector3 attachment_world_m = Vector3::Zero();     // B_i in the world frame
  Vector3 exit_point_m = Vector3::Zero();           // A_i in the world frame
};

struct CableGeometries {
  int count = 0;
  std::array<CableGeometry, kMaxCables> cable;
  const CableGeometry& operator[](int i) const { return cable[static_cast<std::size_t>(i)]; }
};

// kVerticalCable if some B_i is exactly above or below A_i (span 0); `out` is still filled then, with
// azimuth 0 and span 0 for that cable. kBadPose for a non-finite pose.
Status InverseKinematics(const RobotModel& robot, const Pose& pose, CableGeometries* out);

}  // namespace cdpr::robot
