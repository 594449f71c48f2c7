#include "coordinator/trajectory.h"

#include <algorithm>
#include <cmath>

#include "robot/pose.h"

namespace cdpr::coordinator {

SmoothedTrapezoid::SmoothedTrapezoid(double distance_m, const ProfileLimits& limits)
    : distance_m_(distance_m), smoothing_s_(limits.smoothing_s) {
  const double a = limits.acceleration_max_m_per_s2;
  const double v = limits.velocity_max_m_per_s;
  if (!(distance_m > 0)) return;
  acceleration_ = a;
  ramp_s_ = v / a;
  if (distance_m < v * ramp_s_) {  // no cruise phase: a triangle reaching sqrt(D a) < v
    ramp_s_ = std::sqrt(distance_m / a);
    cruise_s_ = 0;
  } else {
    cruise_s_ = distance_m / v - ramp_s_;
  }
  peak_velocity_ = a * ramp_s_;
  trapezoid_duration_s_ = 2 * ramp_s_ + cruise_s_;
}

double SmoothedTrapezoid::TrapezoidPosition(double t) const {
  const double a = acceleration_, ta = ramp_s_, t2 = ramp_s_ + cruise_s_, T = trapezoid_duration_s_;
  if (t <= 0) return 0;
  if (t < ta) return 0.5 * a * t * t;
  if (t < t2) return 0.5 * a * ta * ta + peak_velocity_ * (t - ta);
  if (t < T) return distance_m_ - 0.5 * a * (T - t) * (T - t);
  return distance_m_;
}

double SmoothedTrapezoid::TrapezoidVelocity(double t) const {
  const double a = acceleration_, ta = ramp_s_, t2 = ramp_s_ + cruise_s_, T = trapezoid_duration_s_;
  if (t <= 0 || t >= T) return 0;
  if (t < ta) return a * t;
  if (t < t2) return peak_velocity_;
  return a * (T - t);
}

double SmoothedTrapezoid::TrapezoidIntegral(double t) const {
  const double a = acceleration_, ta = ramp_s_, t2 = ramp_s_ + cruise_s_, T = trapezoid_duration_s_;
  if (t <= 0) return 0;
  const double p_ta = a * ta * ta * ta / 6;
  if (t < ta) return a * t * t * t / 6;
  auto cruise = [&](double u) {
    return p_ta + 0.5 * a * ta * ta * (u - ta) + 0.5 * peak_velocity_ * (u - ta) * (u - ta);
  };
  if (t < t2) return cruise(t);
  const double p_t2 = cruise(t2);
  auto decel = [&](double u) {
    return p_t2 + distance_m_ * (u - t2) + a / 6 * (std::pow(T - u, 3) - std::pow(T - t2, 3));
  };
  if (t < T) return decel(t);
  return decel(T) + distance_m_ * (t - T);
}

double SmoothedTrapezoid::Position(double t) const {
  if (!(distance_m_ > 0)) return 0;
  t = std::clamp(t, 0.0, duration_s());
  if (smoothing_s_ <= 0) return TrapezoidPosition(t);
  return (TrapezoidIntegral(t) - TrapezoidIntegral(t - smoothing_s_)) / smoothing_s_;
}

double SmoothedTrapezoid::Velocity(double t) const {
  if (!(distance_m_ > 0) || t <= 0 || t >= duration_s()) return 0;
  if (smoothing_s_ <= 0) return TrapezoidVelocity(t);
  return (TrapezoidPosition(t) - TrapezoidPosition(t - smoothing_s_)) / smoothing_s_;
}

double SmoothedTrapezoid::Acceleration(double t) const {
  if (!(distance_m_ > 0) || t <= 0 || t >= duration_s()) return 0;
  if (smoothing_s_ <= 0) {
    if (t < ramp_s_) return acceleration_;
    if (t < ramp_s_ + cruise_s_) return 0;
    return -acceleration_;
  }
  return (TrapezoidVelocity(t) - TrapezoidVelocity(t - smoothing_s_)) / smoothing_s_;
}

bool Trajectory::Build(const std::vector<Vector3>& waypoints_m, const ProfileLimits& limits, double dwell_s,
                       double start_hold_s, double end_hold_s, std::string* error) {
  auto fail = [&](const std::string& m) {
    if (error != nullptr) *error = m;
    return false;
  };
  if (waypoints_m.empty()) return fail("trajectory: no waypoints");
  for (std::size_t i = 0; i < waypoints_m.size(); ++i) {
    if (!waypoints_m[i].allFinite()) return fail("trajectory: waypoint " + std::to_string(i) + " is not finite");
  }
  if (!(limits.velocity_max_m_per_s > 0) || !std::isfinite(limits.velocity_max_m_per_s)) {
    return fail("trajectory: velocity_max_m_per_s = " + std::to_string(limits.velocity_max_m_per_s) + " must be > 0");
  }
  if (!(limits.acceleration_max_m_per_s2 > 0) || !std::isfinite(limits.acceleration_max_m_per_s2)) {
    return fail("trajectory: acceleration_max_m_per_s2 = " + std::to_string(limits.acceleration_max_m_per_s2) +
                " must be > 0");
  }
  if (!(limits.smoothing_s >= 0) || !std::isfinite(limits.smoothing_s)) {
    return fail("trajectory: smoothing_s = " + std::to_string(limits.smoothing_s) + " must be >= 0");
  }
  if (!(dwell_s >= 0) || !(start_hold_s >= 0) || !(end_hold_s >= 0)) {
    return fail("trajectory: dwell and hold times must be >= 0");
  }
  waypoints_ = waypoints_m;
  moves_.clear();
  start_hold_s_ = start_hold_s;
  double t = start_hold_s;
  for (std::size_t i = 1; i < waypoints_.size(); ++i) {
    const Vector3 delta = waypoints_[i] - waypoints_[i - 1];
    const double length = delta.norm();
    Move m{t, waypoints_[i - 1], length > 0 ? Vector3(delta / length) : Vector3::Zero(),
           SmoothedTrapezoid(length, limits)};
    moves_.push_back(m);
    t += m.profile.duration_s() + (i + 1 < waypoints_.size() ? dwell_s : 0.0);
  }
  duration_s_ = t + end_hold_s;
  return true;
}

bool Trajectory::BuildFromPoses(const std::vector<PoseSample>& poses, const Vector3& center_of_mass_platform_m,
                                double start_hold_s, double end_hold_s, std::string* error) {
  auto fail = [&](const std::string& m) {
    if (error != nullptr) *error = m;
    return false;
  };
  if (poses.size() < 2) return fail("trajectory: " + std::to_string(poses.size()) + " poses, at least 2 needed");
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const PoseSample& p = poses[i];
    if (!std::isfinite(p.time_s) || !p.position_m.allFinite() || !p.xyz_euler_rad.allFinite()) {
      return fail("trajectory: pose at line " + std::to_string(p.line) + " is not finite");
    }
    if (i > 0 && !(p.time_s > poses[i - 1].time_s)) {
      return fail("trajectory: time at line " + std::to_string(p.line) + " does not increase");
    }
  }
  if (!center_of_mass_platform_m.allFinite()) return fail("trajectory: centre of mass not finite");
  if (!(start_hold_s >= 0) || !(end_hold_s >= 0)) return fail("trajectory: hold times must be >= 0");
  poses_ = poses;
  center_of_mass_platform_m_ = center_of_mass_platform_m;
  moves_.clear();
  std::vector<double> times;
  for (const PoseSample& p : poses_) times.push_back(p.time_s - poses_.front().time_s);
  for (int k = 0; k < 6; ++k) {
    std::vector<double> values;
    for (const PoseSample& p : poses_) values.push_back(k < 3 ? p.position_m[k] : p.xyz_euler_rad[k - 3]);
    pose_splines_[static_cast<std::size_t>(k)].Build(times, values);
  }
  waypoints_.clear();
  for (const PoseSample& p : poses_) {
    waypoints_.push_back(p.position_m + robot::RotationFromXyzEuler(p.xyz_euler_rad) * center_of_mass_platform_m);
  }
  start_hold_s_ = start_hold_s;
  duration_s_ = start_hold_s + times.back() + end_hold_s;
  return true;
}

