#include "coordinator/setpoint_stream.h"

#include <cmath>
#include <utility>

#include "coordinator/smooth_step.h"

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

const SetpointPlanner& SetpointStream::PlannerAt(double t_s) { return PlannerIn(planners_, robot_, t_s); }

const SetpointPlanner& SetpointStream::PlannerIn(PlannerCache& cache, const robot::RobotModel& model, double t_s) {
  return PlannerFor(cache, model, masses_.At(t_s));
}

const SetpointPlanner& SetpointStream::PlannerFor(PlannerCache& cache, const robot::RobotModel& model, double mass) {
  std::unique_ptr<SetpointPlanner>& p = cache[mass];
  if (!p) {
    robot::MassProperties body = model.platform;
    body.mass_kg = mass;
    p = std::make_unique<SetpointPlanner>(model, body, config_.model);
  }
  return *p;
}

// A sample when every winch has fed back since the last one, operational.
void SetpointStream::SampleCalibration(double t_s, int winch_count) {
  double tension[kMaxWinches], slope[kMaxWinches], length[kMaxWinches];
  bool fresh = true;
  for (int i = 0; i < winch_count; ++i) {
    const WinchView& v = node_->winch(i + 1);
    // A distrusted gauge (coordinator_node.h's fallback) gives no sample.
    fresh = fresh && v.feedback_count != calibration_seen_[static_cast<std::size_t>(i)] &&
            v.feedback.state == protocol::WinchState::kOperational && !node_->gauge_distrusted(i + 1);
    tension[i] = static_cast<double>(v.feedback.tension_n);
    slope[i] = static_cast<double>(v.feedback.slope_rad);
    length[i] = static_cast<double>(v.feedback.unstrained_length_m);
  }
  if (fresh) {
    for (int i = 0; i < winch_count; ++i) {
      calibration_seen_[static_cast<std::size_t>(i)] = node_->winch(i + 1).feedback_count;
    }
  }
  calibration_->Step(t_s, fresh ? tension : nullptr, slope, length, held_pose_);
}

bool SetpointStream::PlanPose(const SetpointPlanner& planner, const TrajectorySample& target, PosePlan* plan) {
  const bool inertia = config_.plan_inertial_force;
  return planner.Plan(target.position_m, target.rotation, plan, &plan_error_,
                      inertia ? target.acceleration_m_per_s2 : Vector3::Zero(),
                      inertia ? target.angular_velocity_rad_per_s : Vector3::Zero(),
                      inertia ? target.angular_acceleration_rad_per_s2 : Vector3::Zero());
}

bool SetpointStream::Plan(double t_s, int winch_count, const TrajectorySample& target, PosePlan* plan,
                          const robot::RobotModel** model) {
  double corrected_share = 0.0;
  *model = &robot_;
  if (calibration_ != nullptr) {
    corrected_share = calibration_->CorrectedShare(t_s);
    if (corrected_share > 0) *model = &calibration_->corrected_model();
  }
  if (corrected_share < 1 && !PlanPose(PlannerAt(t_s), target, plan)) return false;
  if (corrected_share == 0) return true;
  PosePlan corrected;
  if (!PlanPose(PlannerIn(corrected_planners_, **model, t_s), target, &corrected)) return false;
  // A step of several mm in every L0 target would jolt the platform: fade from the old lengths.
  for (int i = 0; corrected_share < 1 && i < winch_count; ++i) {
    double& l0 = corrected.cable[static_cast<std::size_t>(i)].unstrained_length_m;
    const double old_l0 = plan->cable[static_cast<std::size_t>(i)].unstrained_length_m;
    l0 = old_l0 + corrected_share * (l0 - old_l0);
  }
  *plan = corrected;
  return true;
}

bool SetpointStream::FadeToFallbackMass(double t_s, const TrajectorySample& target, const robot::RobotModel& model,
                                        int winch_count, PosePlan* plan) {
  if (fallback_mass_from_s_ < 0) return true;
  const double share = SmoothStep((t_s - fallback_mass_from_s_) / config_.fallback_mass_fade_s);
  if (share <= 0) return true;
  PosePlan weighed;
  if (!PlanPose(PlannerFor(fallback_mass_planners_, model, fallback_mass_kg_), target, &weighed)) return false;
  // L0 and tbx both: the winches on the gauge correct to the new tbx, the fallen-back one follows the L0.
  for (int i = 0; i < winch_count; ++i) {
    CableSetpointPlan& c = plan->cable[static_cast<std::size_t>(i)];
    const CableSetpointPlan& w = weighed.cable[static_cast<std::size_t>(i)];
    c.unstrained_length_m += share * (w.unstrained_length_m - c.unstrained_length_m);
    c.horizontal_force_n += share * (w.horizontal_force_n - c.horizontal_force_n);
  }
  return true;
}

