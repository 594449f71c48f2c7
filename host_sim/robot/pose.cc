#include "robot/pose.h"

#include <Eigen/Geometry>
#include <cmath>

namespace cdpr::robot {

Matrix3 RotationFromXyzEuler(const Vector3& angles_rad) {
  return (Eigen::AngleAxisd(angles_rad.x(), Vector3::UnitX()) * Eigen::AngleAxisd(angles_rad.y(), Vector3::UnitY()) *
          Eigen::AngleAxisd(angles_rad.z(), Vector3::UnitZ()))
      .toRotationMatrix();
}

Vector3 XyzEulerFromRotation(const Matrix3& r) {
  // R = Rx(a) Ry(b) Rz(c): r02 = sin b, r12 = -sin a cos b, r22 = cos a cos b, r01 = -cos b sin c, r00 = cos b cos c.
  return Vector3(std::atan2(-r(1, 2), r(2, 2)), std::asin(std::fmax(-1.0, std::fmin(1.0, r(0, 2)))),
                 std::atan2(-r(0, 1), r(0, 0)));
}

}  // namespace cdpr::robot
