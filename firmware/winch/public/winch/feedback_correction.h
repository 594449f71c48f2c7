// The feedback correction: which horizontal force tbx the unstrained length (31) is evaluated at, from the
// coordinator's planned tbx and the forward model's measured one. Pure functions of their inputs and the
// estimator's state, so they can be tested and analysed alone (docs/feedback_design.md).
//
// The measured tbx is not substituted directly: substituted, the correction L0(tbx_measured) - L0(tbx_planned)
// is integral action on each cable's stretch through the drum's position loop, which undamps the platform's
// cable-stiffness mode (docs/feedback_design.md). The cable-state estimator splits the tension error
// e = tbx_measured - tbx_planned into a direct part d e (a proportional share, stable on its own below about
// 0.7 on CoGiRo, that acts at once on loads that change with the motion, e.g. drag) and a low-passed rest
// (1 - d) e_hat that makes the steady correction complete:
//
//   used = planned + w (d e + (1 - d) e_hat),   e_hat' = omega (e - e_hat), omega = 2 pi feedback_bandwidth_hz
//
// w = 1 for measured feedback, feedback_blend for blend; d = feedback_direct_share. The low-pass is kept as
// x = w (1 - d) e_hat and stepped by backward Euler once per exchange period T (the winch's Sync cycle):
//
//   x[k] = x[k-1] + alpha (w (1 - d) e - x[k-1]),   alpha = omega T / (1 + omega T)
//
// At the mode's frequency the filtered part is attenuated by omega / omega_mode. The sensor noise passes
// with the gain w d plus, for the filtered part, w (1 - d) sqrt(alpha / (2 - alpha)).
#pragma once

#include "winch/config.h"

namespace cdpr::winch {

// alpha of the estimator for a bandwidth and an update period: in (0, 1) for every finite positive input.
inline float EstimatorGain(float bandwidth_hz, float period_s) {
  const float omega_t = 6.28318530718f * bandwidth_hz * period_s;
  return omega_t / (1.0f + omega_t);
}

// The estimator's constants, folded out of the cycle.
struct EstimatorGains {
  float direct;    // w d
  float filtered;  // w (1 - d)
  float alpha;     // EstimatorGain's, for the update period
};

inline EstimatorGains MakeEstimatorGains(float weight, float direct_share, float alpha) {
  return EstimatorGains{weight * direct_share, weight * (1.0f - direct_share), alpha};
}

// The gains of a configuration for an update period (out of the cycle: when the configuration changes).
inline EstimatorGains EstimatorGainsOf(const WinchConfig& c, float update_period_s) {
  const float weight = c.feedback_use == FeedbackUse::kMeasuredTension ? 1.0f : c.feedback_blend;
  return MakeEstimatorGains(weight, c.feedback_direct_share, EstimatorGain(c.feedback_bandwidth_hz, update_period_s));
}

// One update of the low-passed part x from the tension error e (N).
inline float UpdateFilteredError(float error_n, const EstimatorGains& gains, float previous_n) {
  return previous_n + gains.alpha * (gains.filtered * error_n - previous_n);
}

// The tbx the length is evaluated at (measured or blend feedback; planned feedback uses the plan).
inline float UsedHorizontalForce(float planned_n, float error_n, const EstimatorGains& gains, float filtered_n) {
  return planned_n + (gains.direct * error_n + filtered_n);
}

}  // namespace cdpr::winch
