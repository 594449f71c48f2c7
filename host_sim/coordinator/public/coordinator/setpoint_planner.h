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
const char* LengthModelName(LengthModel model);

struct CableSetpointPlan {
  double span_m = 0;                 // xb
  double height_m = 0;               // zb
  double horizontal_force_n = 0;     // planned tbx
  double tension_b_n = 0;            // |tau_b| of the closed-form model at that tbx
  double unstrained_length_m = 0;    // L0 of `model`
  double nu = 0;                     // (21)
  double eta = 0;                    // (36)
};

struct PosePlan {
  robot::Pose pose;  // of the platform frame P
  int cable_count = 0;
  std::array<CableSetpointPlan, robot::kMaxCables> cable;
  double nu_max = 0;
  double eta_max = 0;
};

class SetpointPlanner {
 public:
  SetpointPlanner(const robot::RobotModel& robot, const robot::MassProperties& body, LengthModel model)
      : robot_(robot), body_(body), model_(model) {}

  // `center_of_mass_m` is Pc in the world frame (orientation `rotation`). false with `error` naming the
  // cause (IK, infeasible tension distribution with its violated bounds, cable model status).
  bool Plan(const robot::Vector3& center_of_mass_m, const robot::Matrix3& rotation, PosePlan* out,
            std::string* error) const;

  const robot::RobotModel& robot() const { return robot_; }
  const robot::MassProperties& body() const { return body_; }

 private:
  robot::RobotModel robot_;
  robot::MassProperties body_;
  LengthModel model_;
};

}  // namespace cdpr::coordinator
