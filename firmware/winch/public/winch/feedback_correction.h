// The feedback correction: which horizontal force tbx the unstrained length (31) is evaluated at, from the
// coordinator's planned tbx and the forward model's measured one. A pure function of its inputs and the
// estimator's state, so it can be tested and analysed alone (docs/feedback_design.md).
//
// The measured tbx is not substituted directly: substituted, the correction L0(tbx_measured) - L0(tbx_planned)
// is integral action on each cable's stretch through the drum's position loop, which undamps the platform's
// cable-stiffness mode (docs/feedback_design.md, section 1). The cable-state estimator low-passes the tension
// error e = tbx_measured - tbx_planned (backward Euler of e_hat' = omega (e - e_hat), omega = 2 pi
// feedback_bandwidth_hz):
//
//   e_hat[k] = e_hat[k-1] + alpha (e[k] - e_hat[k-1]),   alpha = omega dt / (1 + omega dt)
//
// and the length is evaluated at tbx_used = tbx_planned + share (d e + (1 - d) e_hat) (share 1 for measured
// feedback, feedback_blend for blend; d = feedback_direct_share). In steady state e_hat = e: a load nobody
// planned is corrected fully. At the mode's frequency the filtered part is attenuated by omega / omega_mode
// and the loop sees only the direct part d, a proportional share (stable below about 0.7 on CoGiRo), which
// acts at once on loads that change with the motion (drag). The sensor noise passes with the gain d plus
// (1 - d) sqrt(alpha / (2 - alpha)) (the white-noise gain of the filter).
#pragma once

#include "winch/config.h"

namespace cdpr::winch {

struct FeedbackCorrection {
  float used_horizontal_force_n;  // the tbx (31) is evaluated at
  float tension_error_estimate_n;  // e_hat after this cycle: the estimator's state
};

// alpha of the estimator for a bandwidth and a control period: in (0, 1) for every finite positive input.
inline float EstimatorGain(float bandwidth_hz, float dt_s) {
  const float omega_dt = 6.28318530718f * bandwidth_hz * dt_s;
  return omega_dt / (1.0f + omega_dt);
}

struct EstimatorGains {
  float share;         // weight of the measured tension for kBlend (feedback_blend); 1 for kMeasuredTension
  float direct_share;  // d, feedback_direct_share
  float alpha;         // EstimatorGain's
};

// One control cycle. Planned feedback leaves the estimate where it is.
inline FeedbackCorrection CorrectHorizontalForce(FeedbackUse use, float planned_n, float measured_n,
                                                 const EstimatorGains& gains, float previous_estimate_n) {
  if (use == FeedbackUse::kPlannedTension) return FeedbackCorrection{planned_n, previous_estimate_n};
  const float error = measured_n - planned_n;
  const float estimate = previous_estimate_n + gains.alpha * (error - previous_estimate_n);
  const float used_error = estimate + gains.direct_share * (error - estimate);
  const float weight = use == FeedbackUse::kMeasuredTension ? 1.0f : gains.share;
  return FeedbackCorrection{planned_n + weight * used_error, estimate};
}

}  // namespace cdpr::winch
