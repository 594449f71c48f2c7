#include "coordinator/setpoint_stream.h"

#include <cmath>
#include <utility>

namespace cdpr::coordinator {

using robot::Vector3;

double MassSchedule::At(double t_s) const {
  if (sweep_kg.empty()) return base_kg;
  const double k = std::floor((t_s - start_s) / step_s);
  const int i = static_cast<int>(std::fmax(0.0, std::fmin(k, static_cast<double>(sweep_kg.size() - 1))));
  return sweep_kg[static_cast<std::size_t>(i)];
}

SetpointStream::SetpointStream(const robot::RobotModel& robot, const Trajectory& trajectory, MassSchedule masses,
                               const SetpointStreamConfig& config)
    : robot_(robot), trajectory_(trajectory), masses_(std::move(masses)), config_(config) {}

const SetpointPlanner& SetpointStream::PlannerAt(double t_s) {
  const double mass = masses_.At(t_s);
  std::unique_ptr<SetpointPlanner>& p = planners_[mass];
  if (!p) {
    robot::MassProperties body = robot_.platform;
    body.mass_kg = mass;
    p = std::make_unique<SetpointPlanner>(robot_, body, config_.model);
  }
  return *p;
}

bool SetpointStream::Setpoints(double t_s, int winch_count, float* unstrained_length_m,
                               float* horizontal_tension_n) {
  PosePlan plan;
  const TrajectorySample target = trajectory_.Sample(t_s);
  const bool inertia = config_.plan_inertial_force;
  const Vector3 acceleration = inertia ? target.acceleration_m_per_s2 : Vector3::Zero();
  const Vector3 angular_velocity = inertia ? target.angular_velocity_rad_per_s : Vector3::Zero();
  const Vector3 angular_acceleration = inertia ? target.angular_acceleration_rad_per_s2 : Vector3::Zero();
  if (!PlannerAt(t_s).Plan(target.position_m, target.rotation, &plan, &plan_error_, acceleration, angular_velocity,
                           angular_acceleration)) {
    return false;
  }
  double correction[kMaxWinches] = {};
  if (config_.regulate_internal_forces && node_ != nullptr && node_->streaming()) {
    double measured[kMaxWinches];
    for (int i = 0; i < winch_count; ++i) {
      const protocol::WinchFeedback& f = node_->winch(i + 1).feedback;
      measured[i] = static_cast<double>(f.tension_n) * std::cos(static_cast<double>(f.slope_rad));
    }
    if (!NullSpaceLengthCorrection(robot_, plan, config_.model, measured, config_.internal_force_gain,
                                   correction)) {
      for (double& c : correction) c = 0;
    }
  }
  for (int i = 0; i < winch_count; ++i) {
    const CableSetpointPlan& cable = plan.cable[static_cast<std::size_t>(i)];
    unstrained_length_m[i] = static_cast<float>(cable.unstrained_length_m + correction[i]);
    horizontal_tension_n[i] = static_cast<float>(cable.horizontal_force_n);
  }
  nu_max_ = std::fmax(nu_max_, plan.nu_max);
  eta_max_ = std::fmax(eta_max_, plan.eta_max);
  return true;
}

SetpointSource SetpointStream::AsSource() {
  return [this](double t_s, int winch_count, float* unstrained_length_m, float* horizontal_tension_n) {
    return Setpoints(t_s, winch_count, unstrained_length_m, horizontal_tension_n);
  };
}

}  // namespace cdpr::coordinator