int Trajectory::PoseLine(int segment) const {
  if (poses_.empty() || segment < 0) return 0;
  return poses_[std::min(static_cast<std::size_t>(segment), poses_.size() - 1)].line;
}

Vector3 Trajectory::PoseCenterOfMass(double u, Matrix3* rotation, Vector3* euler) const {
  Vector3 position, angles;
  for (int k = 0; k < 3; ++k) {
    position[k] = pose_splines_[static_cast<std::size_t>(k)].Value(u);
    angles[k] = pose_splines_[static_cast<std::size_t>(k) + 3].Value(u);
  }
  const Matrix3 r = robot::RotationFromXyzEuler(angles);
  if (rotation != nullptr) *rotation = r;
  if (euler != nullptr) *euler = angles;
  return position + r * center_of_mass_platform_m_;
}

Vector3 Trajectory::PoseAngularVelocity(double u) const {
  constexpr double h = 1e-5;
  Matrix3 ahead, behind, now;
  PoseCenterOfMass(u + h, &ahead, nullptr);
  PoseCenterOfMass(u - h, &behind, nullptr);
  PoseCenterOfMass(u, &now, nullptr);
  const Matrix3 w = (ahead - behind) / (2 * h) * now.transpose();  // skew-symmetric to O(h^2)
  return Vector3(0.5 * (w(2, 1) - w(1, 2)), 0.5 * (w(0, 2) - w(2, 0)), 0.5 * (w(1, 0) - w(0, 1)));
}

