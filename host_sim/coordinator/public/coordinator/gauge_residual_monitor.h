// The tension gauges checked against each other through the platform's statics. With m cables on n DOF
// (8 on 6 for CoGiRo) the fed-back tensions and slopes over-determine the wrench the cables put on the
// platform: its balance with gravity and the planned inertia leaves a residual that a wrong gauge shows and
// that no stiffness, encoder or length error can make (the forces come from the gauges alone). A gauge that
// drifts or is offset beyond what the tolerances allow is named, which the gauge's own checks cannot do:
// a drift looks like a load to the winch.
//
// Per exchange, for cable i with fed-back tension T_i, slope beta_i (atan(FAz / H) at the exit point) and
// unstrained length L0_i (catenary.h's signs): H_i = T_i cos(beta_i), and the force on the platform at B_i
// is F_i = -H_i u_i - (T_i sin(beta_i) + w_i L0_i) e_z (the cable's own weight w_i L0_i between its ends).
// The residual r = sum_i (F_i; b_i x F_i) + gravity - (m a; I alpha + omega x I omega) (the planned motion's
// inertia about the centre of mass on a dynamic platform, 0 on a quasi-static one) is low-passed over
// `time_constant_s`: the platform's own swing and tracking transients average out, a drift does not.
//
// Hypothesis i: gauge i reads delta_i too much, the carried mass is off by dm (the tolerance envelope's
// +-20 %) and, while the platform moves, an unknown drag acts along its velocity v and an unknown moment
// along its angular velocity omega: r = s_i delta_i + n dm + d c + e k, s_i = (-(cos beta_i u_i + sin beta_i
// e_z); b_i x ...) per newton, n the wrench of a unit mass under gravity and the planned acceleration, d that
// of a unit force along v at the centre of mass, e a unit moment along omega. A hypothesis is only a gauge
// fault when what it leaves unexplained is within what the other gauges' tolerated errors can make (the
// tension-space norm of the misfit: r^T M r is the least sum of squared gauge errors that makes r, and any
// tolerated errors e have |S e|_M <= |e|). When no single gauge explains a residual beyond the tolerances
// (two gauges wrong), the inconsistency is reported without naming a gauge. Each is fitted by least squares in the
// metric (S S^T)^-1 (S = [s_1 .. s_m]: equal noise on every gauge); the best-fitting cable is the suspect and
// delta_i its estimated error. Its limit is the worst the tolerated errors of all gauges at once can make
// that estimate (sum_j |k_i . s_j| (offset + gain T_j) + |k_i . s'_j| slope offset, k_i the estimator's row,
// s'_j the slope's signature) plus `margin_n`: no machine within its tolerances is ever named, and a gauge
// beyond them is, as soon as its error exceeds that limit.
#pragma once

#include <cmath>

#include "robot/inverse_kinematics.h"
#include "robot/robot_model.h"
#include "robot/types.h"

