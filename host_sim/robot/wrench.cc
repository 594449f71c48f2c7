#include "robot/wrench.h"

namespace cdpr::robot {

Wrench WrenchOfForce(const Vector3& force_n, const Vector3& offset_m, int dof) {
  Wrench w(dof);
  w.head<3>() = force_n;
  if (dof == 6) w.tail<3>() = offset_m.cross(force_n);
  return w;
}

Wrench GravityWrench(const RobotModel& robot, const Pose& pose, const MassProperties& body) {
  const Vector3 weight(0, 0, -body.mass_kg * robot.gravity_m_per_s2);
  return WrenchOfForce(weight, pose.rotation * body.center_of_mass_m, robot.dof());
}

WrenchMatrix UnitTensionWrenchMatrix(const RobotModel& robot, const CableGeometries& g) {
  WrenchMatrix w(robot.dof(), g.count);
  for (int i = 0; i < g.count; ++i) {
    const Vector3 towards_a = (g[i].exit_point_m - g[i].attachment_world_m) / g[i].chord_m;
    w.col(i) = WrenchOfForce(towards_a, g[i].attachment_offset_m, robot.dof());
  }
  return w;
}

WrenchMatrix HorizontalForceWrenchMatrix(const RobotModel& robot, const CableGeometries& g) {
  WrenchMatrix w(robot.dof(), g.count);
  for (int i = 0; i < g.count; ++i) {
    const Vector3 per_unit_tbx = (g[i].exit_point_m - g[i].attachment_world_m) / g[i].span_m;
    w.col(i) = WrenchOfForce(per_unit_tbx, g[i].attachment_offset_m, robot.dof());
  }
  return w;
}

Wrench LinearizedSagWrench(const RobotModel& robot, const CableGeometries& g) {
  Wrench f0 = Wrench::Zero(robot.dof());
  for (int i = 0; i < g.count; ++i) {
    const Vector3 half_weight(0, 0, -0.5 * robot.cable.weight_per_length_n_per_m * g[i].chord_m);
    f0 += WrenchOfForce(half_weight, g[i].attachment_offset_m, robot.dof());
  }
  return f0;
}

Wrench WrenchResidual(const RobotModel& robot, const Pose& pose, const CableGeometries& g, const MassProperties& body,
                      const CableVector& horizontal_force_n, const CableVector& vertical_force_b_n) {
  Wrench r = GravityWrench(robot, pose, body);
  for (int i = 0; i < g.count; ++i) {
    r += WrenchOfForce(CableForceOnPlatform(g[i], horizontal_force_n(i), vertical_force_b_n(i)),
                       g[i].attachment_offset_m, robot.dof());
  }
  return r;
}

Wrench WrenchResidualMassless(const RobotModel& robot, const Pose& pose, const CableGeometries& g,
                              const MassProperties& body, const CableVector& tension_n) {
  return GravityWrench(robot, pose, body) + UnitTensionWrenchMatrix(robot, g) * tension_n;
}

}  // namespace cdpr::robot