TrajectorySample Trajectory::Sample(double t_s) const {
  TrajectorySample s;
  if (!poses_.empty()) {
    const double u = t_s - start_hold_s_;
    const double end = poses_.back().time_s - poses_.front().time_s;
    s.position_m = PoseCenterOfMass(u, &s.rotation, &s.xyz_euler_rad);
    // Velocity and acceleration of Pc = P + R c by central differences of the held motion (constant
    // before the first and after the last row). Truncation ~h^2 |d3Pc/du3| / 6, rounding ~1e-16 |Pc| / h
    // (velocity) and / h^2 (acceleration): h = 10 us and 100 us keep both near 1e-9.
    if (u > -1e-3 && u < end + 1e-3) {
      constexpr double hv = 1e-5, ha = 1e-4;
      s.velocity_m_per_s =
          (PoseCenterOfMass(u + hv, nullptr, nullptr) - PoseCenterOfMass(u - hv, nullptr, nullptr)) / (2 * hv);
      s.acceleration_m_per_s2 =
          (PoseCenterOfMass(u + ha, nullptr, nullptr) - 2 * s.position_m + PoseCenterOfMass(u - ha, nullptr, nullptr)) /
          (ha * ha);
      s.angular_velocity_rad_per_s = PoseAngularVelocity(u);
      s.angular_acceleration_rad_per_s2 = (PoseAngularVelocity(u + ha) - PoseAngularVelocity(u - ha)) / (2 * ha);
    }
    for (std::size_t i = 0; i + 1 < poses_.size(); ++i) {
      if (u >= poses_[i].time_s - poses_.front().time_s) s.segment = static_cast<int>(i);
    }
    return s;
  }
  s.position_m = waypoints_.empty() ? Vector3::Zero() : waypoints_.front();
  s.position_m = waypoints_.empty() ? Vector3::Zero() : waypoints_.front();
  for (std::size_t i = 0; i < moves_.size(); ++i) {
    const Move& m = moves_[i];
    if (t_s < m.start_s) break;
    const double u = t_s - m.start_s;
    s.segment = static_cast<int>(i);
    s.position_m = m.from_m + m.direction * m.profile.Position(u);
    s.velocity_m_per_s = m.direction * m.profile.Velocity(u);
    s.acceleration_m_per_s2 = m.direction * m.profile.Acceleration(u);
  }
  return s;
}

}  // namespace cdpr::coordinator
