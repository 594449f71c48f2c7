#include "coordinator/trajectory_check.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "robot/pose.h"

namespace cdpr::coordinator {
namespace {

std::string Format(const char* format, double value) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, value);
  return buf;
}

using Lengths = std::array<double, robot::kMaxCables>;

// The straight length |A_i - B_i| of every cable at trajectory time t.
Lengths CableLengths(const Trajectory& trajectory, const robot::RobotModel& robot,
                     const Vector3& center_of_mass_platform_m, double t) {
  const TrajectorySample s = trajectory.Sample(t);
  const robot::Pose pose = robot::PoseFromCenterOfMass(s.position_m, s.rotation, center_of_mass_platform_m);
  Lengths l{};
  for (int i = 0; i < robot.cable_count; ++i) {
    const Vector3 b = pose.position_m + pose.rotation * robot.attachment_point(i);
    l[static_cast<std::size_t>(i)] = (robot.exit_point(i) - b).norm();
  }
  return l;
}

// The first cable whose speed, else the first whose acceleration, is above the winch's limit, from the
// lengths at t - h, t, t + h: "" when none. Sets `p`'s cable, kind and excess.
std::string CableRateProblem(const robot::RobotModel& robot, const Lengths& before, const Lengths& at,
                             const Lengths& after, double h, const WinchLimits& winch, TrajectoryProblem* p) {
  for (int i = 0; i < robot.cable_count; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const double speed = std::fabs(after[k] - before[k]) / (2 * h);
    if (winch.speed_max_m_per_s > 0 && speed > winch.speed_max_m_per_s) {
      p->cable = i + 1;
      p->kind = "cable speed";
      p->excess = speed - winch.speed_max_m_per_s;
      return "cable " + std::to_string(i + 1) + " speed " + Format("%.3f", speed) + " m/s > winch limit " +
             Format("%.2f", winch.speed_max_m_per_s) + " m/s";
    }
  }
  for (int i = 0; i < robot.cable_count; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const double acceleration = std::fabs(after[k] - 2 * at[k] + before[k]) / (h * h);
    if (winch.acceleration_max_m_per_s2 > 0 && acceleration > winch.acceleration_max_m_per_s2) {
      p->cable = i + 1;
      p->kind = "cable acceleration";
      p->excess = acceleration - winch.acceleration_max_m_per_s2;
      return "cable " + std::to_string(i + 1) + " acceleration " + Format("%.3f", acceleration) +
             " m/s^2 > winch limit " + Format("%.2f", winch.acceleration_max_m_per_s2) + " m/s^2";
    }
  }
  return "";
}

const char kAxis[3] = {'x', 'y', 'z'};

// A point on a face is inside: a waypoint on the floor is reached with rounding errors of 1e-15 m.
constexpr double kFaceToleranceM = 1e-6;

// Where `point` (named `name`) leaves the box [lo, hi] in x, y and below the ceiling hi.z (and above lo.z
// when `floor`), and by how much (`excess_m`).
std::string OutsideBox(const std::string& name, const Vector3& point, const Vector3& lo, const Vector3& hi, bool floor,
                       double* excess_m) {
  for (int a = 0; a < 2; ++a) {
    if (point[a] < lo[a] - kFaceToleranceM || point[a] > hi[a] + kFaceToleranceM) {
      *excess_m = std::fmax(lo[a] - point[a], point[a] - hi[a]);
      return name + " " + kAxis[a] + " = " + Format("%.4f", point[a]) + " m is outside the frame (the exit points' " +
             kAxis[a] + " from " + Format("%.3f", lo[a]) + " to " + Format("%.3f", hi[a]) + " m)";
    }
  }
  if (point.z() > hi.z() + kFaceToleranceM) {
    *excess_m = point.z() - hi.z();
    return name + " z = " + Format("%.4f", point.z()) + " m is above the ceiling z = " + Format("%.3f", hi.z()) +
           " m (the highest exit point)";
  }
  if (floor && point.z() < lo.z() - kFaceToleranceM) {
    *excess_m = lo.z() - point.z();
    return name + " z = " + Format("%.4f", point.z()) +
           " m is below the floor z = 0 (the robot file puts its base frame on the ground)";
  }
  return "";
}

// "after line L (t = T s)", "t = T s (leg K: waypoint K-1 -> K)" or "(t = T s)".
std::string Where(const TrajectoryProblem& p) {
  const std::string t = "t = " + Format("%.3f", p.time_s) + " s";
  if (p.line > 0) return "after line " + std::to_string(p.line) + " (" + t + ")";
  if (p.leg > 0) {
    return t + " (leg " + std::to_string(p.leg) + ": waypoint " + std::to_string(p.leg - 1) + " -> " +
           std::to_string(p.leg) + ")";
  }
  return "(" + t + ")";
}

}  // namespace

