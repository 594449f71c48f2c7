// The feedback loop's margin over a robot's tolerance envelope (sim/tolerance_envelope.h), not only at the
// nominal point: the linearised closed loop of sim/feedback_margin.h with the plant's cables and mass at the
// envelope's corners while the winches and the coordinator keep the nominal model. A cable stiffer than its
// model raises the loop gain k_true / k_model of its correction, and above 1 the estimators' integral action
// in the null space of the wrench matrix feeds itself (docs/robustness.md); a heavier platform lowers the
// critical bandwidth (docs/feedback_design.md section 2). Sensor noise is not in the linear loop: it acts
// through the length reference's acceleration limit (docs/feedback_design.md section 4).
#pragma once

#include <string>

#include "coordinator/setpoint_planner.h"
#include "robot/robot_model.h"
#include "sim/feedback_margin.h"
#include "sim/tolerance_envelope.h"

namespace cdpr::sim {

struct RobustMargin {
  FeedbackMargin worst;  // the least damped corner's
  std::string corner;    // which: "every EA0 x1.30, mass x1.20", "cable 3 EA0 x0.75, the others x1.30, ..."
  int corners = 0;       // evaluated
};

// The corners: every cable's EA0 factor at the envelope's min, at its max, and each cable alone at one end
// with the others at the other end, each with the carried mass at its min and max factor; and the nominal
// point. The plant is linearised at the plan's pose and lengths (where the nominal model balances), so a
// corner's static offset from there is not in it. false with `error` when a corner cannot be linearised.
bool ComputeRobustFeedbackMargin(const robot::RobotModel& model, const robot::MassProperties& body,
                                 const coordinator::PosePlan& plan, const FeedbackLoopParameters& p,
                                 const ToleranceEnvelope& envelope, RobustMargin* out, std::string* error);

}  // namespace cdpr::sim
