// Desired motion of the platform's centre of mass Pc (papers/000 Section VI-A: constant orientation, X-Y-Z
// Euler angles (0 0 0)): straight segments between waypoints, each timed with a smoothed trapezoidal velocity
// profile (papers/000 ref. [22], Khalil & Dombre), optionally with a dwell at each waypoint; or a list of
// static poses held one after the other; or a user's time-stamped poses (pose_csv.h), position and
// orientation, joined by clamped cubic splines.
//
// Smoothing: the trapezoid's position is averaged over a sliding window of length tau,
//   s(t) = (1 / tau) * integral_{t - tau}^{t} s_trap(u) du,
// which turns each acceleration step into a linear ramp of duration tau (bounded jerk a_max / tau) and makes
// the acceleration continuous. It lengthens a move by tau and keeps v <= v_max, |a| <= a_max.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "coordinator/cubic_spline.h"
#include "coordinator/pose_csv.h"
#include "robot/types.h"

namespace cdpr::coordinator {

using robot::Matrix3;
using robot::Vector3;

struct ProfileLimits {
  double velocity_max_m_per_s = 0.5;
  double acceleration_max_m_per_s2 = 0.5;
  double smoothing_s = 0.2;  // tau; 0 gives the plain trapezoid
};

// One-dimensional move of length `distance_m` >= 0 from rest to rest.
class SmoothedTrapezoid {
 public:
  SmoothedTrapezoid() = default;
  SmoothedTrapezoid(double distance_m, const ProfileLimits& limits);

  double duration_s() const { return trapezoid_duration_s_ + smoothing_s_; }
  double distance_m() const { return distance_m_; }
  // Position, velocity and acceleration along the move at time t (clamped to [0, duration]).
  double Position(double t_s) const;
  double Velocity(double t_s) const;
  double Acceleration(double t_s) const;

 private:
  double TrapezoidPosition(double t) const;
  double TrapezoidVelocity(double t) const;
  double TrapezoidIntegral(double t) const;  // integral_0^t of TrapezoidPosition

  double distance_m_ = 0;
  double acceleration_ = 0;   // a_max (or less, never more)
  double peak_velocity_ = 0;  // v reached in the cruise phase
  double ramp_s_ = 0;         // t_a
  double cruise_s_ = 0;       // t_c
  double trapezoid_duration_s_ = 0;
  double smoothing_s_ = 0;
};

struct TrajectorySample {
  Vector3 position_m = Vector3::Zero();  // Pc in the world frame
  Vector3 velocity_m_per_s = Vector3::Zero();
  Vector3 acceleration_m_per_s2 = Vector3::Zero();
  Matrix3 rotation = Matrix3::Identity();                     // platform -> world (constant for waypoints)
  Vector3 angular_velocity_rad_per_s = Vector3::Zero();       // omega, world frame: dR/dt = [omega]x R
  Vector3 angular_acceleration_rad_per_s2 = Vector3::Zero();  // d omega / dt
  Vector3 xyz_euler_rad = Vector3::Zero();                    // the same as X-Y-Z Euler angles (robot/pose.h)
  int segment = 0;  // index of the move (or static pose, or pose row interval) this sample belongs to
};

// Waypoints joined by straight moves. With `static_poses`, each waypoint is reached the same way and then held
// for `dwell_s` (the Table I measurement poses); otherwise dwell_s is held at each intermediate waypoint.
class Trajectory {
 public:
  // false (with `error` naming the bad value) for fewer than one waypoint, non-finite points or limits <= 0.
  bool Build(const std::vector<Vector3>& waypoints_m, const ProfileLimits& limits, double dwell_s, double start_hold_s,
             double end_hold_s, std::string* error);

  // The user's poses of P (pose_csv.h), played from start_hold_s on: one clamped cubic spline per
  // coordinate (x, y, z, roll, pitch, yaw) with zero slope at the first and last row, so the platform starts
  // and ends at rest with continuous velocity and acceleration. Samples give Pc = P + R c, with
  // `center_of_mass_platform_m` = c, and its velocity and acceleration. false with `error` on non-finite
  // values, fewer than 2 poses, time not increasing or negative holds.
  bool BuildFromPoses(const std::vector<PoseSample>& poses, const Vector3& center_of_mass_platform_m,
                      double start_hold_s, double end_hold_s, std::string* error);

  double duration_s() const { return duration_s_; }
  TrajectorySample Sample(double t_s) const;
  // The waypoints of Pc (for poses: Pc at each row).
  const std::vector<Vector3>& waypoints() const { return waypoints_; }
  bool has_orientation() const { return !poses_.empty(); }
  // The file line of the pose row that starts segment `segment` of a pose trajectory (0 otherwise).
  int PoseLine(int segment) const;

 private:
  struct Move {
    double start_s;
    Vector3 from_m;
    Vector3 direction;  // unit, zero for a null move
    SmoothedTrapezoid profile;
  };
  // Pc of the pose trajectory at time u after its first row (u outside the rows: the end pose).
  Vector3 PoseCenterOfMass(double u, Matrix3* rotation, Vector3* euler) const;
  // omega at u from [omega]x = dR/dt R^T, by a central difference of R.
  Vector3 PoseAngularVelocity(double u) const;

  std::vector<Vector3> waypoints_;
  std::vector<Move> moves_;
  std::vector<PoseSample> poses_;
  std::array<ClampedCubicSpline, 6> pose_splines_;  // x, y, z, roll, pitch, yaw of P against time
  Vector3 center_of_mass_platform_m_ = Vector3::Zero();
  double start_hold_s_ = 0;
  double duration_s_ = 0;
};

}  // namespace cdpr::coordinator
