// The linearised closed loop of the platform, its cables, the 8 winches' drum loops and their cable-state
// estimators (firmware/winch/public/winch/feedback_correction.h), discretised at the control period as the
// simulator and the firmware run it, and its least damping ratio: the design tool of docs/feedback_design.md
// and the margin cdpr_sim checks before a run.
//
// Per control period dt (sample k):
//   drum i (the drive's velocity loop, as drum_model.cc steps it):  v+ = v + a (u - v), a = w dt / (1 + w dt);
//                                                                   L+ = L + dt v+
//   platform (mass, inertia, linear and angular damping, the cables' wrench linearised at the pose):
//                                                                   M q'' = F_q q + F_L L - D q'  (exact ZOH)
//   winch i: e = dtbx_i (the forward model's tbx minus the plan: F_tbx,q q + F_tbx,L L),
//            x = x- + alpha (w (1 - d) e - x-) once per exchange period (alpha for that period), else x = x-;
//            target = s_i (w d e + x) + (null-space term of the coordinator, C y),
//            y = y- + beta (e - y-) once per exchange period (its low-pass of e),
//            u = (target - target-) / dt + Kp (target- - L)   (winch_controller.cc: length reference in
//            tracking, velocity feedforward of the target's differences); w the measured share
// The loop is periodic over one exchange period; its poles are those of the product of its steps.
// s_i = dL0/dtbx of the firmware's model at the plan. Not modelled: the 250 Hz sampling and 2-exchange lead
// of the coordinator's null-space term, saturations (speed, acceleration, torque), sensor quantisation.
#pragma once

#include <string>

#include "coordinator/setpoint_planner.h"
#include "robot/robot_model.h"

namespace cdpr::sim {

struct FeedbackLoopParameters {
  double control_period_s = 1e-3;
  double position_gain_per_s = 50;
  double velocity_loop_hz = 100;        // the drive's (sim DrumSpec)
  double measured_share = 1;            // 0 planned, feedback_blend for blend, 1 measured
  double estimator_bandwidth_hz = 0.2;  // feedback_bandwidth_hz
  double direct_share = 0.35;           // feedback_direct_share: the part of e used unfiltered
  double damping_gain = 0;              // feedback_damping_gain
  int estimator_update_every = 4;       // control periods per update of the low-pass (one exchange period)
  double internal_force_gain = 0.5;     // the coordinator's null-space gain (already scaled by the share)
  double internal_force_filter_hz = 2;  // its low-pass on the errors (coordinator/setpoint_stream.h)
  double linear_damping_n_s_per_m = 2000;
  double angular_damping_n_m_s = 2000;
  coordinator::LengthModel model = coordinator::LengthModel::kOrder3;
};

struct FeedbackMargin {
  double least_damping_ratio = 0;  // over every closed-loop pole (1 for real poles)
  double frequency_hz = 0;         // of the least damped pole
  double spectral_radius = 0;      // of the discrete closed loop: > 1 unstable
};

// At the plan's pose (the platform's mass properties `body`). false with `error` when the pose cannot be
// linearised (IK, catenary, model).
bool ComputeFeedbackMargin(const robot::RobotModel& robot, const robot::MassProperties& body,
                           const coordinator::PosePlan& plan, const FeedbackLoopParameters& p, FeedbackMargin* out,
                           std::string* error);

// The same when the plant is not what the winches and the coordinator believe: `model` gives the firmware's
// dL0/dtbx and the coordinator's null-space term, `plant` (its cables' own EA0: axial_stiffness_factor) and
// `plant_body` (the carried mass) the platform and the cables' linearisation, at the plan's pose and lengths.
bool ComputeFeedbackMargin(const robot::RobotModel& model, const robot::RobotModel& plant,
                           const robot::MassProperties& plant_body, const coordinator::PosePlan& plan,
                           const FeedbackLoopParameters& p, FeedbackMargin* out, std::string* error);

// The estimator bandwidth (Hz, in [1e-3, 100]) at which the least damping ratio crosses zero, by bisection on
// a log scale (100 when the loop is stable up to there, -1 when the pose cannot be linearised).
double CriticalEstimatorBandwidth(const robot::RobotModel& robot, const robot::MassProperties& body,
                                  const coordinator::PosePlan& plan, FeedbackLoopParameters p);

// The smallest damping ratio cdpr_sim accepts for a run (below: refused, naming the parameter and the margin).
inline constexpr double kMinFeedbackDampingRatio = 0.02;

}  // namespace cdpr::sim

#include "sim/scenario.h"
#include "winch/config.h"

namespace cdpr::sim {

// The loop parameters of a scenario's run: the winches' configuration (position gain, feedback use,
// feedback_blend, feedback_bandwidth_hz), the coordinator's null-space gain, the plant's damping and drive.
FeedbackLoopParameters LoopParametersOf(const Scenario& scenario, const winch::WinchConfig& config);

// The margin at the plan, with the mass `body`; the message of a refusal when it is below the limit ("" when
// it holds), naming the parameter that sets it and the margin.
std::string CheckFeedbackMargin(const robot::RobotModel& robot, const robot::MassProperties& body,
                                const coordinator::PosePlan& plan, const Scenario& scenario,
                                const winch::WinchConfig& config, FeedbackMargin* margin, std::string* error);

}  // namespace cdpr::sim
