// From a desired pose of the platform to what each winch is told: inverse kinematics into the cable planes,
// tension distribution (method (a) of host_sim/tension, the feasible polygon of (20)), and the unstrained
// length of the firmware's closed-form model (31) at the planned horizontal force (papers/000 Section V:
// "inverse kinematics is used to compute the desired cable unstrained lengths").
#pragma once

#include <string>

#include "robot/inverse_kinematics.h"
#include "robot/pose.h"
#include "robot/robot_model.h"
#include "robot/types.h"

namespace cdpr::coordinator {

// The cable model the length comes from (papers/000 Fig. 3 legend).
enum class LengthModel {
  kMassless,  // L0 = ||AB||
  kElastic,   // (32): ||AB|| / (1 + tau / EA0), tau from the planned tensions
  kOrder1,    // (31) to order 1 in R ("Simplified R1")
  kOrder2,    // order 2 ("Simplified R2")
  kOrder3,    // the full (31)
};

// "massless", "elastic", "1", "2", "3" (also "order-1" ...); false for anything else.
bool ParseLengthModel(const std::string& text, LengthModel* out);
const char* Name(LengthModel model);

struct CableSetpointPlan {
  double span_m = 0;               // xb
  double height_m = 0;             // zb
  double horizontal_force_n = 0;   // planned tbx
  double tension_b_n = 0;          // |tau_b| of the closed-form model at that tbx
  double unstrained_length_m = 0;  // L0 of `model`
  double nu = 0;                   // (21)
  double eta = 0;                  // (36)
};

struct PosePlan {
  robot::Pose pose;  // of the platform frame P
  int cable_count = 0;
  std::array<CableSetpointPlan, robot::kMaxCables> cable;
  double nu_max = 0;
  double eta_max = 0;
};

// With measured-tension feedback each winch evaluates (31) at the horizontal force it measures. For a
// redundant robot (CoGiRo: m = n + 2) that leaves the internal forces, the null space of W in (23),
// undetermined: any internal force is consistent with the lengths it produces, so they drift (in the
// simulation cable tensions walked to the slack bound within a second). The coordinator closes that loop:
// it adds to each length the null-space share of the tension error, e = tbx_measured - tbx_planned,
//   dL0 = -gain * (dL0/dtbx)_i * (N N^T e)_i,   N an orthonormal basis of ker W,
// so the winch's own correction (dL0/dtbx) e is cancelled by `gain` in the null space and kept in the range
// space (where it compensates an unmodelled load). false when the wrench matrix has no such null space.
bool NullSpaceLengthCorrection(const robot::RobotModel& robot, const PosePlan& plan, LengthModel model,
                               const double* measured_horizontal_force_n, double gain, double* length_delta_m);

// dL0/dtbx of `model` at the cable's planned tbx and span (m/N, negative: a tighter cable is shorter), in
// closed form (the massless and elastic models take (31) to order 3). false when it cannot be evaluated there.
bool UnstrainedLengthPerForce(const robot::RobotModel& robot, const CableSetpointPlan& cable, LengthModel model,
                              double* m_per_n);

class SetpointPlanner {
 public:
  SetpointPlanner(const robot::RobotModel& robot, const robot::MassProperties& body, LengthModel model)
      : robot_(robot), body_(body), model_(model) {}

  // `center_of_mass_m` is Pc in the world frame (orientation `rotation`). false with `error` naming the
  // cause (IK, infeasible tension distribution with its violated bounds, cable model status).
  // `acceleration_m_per_s2` (of Pc) adds the inertial force m a, applied at Pc, to the wrench the cables must
  // supply: the dynamic tensions of a platform that really accelerates. A turning platform (6 DOF) also needs
  // Euler's moment about Pc, I alpha + omega x (I omega), with I the inertia at Pc in the world frame and
  // omega, alpha the angular velocity and acceleration (world frame).
  bool Plan(const robot::Vector3& center_of_mass_m, const robot::Matrix3& rotation, PosePlan* out, std::string* error,
            const robot::Vector3& acceleration_m_per_s2 = robot::Vector3::Zero(),
            const robot::Vector3& angular_velocity_rad_per_s = robot::Vector3::Zero(),
            const robot::Vector3& angular_acceleration_rad_per_s2 = robot::Vector3::Zero()) const;

  const robot::RobotModel& robot() const { return robot_; }
  const robot::MassProperties& body() const { return body_; }

 private:
  robot::RobotModel robot_;
  robot::MassProperties body_;
  LengthModel model_;
};

}  // namespace cdpr::coordinator
