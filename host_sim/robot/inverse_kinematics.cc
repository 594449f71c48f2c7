#include "robot/inverse_kinematics.h"

#include <cmath>

namespace cdpr::robot {

Status InverseKinematics(const RobotModel& robot, const Pose& pose, CableGeometries* out) {
  if (!pose.position_m.allFinite() || !pose.rotation.allFinite()) return Status::kBadPose;
  if (!robot.point_mass && !(pose.rotation.transpose() * pose.rotation).isIdentity(1e-9)) return Status::kBadPose;
  Status status = Status::kOk;
  out->count = robot.cable_count;
  for (int i = 0; i < robot.cable_count; ++i) {
    CableGeometry& g = out->cable[static_cast<std::size_t>(i)];
    g.exit_point_m = robot.exit_point(i);
    g.attachment_offset_m = robot.point_mass ? Vector3::Zero() : Vector3(pose.rotation * robot.attachment_point(i));
    g.attachment_world_m = pose.position_m + g.attachment_offset_m;
    const Vector3 ab = g.attachment_world_m - g.exit_point_m;
    g.span_m = std::hypot(ab.x(), ab.y());
    g.height_m = ab.z();
    g.chord_m = ab.norm();
    if (g.span_m > 0) {
      g.horizontal_direction = Vector3(ab.x() / g.span_m, ab.y() / g.span_m, 0);
      g.azimuth_rad = std::atan2(ab.y(), ab.x());
    } else {
      g.horizontal_direction = Vector3::UnitX();
      g.azimuth_rad = 0;
      status = Status::kVerticalCable;
    }
  }
  return status;
}

}  // namespace cdpr::robot
