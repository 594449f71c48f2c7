// Desired motion of the platform's centre of mass Pc (papers/000 Section VI-A: constant orientation, X-Y-Z
// Euler angles (0 0 0)): straight segments between waypoints, each timed with a smoothed trapezoidal velocity
// profile (papers/000 ref. [22], Khalil & Dombre), optionally with a dwell at each waypoint; or a list of
// static poses held one after the other.
//
// Smoothing: the trapezoid's position is averaged over a sliding window of length tau,
//   s(t) = (1 / tau) * integral_{t - tau}^{t} s_trap(u) du,
// which turns each acceleration step into a linear ramp of duration tau (bounded jerk a_max / tau) and makes
// the acceleration continuous. It lengthens a move by tau and keeps v <= v_max, |a| <= a_max.
#pragma once

#include <string>
#include <vector>

#include "robot/types.h"

namespace cdpr::coordinator {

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
  double acceleration_ = 0;      // a_max (or less, never more)
  double peak_velocity_ = 0;     // v reached in the cruise phase
  double ramp_s_ = 0;            // t_a
  double cruise_s_ = 0;          // t_c
  double trapezoid_duration_s_ = 0;
  double smoothing_s_ = 0;
};

struct TrajectorySample {
  Vector3 position_m = Vector3::Zero();  // Pc in the world frame
  Vector3 velocity_m_per_s = Vector3::Zero();
  Vector3 acceleration_m_per_s2 = Vector3::Zero();
  int segment = 0;  // index of the move (or static pose) this sample belongs to
};

// Waypoints joined by straight moves. With `static_poses`, each waypoint is reached the same way and then held
// for `dwell_s` (the Table I measurement poses); otherwise dwell_s is held at each intermediate waypoint.
class Trajectory {
 public:
  // false (with `error` naming the bad value) for fewer than one waypoint, non-finite points or limits <= 0.
  bool Build(const std::vector<Vector3>& waypoints_m, const ProfileLimits& limits, double dwell_s,
             double start_hold_s, double end_hold_s, std::string* error);

  double duration_s() const { return duration_s_; }
  TrajectorySample Sample(double t_s) const;
  const std::vector<Vector3>& waypoints() const { return waypoints_; }

 private:
  struct Move {
    double start_s;
    Vector3 from_m;
    Vector3 direction;  // unit, zero for a null move
    SmoothedTrapezoid profile;
  };
  std::vector<Vector3> waypoints_;
  std::vector<Move> moves_;
  double start_hold_s_ = 0;
  double duration_s_ = 0;
};

}  // namespace cdpr::coordinator
