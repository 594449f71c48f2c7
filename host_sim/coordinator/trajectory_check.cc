#include "coordinator/trajectory_check.h"

#include <cmath>
#include <cstdio>

namespace cdpr::coordinator {
namespace {

std::string Format(const char* format, double value) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, value);
  return buf;
}

}  // namespace

std::vector<TrajectoryProblem> CheckTrajectory(const Trajectory& trajectory, const SetpointPlanner& planner,
                                               const ProfileLimits& limits, double step_s, bool plan_inertia) {
  std::vector<TrajectoryProblem> problems;
  const double duration = trajectory.duration_s();
  const auto count = static_cast<long>(std::ceil(duration / step_s));
  for (long k = 0; k <= count; ++k) {
    const double t = std::fmin(static_cast<double>(k) * step_s, duration);
    const TrajectorySample s = trajectory.Sample(t);
    TrajectoryProblem p;
    p.time_s = t;
    p.line = trajectory.PoseLine(s.segment);
    const double speed = s.velocity_m_per_s.norm();
    const double acceleration = s.acceleration_m_per_s2.norm();
    if (speed > limits.velocity_max_m_per_s) {
      p.what = "speed of Pc " + Format("%.4g", speed) + " m/s > velocity_max_m_per_s " +
               Format("%.4g", limits.velocity_max_m_per_s);
    } else if (acceleration > limits.acceleration_max_m_per_s2) {
      p.what = "acceleration of Pc " + Format("%.4g", acceleration) + " m/s^2 > acceleration_max_m_per_s2 " +
               Format("%.4g", limits.acceleration_max_m_per_s2);
    } else {
      PosePlan plan;
      std::string error;
      const Vector3 zero = Vector3::Zero();
      if (!planner.Plan(s.position_m, s.rotation, &plan, &error, plan_inertia ? s.acceleration_m_per_s2 : zero,
                        plan_inertia ? s.angular_velocity_rad_per_s : zero,
                        plan_inertia ? s.angular_acceleration_rad_per_s2 : zero)) {
        p.what = error;
      }
    }
    if (!p.what.empty()) problems.push_back(p);
  }
  return problems;
}

std::string DescribeProblems(const std::vector<TrajectoryProblem>& problems, std::size_t max_listed) {
  std::string text = std::to_string(problems.size()) + " infeasible sample" + (problems.size() == 1 ? "" : "s");
  for (std::size_t i = 0; i < problems.size() && i < max_listed; ++i) {
    const TrajectoryProblem& p = problems[i];
    text += std::string(i == 0 ? ": " : "; ") + (p.line > 0 ? "after line " + std::to_string(p.line) + " " : "") +
            "(t = " + Format("%.3f", p.time_s) + " s): " + p.what;
  }
  if (problems.size() > max_listed) text += "; ...";
  return text;
}

}  // namespace cdpr::coordinator
