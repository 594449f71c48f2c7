// Where the coordinator believes the platform is: forward statics (host_sim/statics) on the unstrained lengths
// the winches feed back, with the mass it plans for. What a coordinator without an external measurement of the
// platform can know; the lockstep simulation compares with the plant's truth instead.
#pragma once

#include <string>

#include "robot/robot_model.h"
#include "statics/forward_statics.h"

namespace cdpr::realtime {

class PlatformEstimate {
 public:
  PlatformEstimate(const robot::RobotModel& robot, const robot::Pose& start) : robot_(robot), pose_(start) {}

  // The centre of mass for `lengths_m` (robot cable count of them) carrying `mass_kg`; false with `error`
  // when the statics have no solution there (the previous estimate is kept).
  bool Update(const double* lengths_m, double mass_kg, std::string* error);
  robot::Vector3 center_of_mass_m() const;

 private:
  const robot::RobotModel& robot_;
  robot::Pose pose_;
  statics::Equilibrium equilibrium_;
  bool warm_ = false;
};

}  // namespace cdpr::realtime