std::string OutsideFrame(const robot::RobotModel& robot, const Vector3& center_of_mass_m, const Matrix3& rotation,
                         const Vector3& center_of_mass_platform_m, double* excess_m) {
  double unused = 0;
  if (excess_m == nullptr) excess_m = &unused;
  if (robot.cable_count <= 0) return "";
  Vector3 lo = robot.exit_point(0), hi = robot.exit_point(0);
  for (int i = 1; i < robot.cable_count; ++i) {
    lo = lo.cwiseMin(robot.exit_point(i));
    hi = hi.cwiseMax(robot.exit_point(i));
  }
  lo.z() = 0;  // the floor, where there is one
  std::string outside = OutsideBox("Pc", center_of_mass_m, lo, hi, robot.base_frame_on_ground, excess_m);
  if (!outside.empty() || robot.point_mass) return outside;
  const robot::Pose pose = robot::PoseFromCenterOfMass(center_of_mass_m, rotation, center_of_mass_platform_m);
  for (int i = 0; i < robot.cable_count && outside.empty(); ++i) {
    outside = OutsideBox("attachment point B" + std::to_string(i + 1),
                         pose.position_m + pose.rotation * robot.attachment_point(i), lo, hi, false, excess_m);
  }
  return outside;
}

std::vector<TrajectoryProblem> CheckTrajectory(const Trajectory& trajectory, const SetpointPlanner& planner,
                                               const ProfileLimits& limits, double step_s, bool plan_inertia,
                                               const WinchLimits& winch) {
  std::vector<TrajectoryProblem> problems;
  const robot::RobotModel& robot = planner.robot();
  const Vector3& c = planner.body().center_of_mass_m;
  const double duration = trajectory.duration_s();
  const auto count = static_cast<long>(std::ceil(duration / step_s));
  // (The profile's own v_max and a_max are met to rounding: 1e-9 of them is let through.)
  // The lengths at t - h, t and t + h, h = step_s, rolled on from one sample to the next.
  Lengths before = CableLengths(trajectory, robot, c, -step_s);
  Lengths at = CableLengths(trajectory, robot, c, 0);
  for (long k = 0; k <= count; ++k) {
    const double t = std::fmin(static_cast<double>(k) * step_s, duration);
    const Lengths after = CableLengths(trajectory, robot, c, static_cast<double>(k + 1) * step_s);
    const TrajectorySample s = trajectory.Sample(t);
    TrajectoryProblem p;
    p.time_s = t;
    p.line = trajectory.PoseLine(s.segment);
    p.leg = trajectory.has_orientation() || trajectory.waypoints().size() < 2 ? 0 : s.segment + 1;
    const double speed = s.velocity_m_per_s.norm();
    const double acceleration = s.acceleration_m_per_s2.norm();
    p.what = OutsideFrame(robot, s.position_m, s.rotation, c, &p.excess);
    if (!p.what.empty()) p.kind = "frame";
    if (p.what.empty()) p.what = CableRateProblem(robot, before, at, after, step_s, winch, &p);
    if (p.what.empty() && speed > limits.velocity_max_m_per_s * (1 + 1e-9)) {
      p.kind = "Pc speed";
      p.excess = speed - limits.velocity_max_m_per_s;
      p.what = "speed of Pc " + Format("%.4g", speed) + " m/s > velocity_max_m_per_s " +
               Format("%.4g", limits.velocity_max_m_per_s);
    }
    if (p.what.empty() && acceleration > limits.acceleration_max_m_per_s2 * (1 + 1e-9)) {
      p.kind = "Pc acceleration";
      p.excess = acceleration - limits.acceleration_max_m_per_s2;
      p.what = "acceleration of Pc " + Format("%.4g", acceleration) + " m/s^2 > acceleration_max_m_per_s2 " +
               Format("%.4g", limits.acceleration_max_m_per_s2);
    }
    if (p.what.empty()) {
      PosePlan plan;
      std::string error;
      const Vector3 zero = Vector3::Zero();
      if (!planner.Plan(s.position_m, s.rotation, &plan, &error, plan_inertia ? s.acceleration_m_per_s2 : zero,
                        plan_inertia ? s.angular_velocity_rad_per_s : zero,
                        plan_inertia ? s.angular_acceleration_rad_per_s2 : zero)) {
        p.kind = "plan";
        p.what = error;
      }
    }
    if (!p.what.empty()) problems.push_back(p);
    before = at;
    at = after;
  }
  return problems;
}

std::string DescribeProblems(const std::vector<TrajectoryProblem>& problems, std::size_t max_listed) {
  std::string text = std::to_string(problems.size()) + " infeasible sample" + (problems.size() == 1 ? "" : "s");
  std::vector<std::string> listed_kinds;
  for (const TrajectoryProblem& p : problems) {
    if (std::find(listed_kinds.begin(), listed_kinds.end(), p.kind) != listed_kinds.end()) continue;
    if (listed_kinds.size() == max_listed) {
      text += "; ...";
      break;
    }
    const TrajectoryProblem* worst = &p;
    for (const TrajectoryProblem& q : problems) {
      if (q.kind == p.kind && q.excess > worst->excess) worst = &q;
    }
    text += std::string(listed_kinds.empty() ? ": " : "; ") + Where(p) + ": " + p.what;
    if (worst != &p) text += " (worst " + Where(*worst) + ": " + worst->what + ")";
    listed_kinds.push_back(p.kind);
  }
  return text;
}

}  // namespace cdpr::coordinator
