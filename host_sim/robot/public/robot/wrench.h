// Wrenches on the platform at its origin P (world frame axes): per-cable forces, gravity, the wrench
// matrices of the massless model and of the linearized hefty-cable model (20) of papers/000, and the
// equilibrium residual that any tension-distribution result can be checked with.
//
// Sign conventions: a cable's force ON THE PLATFORM at B_i, for a catenary with horizontal force H > 0
// (tau_bx) and vertical force on B `vertical_force_b_n` (= -tau_bz, positive upward), is
//   F_i = -H u_i + vertical_force_b_n e_z,   u_i = horizontal direction A_i -> B_i.
// Wrench rows: (F; (R b_i) x F) for 6 DOF, (F) for a point mass.
#pragma once

#include "robot/inverse_kinematics.h"
#include "robot/robot_model.h"
#include "robot/types.h"

namespace cdpr::robot {

// Force of one cable on the platform (see above), world frame.
inline Vector3 CableForceOnPlatform(const CableGeometry& g, double horizontal_force_n, double vertical_force_b_n) {
  return -horizontal_force_n * g.horizontal_direction + vertical_force_b_n * Vector3::UnitZ();
}

// The wrench at P of a force applied at offset r (world frame) from P; `dof` 3 or 6.
Wrench WrenchOfForce(const Vector3& force_n, const Vector3& offset_m, int dof);

// Gravity on a body of mass `body` (centre of mass in the platform frame) at `pose`, as a wrench at P.
Wrench GravityWrench(const RobotModel& robot, const Pose& pose, const MassProperties& body);

// Massless cables: column i = wrench of a unit tension along B_i -> A_i. W t + gravity = 0 at equilibrium.
WrenchMatrix UnitTensionWrenchMatrix(const RobotModel& robot, const CableGeometries& g);

// Linearized hefty cables (20): tau_bz = (zb/xb) tau_bx + w L / 2. With the force on B equal to
// -tau_bx (B - A) / xb - (w L / 2) e_z, the equilibrium is W tbx = f - f0 with
//   column i of W = wrench of (A_i - B_i) / xb_i, f = -gravity wrench, f0 = sum of wrenches of -(w L_i/2) e_z.
WrenchMatrix HorizontalForceWrenchMatrix(const RobotModel& robot, const CableGeometries& g);
Wrench LinearizedSagWrench(const RobotModel& robot, const CableGeometries& g);  // f0 above

// Sum of the cable wrenches plus gravity: zero at equilibrium. horizontal_force_n and vertical_force_b_n
// per cable (size robot.cable_count), as in CableForceOnPlatform.
Wrench WrenchResidual(const RobotModel& robot, const Pose& pose, const CableGeometries& g, const MassProperties& body,
                      const CableVector& horizontal_force_n, const CableVector& vertical_force_b_n);

// Same, for massless cables with tensions t along B_i -> A_i.
Wrench WrenchResidualMassless(const RobotModel& robot, const Pose& pose, const CableGeometries& g,
                              const MassProperties& body, const CableVector& tension_n);

}  // namespace cdpr::robot
