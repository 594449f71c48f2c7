#include "sim/run_metrics.h"

#include <cmath>

#include "protocol/frames.h"

namespace cdpr::sim {

using robot::Vector3;

RunMetrics::RunMetrics(Summary* summary, int cable_count, double tension_min_n, double tension_max_n,
                       double settle_from_s, double dt_s, const Vector3& start_com_m)
    : sum_(*summary),
      cable_count_(cable_count),
      settle_from_s_(settle_from_s),
      dt_s_(dt_s),
      previous_com_(start_com_m) {
  sum_.cable_count = cable_count;
  sum_.tension_min_n.assign(static_cast<std::size_t>(cable_count), 1e300);
  sum_.tension_max_n.assign(static_cast<std::size_t>(cable_count), 0.0);
  sum_.tension_bound_min_n = tension_min_n;
  sum_.tension_bound_max_n = tension_max_n;
}

void RunMetrics::Observe(const TickView& tick) {
  const Plant& plant = *tick.plant;
  const Vector3 reached = plant.center_of_mass_m();
  if (tick.running) {
    const double e = (reached - tick.target->position_m).norm();
    const double angle_deg =
        Eigen::AngleAxisd(tick.target->rotation.transpose() * plant.pose().rotation).angle() * (180.0 / M_PI);
    sum_.tracking_max_mm = std::fmax(sum_.tracking_max_mm, e * 1e3);
    sum_.orientation_max_deg = std::fmax(sum_.orientation_max_deg, angle_deg);
    error_sq_sum_ += e * e;
    angle_sq_sum_ += angle_deg * angle_deg;
    ++error_count_;
    ran_ = true;
    last_running_com_ = reached;
  }
  if (tick.trajectory_started && tick.trajectory_time_s >= settle_from_s_) {
    settling_.push_back(reached);
    if (tick.running) settling_while_running_ = settling_.size();
  }
  for (int i = 0; i < cable_count_; ++i) {
    const std::size_t c = static_cast<std::size_t>(i);
    const double tension = plant.cable(i).solution.tension_a_n;
    sum_.tension_min_n[c] = std::fmin(sum_.tension_min_n[c], tension);
    sum_.tension_max_n[c] = std::fmax(sum_.tension_max_n[c], tension);
  }
  ObserveStop(tick, reached);
  previous_com_ = reached;
}

void RunMetrics::ObserveStop(const TickView& tick, const Vector3& reached) {
  if (tick.injected_ns >= 0 && tick.t_ns >= tick.injected_ns && !sum_.all_hold_latency_s) {
    int stopped = 0, live = 0;
    for (int i = 0; i < cable_count_; ++i) {
      if (!tick.pool->alive(i + 1)) continue;
      ++live;
      const std::uint8_t st = tick.reports[i].state;
      if (st == static_cast<std::uint8_t>(protocol::WinchState::kHold) ||
          st == static_cast<std::uint8_t>(protocol::WinchState::kFault)) {
        ++stopped;
      }
    }
    const double since = static_cast<double>(tick.t_ns - tick.injected_ns) * 1e-9;
    if (stopped > 0 && !sum_.first_hold_latency_s) sum_.first_hold_latency_s = since;
    if (live > 0 && stopped == live) sum_.all_hold_latency_s = since;
  }
  // The motions after a stop are the stop's, until the trajectory resumes.
  const bool resumed = tick.resumed_ns >= 0 && tick.t_ns >= tick.resumed_ns;
  if (resumed) {
    if (!sum_.resumed_at_s) sum_.resumed_at_s = static_cast<double>(tick.resumed_ns) * 1e-9;
    if (tick.running) {
      const double e = (reached - tick.target->position_m).norm() * 1e3;
      sum_.tracking_after_resume_max_mm = std::fmax(sum_.tracking_after_resume_max_mm.value_or(0.0), e);
    }
  }
  if (tick.first_fault_ns >= 0 && !resumed) {
    if (!sum_.motion_after_detection_mm) {
      detection_com_ = reached;
      sum_.motion_after_detection_mm = 0;
      sum_.speed_at_detection_m_per_s = (reached - previous_com_).norm() / dt_s_;
    }
    sum_.motion_after_detection_mm =
        std::fmax(*sum_.motion_after_detection_mm, (reached - detection_com_).norm() * 1e3);
  }
  if (!resumed) {
    MotionSince(tick.restart_ns, reached, &restart_com_, &sum_.motion_after_restart_mm);
    MotionSince(tick.rejoined_ns, reached, &rejoin_com_, &sum_.motion_after_rejoin_mm);
  }
  if (tick.restart_ns >= 0 && !sum_.restart_length_jump_mm && tick.pool->alive(tick.restarted_node)) {
    const WinchReport& r = tick.reports[tick.restarted_node - 1];
    if (r.state == static_cast<std::uint8_t>(protocol::WinchState::kOperational)) {
      sum_.restart_length_jump_mm =
          std::fabs(r.reference_length_m - tick.plant->drum(tick.restarted_node - 1).unstrained_length_m()) * 1e3;
    }
  }
}

void RunMetrics::MotionSince(std::int64_t since_ns, const Vector3& reached, Vector3* origin,
                             std::optional<double>* motion_mm) {
  if (since_ns < 0) return;
  if (!*motion_mm) {
    *origin = reached;
    *motion_mm = 0;
  }
  *motion_mm = std::fmax(**motion_mm, (reached - *origin).norm() * 1e3);
}

void RunMetrics::Finish(const Plant& plant, bool completed, std::int64_t injected_ns, const Vector3& final_target_m) {
  const double n = static_cast<double>(error_count_);
  sum_.tracking_rms_mm = error_count_ > 0 ? std::sqrt(error_sq_sum_ / n) * 1e3 : 0;
  sum_.orientation_rms_deg = error_count_ > 0 ? std::sqrt(angle_sq_sum_ / n) : 0;
  if (!settling_.empty() && completed) {
    double residual = 0;
    for (const Vector3& p : settling_) residual = std::fmax(residual, (p - plant.center_of_mass_m()).norm() * 1e3);
    sum_.residual_motion_mm = residual;
  }
  if (settling_while_running_ > 0 && completed) {
    double residual = 0;
    for (std::size_t k = 0; k < settling_while_running_; ++k) {
      residual = std::fmax(residual, (settling_[k] - last_running_com_).norm() * 1e3);
    }
    sum_.residual_motion_under_feedback_mm = residual;
  }
  if (ran_ && completed) {
    sum_.motion_after_hold_mm = (plant.center_of_mass_m() - last_running_com_).norm() * 1e3;
    sum_.dx_at_hold_mm = (last_running_com_ - final_target_m).norm() * 1e3;
  }
  if (injected_ns >= 0) sum_.injected_at_s = static_cast<double>(injected_ns) * 1e-9;
  // Detected: the first fault, or the first gauge named and fallen back, whichever came first.
  std::optional<double> detected_s;
  if (!sum_.faults.empty()) detected_s = sum_.faults.front().time_s;
  if (!sum_.gauge_fallbacks.empty() && (!detected_s || sum_.gauge_fallbacks.front().time_s < *detected_s)) {
    detected_s = sum_.gauge_fallbacks.front().time_s;
  }
  if (injected_ns >= 0 && detected_s) sum_.detection_latency_s = *detected_s - *sum_.injected_at_s;
}

}  // namespace cdpr::sim