bool SetpointStream::Setpoints(double t_s, int winch_count, float* unstrained_length_m, float* horizontal_tension_n) {
  if (calibration_ != nullptr && node_ != nullptr && node_->streaming()) SampleCalibration(t_s, winch_count);
  PosePlan plan;
  const robot::RobotModel* model = &robot_;
  const TrajectorySample target = trajectory_.Sample(t_s);
  if (!Plan(t_s, winch_count, target, &plan, &model) || !FadeToFallbackMass(t_s, target, *model, winch_count, &plan)) {
    return false;
  }
  double correction[kMaxWinches] = {};
  if (config_.regulate_internal_forces && node_ != nullptr && node_->streaming()) {
    // Backward Euler on each error, started at the first error seen (no step into the correction).
    const double dt_s = filtered_at_s_ < 0 ? 0.0 : t_s - filtered_at_s_;
    const double omega_dt = 2 * M_PI * config_.internal_force_filter_hz * std::fmax(dt_s, 0.0);
    const double alpha = filtered_at_s_ < 0 ? 1.0 : omega_dt / (1 + omega_dt);
    filtered_at_s_ = std::fmax(filtered_at_s_, t_s);
    double measured[kMaxWinches];
    for (int i = 0; i < winch_count; ++i) {
      const protocol::WinchFeedback& f = node_->winch(i + 1).feedback;
      const double planned = plan.cable[static_cast<std::size_t>(i)].horizontal_force_n;
      // A distrusted gauge's cable is taken at its plan: its filtered error fades out at the filter's rate.
      const double error =
          node_->gauge_distrusted(i + 1)
              ? 0.0
              : static_cast<double>(f.tension_n) * std::cos(static_cast<double>(f.slope_rad)) - planned;
      double& filtered = filtered_error_n_[static_cast<std::size_t>(i)];
      filtered += alpha * (error - filtered);
      measured[i] = planned + filtered;
    }
    if (!NullSpaceLengthCorrection(*model, plan, config_.model, measured, config_.internal_force_gain, correction)) {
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

GaugeCheckResult SetpointStream::CheckGauges(double t_s, const WinchView* winches, int count, int distrusted_node) {
  if (residual_ == nullptr || count != robot_.cable_count) return {};
  // More than three 4 ms exchanges since the last check: the filter holds readings of another moment.
  if (residual_checked_at_s_ < 0 || t_s - residual_checked_at_s_ > 0.0125 || t_s < residual_checked_at_s_) {
    residual_->Reset();
  }
  residual_checked_at_s_ = t_s;
  const TrajectorySample target = trajectory_.Sample(t_s);
  const robot::MassProperties& body = PlannerAt(t_s).body();
  const robot::Pose pose = robot::PoseFromCenterOfMass(target.position_m, target.rotation, body.center_of_mass_m);
  GaugeReading readings[robot::kMaxCables];
  for (int i = 0; i < count; ++i) {
    const protocol::WinchFeedback& f = winches[i].feedback;
    readings[i] = {f.tension_n, f.slope_rad, f.unstrained_length_m};
  }
  // The platform moves as planned only where the plan says it does (a dynamic platform).
  PlannedMotion motion;
  if (config_.plan_inertial_force) {
    motion = {target.velocity_m_per_s, target.acceleration_m_per_s2, target.angular_velocity_rad_per_s,
              target.angular_acceleration_rad_per_s2};
  }
  GaugeResidualVerdict v;
  const bool updated = residual_->Update(robot_, pose, body, motion, readings, &v);
  if (distrusted_node >= 1 && distrusted_node <= count) {
    GaugeCheckResult lost;
    // The filter's first time constant holds too few readings to tell (as for naming a gauge).
    if (!updated || !residual_->settled()) return lost;
    const int k = distrusted_node - 1;
    lost.statics_tension_n = static_cast<float>(readings[k].tension_n - v.error_by_cable_n[k]);
    lost.statics_tension_bound_n = static_cast<float>(v.limit_by_cable_n[k] - residual_->margin_n());
    TakeFallbackMass(t_s, v, k, body.mass_kg);
    return lost;
  }
  if (!updated || !v.inconsistent) return {};
  if (v.suspect_cable < 0) return {GaugeCheckResult::kNoSingleGauge, static_cast<float>(v.unexplained_n)};
  return {v.suspect_cable + 1, static_cast<float>(v.error_n)};
}

// Once: a mass the statics over-determine and tell from the plan's (off it by more than the gauges' tolerated
// errors can make), with time left to fade to it and settle before the trajectory ends.
void SetpointStream::TakeFallbackMass(double t_s, const GaugeResidualVerdict& v, int cable, double planned_kg) {
  if (fallback_mass_from_s_ >= 0 || !(config_.fallback_mass_fade_s > 0)) return;
  const double mass_kg = v.carried_mass_by_cable_kg[cable];
  const bool told_apart =
      v.redundancy_by_cable[cable] > 0 && std::fabs(mass_kg - planned_kg) > v.carried_mass_bound_by_cable_kg[cable];
  const bool time_to_settle =
      t_s + config_.fallback_mass_fade_s + config_.fallback_mass_settle_s <= trajectory_.duration_s();
  if (!told_apart || !time_to_settle || !std::isfinite(mass_kg) || !(mass_kg > 0)) return;
  fallback_mass_kg_ = mass_kg;
  fallback_mass_from_s_ = t_s;
}

GaugeCheck SetpointStream::AsGaugeCheck() {
  return [this](double t_s, const WinchView* winches, int count, int distrusted_node) {
    return CheckGauges(t_s, winches, count, distrusted_node);
  };
}

SetpointSource SetpointStream::AsSource() {
  return [this](double t_s, int winch_count, float* unstrained_length_m, float* horizontal_tension_n) {
    return Setpoints(t_s, winch_count, unstrained_length_m, horizontal_tension_n);
  };
}

}  // namespace cdpr::coordinator
