// The self-calibration run's path: the holds as pose rows for the trajectory's splines.
#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/self_calibration_run.h"

namespace cdpr::sim {
namespace {

// Rows this far apart: the clamped splines through them follow the quintic within ~1 um (their error is
// h^4 |x''''| / 384 with |x''''| ~ 5.6 m/s^4 for a 2 m move in 4 s), and a hold's rows keep the spline flat
// but for a ripple from the move that decays by ~0.27 per row, so it is gone after the settling part.
constexpr double kRowSpacingS = 0.1;

// The quintic from rest to rest: zero velocity and acceleration at both ends; its peak speed is 1.875 times
// the mean, its peak acceleration 5.77 distance / duration^2.
double Quintic(double u) { return u * u * u * (10 + u * (-15 + 6 * u)); }
constexpr double kQuinticPeakAcceleration = 5.7735;
// The share of the profile's acceleration limit a move plans for: the splines through its rows overshoot
// the quintic's peak by ~1 % (the whole-trajectory check measures them).
constexpr double kProfileShare = 0.9;

void AppendRows(std::vector<coordinator::PoseSample>* rows, const robot::Pose& from, const robot::Pose& to,
                double duration_s, bool hold) {
  const robot::Vector3 a0 = robot::XyzEulerFromRotation(from.rotation), a1 = robot::XyzEulerFromRotation(to.rotation);
  // No time: only the first row of a path (the place it starts from).
  const int n = duration_s > 0 ? std::max(2, static_cast<int>(std::ceil(duration_s / kRowSpacingS))) : 0;
  if (n == 0 && !rows->empty()) return;
  const double t0 = rows->empty() ? 0.0 : rows->back().time_s;
  for (int k = rows->empty() ? 0 : 1; k <= n; ++k) {
    const double s = hold ? 1.0 : Quintic(static_cast<double>(k) / n);
    coordinator::PoseSample r;
    r.time_s = n > 0 ? t0 + duration_s * k / n : t0;
    r.position_m = from.position_m + s * (to.position_m - from.position_m);
    r.xyz_euler_rad = a0 + s * (a1 - a0);
    r.line = static_cast<int>(rows->size()) + 1;
    rows->push_back(r);
  }
}

}  // namespace

std::vector<robot::Pose> NearestNeighbourTour(const std::vector<robot::Pose>& poses) {
  std::vector<robot::Pose> tour;
  std::vector<bool> taken(poses.size(), false);
  for (std::size_t n = 0; n < poses.size(); ++n) {
    std::size_t next = 0;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < poses.size(); ++k) {
      if (taken[k]) continue;
      const double d = tour.empty() ? static_cast<double>(k) : (poses[k].position_m - tour.back().position_m).norm();
      if (d < best) {
        best = d;
        next = k;
      }
    }
    taken[next] = true;
    tour.push_back(poses[next]);
  }
  return tour;
}

std::vector<coordinator::PoseSample> PathThrough(const robot::Pose& start, double start_hold_s,
                                                 std::vector<CalibrationHold>* holds, const SelfCalibrationConfig& c,
                                                 const coordinator::ProfileLimits& limits) {
  std::vector<coordinator::PoseSample> rows;
  AppendRows(&rows, start, start, start_hold_s, true);
  robot::Pose at = start;
  for (CalibrationHold& h : *holds) {
    const double d = (h.commanded.position_m - at.position_m).norm();
    const double move_s =
        std::max({1.0, d / c.speed_m_per_s,
                  std::sqrt(kQuinticPeakAcceleration * d / (kProfileShare * limits.acceleration_max_m_per_s2))});
    AppendRows(&rows, at, h.commanded, move_s, false);
    // The trajectory plays the rows from their first time on: its time is the rows' time minus the first's.
    const double arrived_s = rows.back().time_s - rows.front().time_s;
    AppendRows(&rows, h.commanded, h.commanded, c.hold_s, true);
    h.average_from_s = arrived_s + c.settle_s;
    h.average_to_s = arrived_s + c.hold_s;
    at = h.commanded;
  }
  return rows;
}

}  // namespace cdpr::sim
