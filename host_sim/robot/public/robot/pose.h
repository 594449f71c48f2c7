// Platform pose: position of the platform frame origin P in the world frame and the rotation platform->world.
#pragma once

#include "robot/types.h"

namespace cdpr::robot {

struct Pose {
  Vector3 position_m = Vector3::Zero();
  Matrix3 rotation = Matrix3::Identity();  // columns: platform axes in world coordinates
};

// X-Y-Z Euler angles (papers/000 Section VI-A): R = Rx(a) Ry(b) Rz(c), i.e. rotate about the fixed x, then the
// new y, then the new z.
Matrix3 RotationFromXyzEuler(const Vector3& angles_rad);
// The inverse map on (-pi, pi] x (-pi/2, pi/2) x (-pi, pi].
Vector3 XyzEulerFromRotation(const Matrix3& rotation);

inline Pose PoseFromXyzEuler(const Vector3& position_m, const Vector3& angles_rad) {
  return Pose{position_m, RotationFromXyzEuler(angles_rad)};
}

// The papers give the position of the centre of mass Pc, not of P: P = Pc - R c.
inline Pose PoseFromCenterOfMass(const Vector3& center_of_mass_world_m, const Matrix3& rotation,
                                 const Vector3& center_of_mass_platform_m) {
  return Pose{center_of_mass_world_m - rotation * center_of_mass_platform_m, rotation};
}

}  // namespace cdpr::robot
