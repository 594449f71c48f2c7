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
// Points checked along a move (the quintic's path is the straight line and the angles' interpolation).
constexpr int kMoveChecks = 10;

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

bool Holdable(const robot::Pose& from, const robot::Pose& to, const coordinator::SetpointPlanner& planner) {
  const robot::Vector3 a0 = robot::XyzEulerFromRotation(from.rotation), a1 = robot::XyzEulerFromRotation(to.rotation);
  const robot::Vector3& c = planner.body().center_of_mass_m;
  for (int k = 1; k < kMoveChecks; ++k) {
    const double s = static_cast<double>(k) / kMoveChecks;
    const robot::Matrix3 r = robot::RotationFromXyzEuler(a0 + s * (a1 - a0));
    const robot::Vector3 p = from.position_m + s * (to.position_m - from.position_m);
    coordinator::PosePlan plan;
    if (!planner.Plan(p + r * c, r, &plan, nullptr)) return false;
  }
  return true;
}

void AppendMove(std::vector<coordinator::PoseSample>* rows, const robot::Pose& from, const robot::Pose& to,
                const SelfCalibrationConfig& c, const coordinator::ProfileLimits& limits) {
  const double d = (to.position_m - from.position_m).norm();
  const double move_s =
      std::max({1.0, d / c.speed_m_per_s,
                std::sqrt(kQuinticPeakAcceleration * d / (kProfileShare * limits.acceleration_max_m_per_s2))});
  AppendRows(rows, from, to, move_s, false);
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
                                                 const coordinator::ProfileLimits& limits,
                                                 const coordinator::SetpointPlanner& planner, const robot::Pose& via) {
  std::vector<coordinator::PoseSample> rows;
  AppendRows(&rows, start, start, start_hold_s, true);
  robot::Pose at = start;
  for (CalibrationHold& h : *holds) {
    // Two poses at the workspace's edge may have an infeasible one between them: then by way of `via`.
    if (!Holdable(at, h.commanded, planner) && Holdable(at, via, planner) && Holdable(via, h.commanded, planner)) {
      AppendMove(&rows, at, via, c, limits);
      at = via;
    }
    AppendMove(&rows, at, h.commanded, c, limits);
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