namespace cdpr::coordinator {

struct GaugeResidualConfig {
  // The per-gauge errors a machine within its tolerances has at once (host_sim/data/*_tolerances.json:
  // tension_offset_n, tension_gain_error, slope_offset_rad). 0 everywhere and margin_n 0: off.
  double tolerated_offset_n = 30.0;
  double tolerated_gain = 0.01;
  double tolerated_slope_offset_rad = 0.002;
  // Above the tolerated errors' worst case: the filtered noise (10 N RMS per gauge through a 1 s mean
  // over 250 exchanges: under 1 N), the planned mass's inertia that a platform off its plan does not have,
  // and the model's geometry (the target pose, not the platform's). Measured on the Monte Carlo
  // (docs/robustness.md, "Gauge supervision").
  double margin_n = 30.0;
  double time_constant_s = 1.0;
  // Above this speed an unknown drag along the velocity is a nuisance too (a damper, air, the cables'
  // internal losses: no model the coordinator has, and the simulator's platform damping is one).
  double drag_speed_min_m_per_s = 0.001;
  double drag_rate_min_rad_per_s = 0.001;
  // A full time constant must pass after the start (or a Reset) before anything is named.
  double exchange_period_s = 0.004;
};

// The platform's planned motion at the instant checked (world frame). All zero for a quasi-static platform,
// whose cables balance gravity alone.
struct PlannedMotion {
  robot::Vector3 velocity_m_per_s = robot::Vector3::Zero();
  robot::Vector3 acceleration_m_per_s2 = robot::Vector3::Zero();
  robot::Vector3 angular_velocity_rad_per_s = robot::Vector3::Zero();
  robot::Vector3 angular_acceleration_rad_per_s2 = robot::Vector3::Zero();
};

struct GaugeReading {
  double tension_n = 0;
  double slope_rad = 0;
  double unstrained_length_m = 0;
};

struct GaugeResidualVerdict {
  // After the settling time: the suspect's estimated error is beyond its limit, or the statics do not close
  // within the tolerances and no single gauge explains it (suspect_cable -1 then).
  bool inconsistent = false;
  int suspect_cable = -1;  // 0-based, the best-fitting gauge
  double error_n = 0;      // the suspect gauge's estimated reading error (reads too much: > 0)
  double limit_n = 0;      // what the tolerances allow that estimate, plus the margin
  // What the suspect's hypothesis leaves unexplained, as the least tension-space norm of gauge errors that
  // would make it (N), and what the tolerances of all gauges allow it (N, with the margin): beyond, the
  // residual is no single gauge's and nothing is named.
  double misfit_n = 0;
  double tolerated_misfit_n = 0;
  double unexplained_n = 0;  // what the nuisances alone leave unexplained (N, the same norm)
  // Every cable's hypothesis, not only the suspect's: its gauge's estimated reading error and that
  // estimate's limit (NaN where the hypothesis cannot be fitted). For a gauge that no longer delivers (its
  // winch sends its last reading), reading - error_by_cable_n is its cable's tension from the statics,
  // within limit_by_cable_n - margin_n of the truth on a machine within its tolerances.
  double error_by_cable_n[robot::kMaxCables] = {};
  double limit_by_cable_n[robot::kMaxCables] = {};
  // The carried mass each hypothesis implies (the planned body's less its fitted excess; NaN where the
  // hypothesis cannot be fitted): with gauge i distrusted, the others' estimate of what the platform carries.
  double carried_mass_by_cable_kg[robot::kMaxCables] = {};
  // What the tolerated errors of all gauges at once can make that mass (kg; the limit's sum for the mass row).
  double carried_mass_bound_by_cable_kg[robot::kMaxCables] = {};
  // How many of the wrench's components that hypothesis leaves over (the DOF less its fitted columns): 0, and
  // it explains any residual exactly, so nothing it fits is checked (the camera robot's 3 DOF in motion).
  int redundancy_by_cable[robot::kMaxCables] = {};
};

class GaugeResidualMonitor {
 public:
  GaugeResidualMonitor() = default;
  explicit GaugeResidualMonitor(const GaugeResidualConfig& config) : config_(config) {}

  // One exchange: the readings of every cable of `robot` (robot.cable_count of them), the target pose, the
  // planned carried body and its planned motion. false (and the verdict untouched) when the pose's geometry
  // cannot be computed.
  bool Update(const robot::RobotModel& robot, const robot::Pose& pose, const robot::MassProperties& body,
              const PlannedMotion& motion, const GaugeReading* readings, GaugeResidualVerdict* verdict);

  // Starts over (a winch restarted, the motion resumed): the filter refills before anything is named.
  void Reset() {
    updates_ = 0;
    filtered_ = robot::Wrench();
    filtered_motion_ = PlannedMotion{};
  }

  const robot::Wrench& filtered_residual() const { return filtered_; }
  double margin_n() const { return config_.margin_n; }
  // A full time constant of readings since the start (or a Reset): what a verdict needs to name a gauge.
  bool settled() const {
    return updates_ > static_cast<long>(std::ceil(config_.time_constant_s / config_.exchange_period_s));
  }

 private:
  GaugeResidualConfig config_;
  robot::Wrench filtered_;
  PlannedMotion filtered_motion_;
  long updates_ = 0;
};

}  // namespace cdpr::coordinator
