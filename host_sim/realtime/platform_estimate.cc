#include "realtime/platform_estimate.h"

namespace cdpr::realtime {

bool PlatformEstimate::Update(const double* lengths_m, double mass_kg, std::string* error) {
  robot::CableVector lengths(robot_.cable_count);
  for (int i = 0; i < robot_.cable_count; ++i) lengths(i) = lengths_m[i];
  robot::MassProperties body = robot_.platform;
  body.mass_kg = mass_kg;
  statics::Equilibrium next;
  std::string message;
  const statics::Status s =
      statics::SolveForwardStatics(robot_, lengths, body, pose_, warm_ ? &equilibrium_ : nullptr, &next, &message);
  if (s != statics::Status::kOk) {
    if (error != nullptr) *error = std::string("forward statics: ") + statics::Name(s) + ": " + message;
    return false;
  }
  equilibrium_ = next;
  pose_ = next.pose;
  warm_ = true;
  return true;
}

robot::Vector3 PlatformEstimate::center_of_mass_m() const {
  return pose_.position_m + pose_.rotation * robot_.platform.center_of_mass_m;
}

}  // namespace cdpr::realtime
