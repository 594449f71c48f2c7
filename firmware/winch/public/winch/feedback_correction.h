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
// At a mode's frequency omega_m >> omega the filtered part is omega / (j omega_m) of e: integral action, which
// takes from the mode's damping what the plant's drag must give back. Where the plant has none (the camera
// robot's point mass on its long cables), a second low-pass x2 of x turns that lag into damping: the filtered
// part used is (1 - g) x + g x2, g = feedback_damping_gain,
//
//   x2[k] = x2[k-1] + alpha (x[k] - x2[k-1]),   used = planned + w d e + (1 - g) x + g x2,
//
// 1 at DC for every g (the steady correction stays complete), (1 - g) omega / (j omega_m) well above omega:
// g > 1 lets the cable give way while its tension is high, i.e. the winch absorbs the mode's energy. g = 0 is
// the plain low-pass, bit for bit. The sensor noise passes with the gain w d plus, for the filtered part,
// w (1 - d) sqrt(alpha / (2 - alpha)) for g = 0 (docs/feedback_design.md gives it for g > 0).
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
  float damping;   // g
};

inline EstimatorGains MakeEstimatorGains(float weight, float direct_share, float alpha, float damping_gain = 0.0f) {
  return EstimatorGains{weight * direct_share, weight * (1.0f - direct_share), alpha, damping_gain};
}

// The gains of a configuration for an update period (out of the cycle: when the configuration changes).
inline EstimatorGains EstimatorGainsOf(const WinchConfig& c, float update_period_s) {
  const float weight = c.feedback_use == FeedbackUse::kMeasuredTension ? 1.0f : c.feedback_blend;
  return MakeEstimatorGains(weight, c.feedback_direct_share, EstimatorGain(c.feedback_bandwidth_hz, update_period_s),
                            c.feedback_damping_gain);
}

// The estimator's state, all in N of tbx; zero when the winch enters operational.
struct EstimatorState {
  float filtered_n = 0.0f;  // x
  float second_n = 0.0f;    // x2
  float used_n = 0.0f;      // (1 - g) x + g x2, what the cycles until the next update add
};

// One update (once per exchange period) from the tension error e (N).
inline EstimatorState UpdateEstimator(float error_n, const EstimatorGains& gains, const EstimatorState& previous) {
  EstimatorState next;
  next.filtered_n = previous.filtered_n + gains.alpha * (gains.filtered * error_n - previous.filtered_n);
  next.second_n = previous.second_n + gains.alpha * (next.filtered_n - previous.second_n);
  next.used_n = next.filtered_n + gains.damping * (next.second_n - next.filtered_n);
  return next;
}

// The tbx the length is evaluated at (measured or blend feedback; planned feedback uses the plan).
inline float UsedHorizontalForce(float planned_n, float error_n, const EstimatorGains& gains,
                                 const EstimatorState& state) {
  return planned_n + (gains.direct * error_n + state.used_n);
}

}  // namespace cdpr::winch
