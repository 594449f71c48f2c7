#include "coordinator/coordinator_node.h"

#include <cmath>

#include "coordinator/smooth_step.h"

namespace cdpr::coordinator {

using protocol::FaultCode;
using protocol::WinchState;

namespace {
// feedback_use's value for planned tension (docs/winch_firmware.md, "Feedback use": the firmware's
// FeedbackUse::kPlannedTension).
constexpr float kPlannedTensionFeedback = 0.0f;
}  // namespace

const char* Name(CoordinatorPhase phase) {
  switch (phase) {
    case CoordinatorPhase::kStarting: return "starting";
    case CoordinatorPhase::kRunning: return "running";
    case CoordinatorPhase::kFinished: return "finished";
    case CoordinatorPhase::kFaulted: return "faulted";
    case CoordinatorPhase::kRecovered: return "recovered";
    case CoordinatorPhase::kSilent: return "silent";
    case CoordinatorPhase::kStopped: return "stopped";
  }
  return "unknown";
}

CoordinatorNode::CoordinatorNode(const CoordinatorConfig& config, hal::Can& can, SetpointSource source,
                                 double trajectory_duration_s)
    : config_(config),
      can_(can),
      source_(std::move(source)),
      trajectory_duration_s_(trajectory_duration_s),
      rest_(config.recover_rest) {
  GaugeNoiseConfig noise = config_.gauge_noise;
  noise.exchange_period_s = static_cast<double>(config_.exchange_period_ns) * 1e-9;
  gauge_noise_.fill(GaugeNoiseMonitor(noise));
}

namespace {

// The resumed clock's distance from the stop after `elapsed_s` of a ramp of `ramp_s`: the speed is the
// smoothstep 3 u^2 - 2 u^3 of u = elapsed / ramp, its integral ramp (u^3 - u^4 / 2), then full speed.
double ResumedElapsed(double elapsed_s, double ramp_s) {
  if (elapsed_s >= ramp_s) return ramp_s / 2.0 + (elapsed_s - ramp_s);
  const double u = elapsed_s / ramp_s;
  return ramp_s * (u * u * u - u * u * u * u / 2.0);
}

}  // namespace

// Unwarped while the run has had no fault to resume from; stopped at the fault while the recovery waits;
// the resumed clock after it.
double CoordinatorNode::trajectory_time_s(std::int64_t now_ns) const {
  if (running_since_ns_ < 0 || now_ns < running_since_ns_) return 0.0;
  if (resumed_ns_ >= 0 && now_ns >= resumed_ns_) {
    return stopped_at_s_ + ResumedElapsed(static_cast<double>(now_ns - resumed_ns_) * 1e-9, config_.resume_ramp_s);
  }
  if (stopped_at_s_ >= 0.0) return stopped_at_s_;
  return static_cast<double>(now_ns - running_since_ns_) * 1e-9;
}

double CoordinatorNode::ResumeOffsetWeight(std::int64_t now_ns) const {
  if (resumed_ns_ < 0) return 0.0;
  return 1.0 - SmoothStep(static_cast<double>(now_ns - resumed_ns_) * 1e-9 / config_.resume_ramp_s);
}

bool CoordinatorNode::PlanAt(double t_s, std::int64_t now_ns, float* length, float* tension) const {
  if (!source_(t_s, config_.winch_count, length, tension)) return false;
  const double w = ResumeOffsetWeight(now_ns);
  if (w <= 0.0) return true;
  for (int i = 0; i < config_.winch_count; ++i) {
    const std::size_t c = static_cast<std::size_t>(i);
    length[i] = static_cast<float>(length[i] + w * resume_length_offset_m_[c]);
    tension[i] = static_cast<float>(tension[i] + w * resume_tension_offset_n_[c]);
  }
  return true;
}

// The plan at the stop, against where each winch stands and what it carries (the rejoin's hold): that offset
// fades out while the clock ramps up. A plan that cannot be evaluated there stops the run (node 0).
void CoordinatorNode::Resume(std::int64_t now_ns) {
  float length[kMaxWinches] = {};
  float tension[kMaxWinches] = {};
  if (!source_(stopped_at_s_, config_.winch_count, length, tension)) {
    RaiseFault(now_ns, 0, FaultCode::kSetpointOutOfRange, FaultCode::kNone, static_cast<float>(stopped_at_s_));
    return;
  }
  for (int i = 0; i < config_.winch_count; ++i) {
    const std::size_t c = static_cast<std::size_t>(i);
    resume_length_offset_m_[c] = hold_length_m_[c] - length[i];
    resume_tension_offset_n_[c] = hold_tension_n_[c] - tension[i];
  }
  resumed_ns_ = now_ns;
  phase_ = CoordinatorPhase::kRunning;
}

bool CoordinatorNode::Send(const hal::CanFrame& frame) { return can_.Send(frame) == hal::Status::kOk; }

void CoordinatorNode::Step(std::int64_t now_ns) {
  if (started_ns_ < 0) {
    started_ns_ = now_ns;
    next_exchange_ns_ = now_ns;
    next_heartbeat_ns_ = now_ns;
  }
  Receive(now_ns);
  if (phase_ == CoordinatorPhase::kSilent) return;
  CheckTimeouts(now_ns);
  parameters_.Send(now_ns, can_);
  fallback_writes_.Send(now_ns, can_);

  const int n = config_.winch_count;
  if (phase_ == CoordinatorPhase::kStarting) {
    bool all_ready = true, all_operational = true;
    for (int i = 0; i < n; ++i) {
      const WinchView& w = winches_[static_cast<std::size_t>(i)];
      all_ready =
          all_ready && w.heard && (w.state == WinchState::kPreOperational || w.state == WinchState::kOperational);
      all_operational = all_operational && w.heard && w.state == WinchState::kOperational;
    }
    if (all_operational) {
      phase_ = CoordinatorPhase::kRunning;
      running_since_ns_ = now_ns;
    } else if (all_ready && !operational_requested_) {
      SendStateCommand(protocol::StateCommandCode::kEnterOperational, 0);
      operational_requested_ = true;
      operational_requested_ns_ = now_ns;
    } else if (operational_requested_ && now_ns - operational_requested_ns_ > config_.exchange_period_ns * 25) {
      operational_requested_ = false;  // the command may have been lost: ask again
    }
  } else if (phase_ == CoordinatorPhase::kRunning && trajectory_time_s(now_ns) > trajectory_duration_s_) {
    phase_ = CoordinatorPhase::kFinished;
    hold_repeats_left_ = config_.hold_repeats;
  } else if (phase_ == CoordinatorPhase::kFaulted && config_.recover_after_fault && rejoined_ns_ < 0) {
    bool all_back = true;
    for (int i = 0; i < n; ++i) {
      const WinchView& w = winches_[static_cast<std::size_t>(i)];
      all_back = all_back && w.heard && now_ns - w.last_heartbeat_ns < config_.heartbeat_period_ns * 2 &&
                 (w.state == WinchState::kPreOperational || w.state == WinchState::kHold) &&
                 now_ns - w.last_feedback_ns < config_.feedback_timeout_ns;
    }
    if (!all_back) {
      recover_candidate_ns_ = -1;
      rest_.Reset();
    } else if (recover_candidate_ns_ < 0) {
      recover_candidate_ns_ = now_ns;
    } else if (now_ns - recover_candidate_ns_ >= config_.recover_settle_ns && rest_.at_rest()) {
      for (int i = 0; i < n; ++i) {
        const protocol::WinchFeedback& f = winches_[static_cast<std::size_t>(i)].feedback;
        hold_length_m_[static_cast<std::size_t>(i)] = f.unstrained_length_m;
        hold_tension_n_[static_cast<std::size_t>(i)] = static_cast<float>(rest_.mean_horizontal_tension_n(i));
        commanded_now_m_[static_cast<std::size_t>(i)] = f.unstrained_length_m;
      }
      // A restarted winch has forgotten a fallback (written, not committed): written again, answered before
      // the start command is, as the frames go out in this order.
      for (const GaugeFallback& f : fallbacks_) {
        fallback_writes_.Request(f.node, protocol::ParameterKey::kFeedbackUse, kPlannedTensionFeedback);
      }
      fallback_writes_.Send(now_ns, can_);
      SendStateCommand(protocol::StateCommandCode::kEnterOperational, 0);
      phase_ = CoordinatorPhase::kRecovered;
      rejoined_ns_ = now_ns;
      rejoin_requested_ns_ = now_ns;
      rejoin_pending_.fill(true);
    }
  } else if (phase_ == CoordinatorPhase::kRecovered) {
    CheckRejoin(now_ns);
    bool all_rejoined = phase_ == CoordinatorPhase::kRecovered && config_.resume_ramp_s > 0.0 && stopped_at_s_ >= 0.0;
    for (int i = 0; i < n && all_rejoined; ++i) all_rejoined = !rejoin_pending_[static_cast<std::size_t>(i)];
    if (all_rejoined) Resume(now_ns);
  }

  if (now_ns >= next_heartbeat_ns_) {
    SendHeartbeat();
    next_heartbeat_ns_ += config_.heartbeat_period_ns;
  }
  if (now_ns >= next_exchange_ns_) {
    Exchange(now_ns);
    next_exchange_ns_ += config_.exchange_period_ns;
  }
}

void CoordinatorNode::RequestStop() {
  if (phase_ != CoordinatorPhase::kStarting && phase_ != CoordinatorPhase::kRunning &&
      phase_ != CoordinatorPhase::kRecovered) {
    return;
  }
  phase_ = CoordinatorPhase::kStopped;
  hold_repeats_left_ = config_.hold_repeats;
  SendStateCommand(protocol::StateCommandCode::kHold, 0);
  --hold_repeats_left_;
}

bool CoordinatorNode::all_holding() const {
  for (int i = 0; i < config_.winch_count; ++i) {
    const WinchView& w = winches_[static_cast<std::size_t>(i)];
    if (!w.heard || (w.state != WinchState::kHold && w.state != WinchState::kFault)) return false;
  }
  return true;
}

void CoordinatorNode::Receive(std::int64_t now_ns) {
  hal::CanFrame frame;
  while (can_.Receive(frame) == hal::Status::kOk) {
    protocol::AnyMessage m;
    if (protocol::DecodeAny(frame, m) != hal::Status::kOk) continue;
    if (m.node < 1 || m.node > config_.winch_count) continue;
    WinchView& w = winches_[static_cast<std::size_t>(m.node - 1)];
    // A winch restarted by the recovery may still report the hold it was in (a frame sent before the start
    // command arrived): its hold is a fault only once it has been operational again (rejoin_pending_).
    const bool rejoining =
        phase_ == CoordinatorPhase::kRecovered && rejoin_pending_[static_cast<std::size_t>(m.node - 1)];
    const bool watching = phase_ == CoordinatorPhase::kRunning ||
                          (phase_ == CoordinatorPhase::kRecovered && !rejoining) ||
                          (phase_ == CoordinatorPhase::kStarting && operational_requested_);
    switch (m.kind) {
      case protocol::MessageKind::kWinchHeartbeat: {
        const protocol::WinchHeartbeat& hb = m.as.winch_heartbeat;
        w.heard = true;
        w.last_heartbeat_ns = now_ns;
        w.state = hb.state;
        w.fault_code = hb.fault_code;
        w.can_error_state = hb.can_error_state;
        w.bus_off_count = hb.bus_off_count;
        if (hb.state == WinchState::kOperational) rejoin_pending_[static_cast<std::size_t>(m.node - 1)] = false;
        if (watching && (hb.state == WinchState::kHold || hb.state == WinchState::kFault)) {
          RaiseFault(now_ns, m.node, FaultCode::kWinchFault, hb.fault_code, NAN);
        }
        break;
      }
      case protocol::MessageKind::kWinchFeedback: {
        const protocol::WinchFeedback& f = m.as.winch_feedback;
        w.feedback = f;
        w.last_feedback_ns = now_ns;
        ++w.feedback_count;
        w.state = f.state;
        if (f.state == WinchState::kOperational) rejoin_pending_[static_cast<std::size_t>(m.node - 1)] = false;
        GaugeNoiseMonitor& noise = gauge_noise_[static_cast<std::size_t>(m.node - 1)];
        bool noisy = false;
        if (f.state == WinchState::kOperational && !gauge_distrusted(m.node)) {
          noisy = noise.Update(f.tension_n);
        } else {
          noise.Reset();  // only an operational winch's readings are one series (a restarted winch: a new one)
        }
        if (watching && (f.state == WinchState::kHold || f.state == WinchState::kFault)) {
          RaiseFault(now_ns, m.node, FaultCode::kWinchFault, w.fault_code, NAN);
        } else if ((phase_ == CoordinatorPhase::kRunning || phase_ == CoordinatorPhase::kRecovered) && noisy) {
          NameGauge(now_ns, m.node, FaultCode::kTensionNoisy, static_cast<float>(noise.noise_rms_n()));
        } else if (phase_ == CoordinatorPhase::kRunning &&
                   std::fabs(f.unstrained_length_m - commanded_now_m_[static_cast<std::size_t>(m.node - 1)]) >
                       config_.tracking_error_max_m) {
          RaiseFault(now_ns, m.node, FaultCode::kTrackingError, FaultCode::kNone,
                     f.unstrained_length_m - commanded_now_m_[static_cast<std::size_t>(m.node - 1)]);
        }
        break;
      }
      case protocol::MessageKind::kParameterResponse:
        parameters_.OnResponse(m.node, m.as.parameter_response);
        fallback_writes_.OnResponse(m.node, m.as.parameter_response);
        break;
      case protocol::MessageKind::kFaultReport: {
        const protocol::FaultReport& r = m.as.fault_report;
        if (r.active && r.fault_code == FaultCode::kTensionGaugeLost &&
            (phase_ == CoordinatorPhase::kRunning || phase_ == CoordinatorPhase::kRecovered)) {
          // The winch went on with planned tension by itself; the write confirms it (and a refusal stops).
          NameGauge(now_ns, m.node, FaultCode::kTensionGaugeLost, r.detail);
        } else if (r.active) {
          w.fault_code = r.fault_code;
          if (watching || phase_ == CoordinatorPhase::kStarting) {
            RaiseFault(now_ns, m.node, FaultCode::kWinchFault, r.fault_code, r.detail);
          } else {
            ExplainFault(m.node, r.fault_code);
          }
        }
        break;
      }
      default: break;
    }
  }
}

void CoordinatorNode::CheckTimeouts(std::int64_t now_ns) {
  if (phase_ == CoordinatorPhase::kFinished || phase_ == CoordinatorPhase::kStopped) return;
  for (int i = 0; i < config_.winch_count; ++i) {
    const WinchView& w = winches_[static_cast<std::size_t>(i)];
    const int node = i + 1;
    if (w.heard ? now_ns - w.last_heartbeat_ns > config_.winch_heartbeat_timeout_ns
                : now_ns - started_ns_ > config_.startup_timeout_ns) {
      RaiseFault(now_ns, node, FaultCode::kWinchHeartbeatLost, FaultCode::kNone, NAN);
    }
    if (phase_ == CoordinatorPhase::kRunning || phase_ == CoordinatorPhase::kRecovered) {
      const std::int64_t since = w.last_feedback_ns > running_since_ns_ ? w.last_feedback_ns : running_since_ns_;
      if (now_ns - since > config_.feedback_timeout_ns) {
        RaiseFault(now_ns, node, FaultCode::kFeedbackTimeout, FaultCode::kNone, NAN);
      }
    }
  }
  if (phase_ == CoordinatorPhase::kStarting && now_ns - started_ns_ > config_.startup_timeout_ns) {
    RaiseFault(now_ns, 0, FaultCode::kWinchFault, FaultCode::kNone, NAN);
  }
}

void CoordinatorNode::RaiseFault(std::int64_t now_ns, int node, FaultCode code, FaultCode winch_code, float detail) {
  // Once stopped, later symptoms of the same stop (every winch now holding) are not new faults; but a
  // fault while recovered stops again.
  if (phase_ == CoordinatorPhase::kFaulted || phase_ == CoordinatorPhase::kFinished ||
      phase_ == CoordinatorPhase::kSilent || phase_ == CoordinatorPhase::kStopped) {
    return;
  }
  FaultEvent e;
  e.time_ns = now_ns;
  e.node = node;
  e.code = code;
  e.winch_code = winch_code;
  e.detail = detail;
  faults_.push_back(e);
  // The trajectory's clock stops at the first fault of a run that may resume (it recovers from one only).
  if (config_.recover_after_fault && config_.resume_ramp_s > 0.0 && stopped_at_s_ < 0.0 && rejoined_ns_ < 0 &&
      running_since_ns_ >= 0) {
    stopped_at_s_ = trajectory_time_s(now_ns);
  }
  phase_ = CoordinatorPhase::kFaulted;
  recover_candidate_ns_ = -1;
  hold_repeats_left_ = config_.hold_repeats;
  SendStateCommand(protocol::StateCommandCode::kHold, 0);  // immediately, not at the next exchange
  --hold_repeats_left_;
}

void CoordinatorNode::CheckRejoin(std::int64_t now_ns) {
  // The start command may have been lost: asked again every 25 exchanges (as at the start), and a winch
  // still not operational after four of them is a fault on its node.
  const std::int64_t retry_ns = config_.exchange_period_ns * 25;
  if (now_ns - rejoin_requested_ns_ < retry_ns) return;
  for (int i = 0; i < config_.winch_count; ++i) {
    if (!rejoin_pending_[static_cast<std::size_t>(i)]) continue;
    if (now_ns - rejoined_ns_ >= 4 * retry_ns) {
      RaiseFault(now_ns, i + 1, FaultCode::kWinchFault, winches_[static_cast<std::size_t>(i)].fault_code, NAN);
      return;
    }
    SendStateCommand(protocol::StateCommandCode::kEnterOperational, 0);
    rejoin_requested_ns_ = now_ns;
    return;
  }
}

void CoordinatorNode::ExplainFault(int node, FaultCode winch_code) {
  // A winch whose CAN controller went bus off cannot say so until it is back on the bus: its late bus_off
  // report explains the silence the coordinator raised on that node. Any other report (a restarted winch's
  // fault, say) is a condition of its own, not the silence's cause.
  if (faults_.empty() || phase_ != CoordinatorPhase::kFaulted || winch_code != FaultCode::kBusOff) return;
  FaultEvent& first = faults_.front();
  if (first.node == node && first.winch_code == FaultCode::kNone &&
      (first.code == FaultCode::kFeedbackTimeout || first.code == FaultCode::kWinchHeartbeatLost)) {
    first.winch_code = winch_code;
  }
}

void CoordinatorNode::SendHeartbeat() {
  protocol::CoordinatorHeartbeat hb;
  switch (phase_) {
    case CoordinatorPhase::kStarting: hb.state = protocol::CoordinatorState::kIdle; break;
    case CoordinatorPhase::kRunning:
    case CoordinatorPhase::kRecovered: hb.state = protocol::CoordinatorState::kRunning; break;
    case CoordinatorPhase::kFinished:
    case CoordinatorPhase::kStopped: hb.state = protocol::CoordinatorState::kIdle; break;
    default: hb.state = protocol::CoordinatorState::kFault; break;
  }
  hb.sequence = heartbeat_sequence_;
  heartbeat_sequence_ = static_cast<std::uint8_t>((heartbeat_sequence_ + 1) & 0x0F);
  if (!faults_.empty()) {
    hb.fault_code = faults_.front().code;
    hb.fault_node = static_cast<std::uint8_t>(faults_.front().node);
  }
  hal::CanFrame frame;
  if (protocol::Encode(hb, frame) == hal::Status::kOk) Send(frame);
}

void CoordinatorNode::SendStateCommand(protocol::StateCommandCode code, std::uint8_t node) {
  protocol::StateCommand c;
  c.command = code;
  c.target_node = node;
  c.sequence = command_sequence_++;
  hal::CanFrame frame;
  if (protocol::Encode(c, frame) == hal::Status::kOk) Send(frame);
}

void CoordinatorNode::CheckGauges(std::int64_t now_ns, double trajectory_time_s) {
  // After a fallback the check names nothing (it needs every gauge): with one gauge distrusted it estimates
  // that cable's tension from the others (and the stream the carried mass); with two, nothing.
  const int distrusted_node = fallbacks_.size() == 1 ? fallbacks_.front().node : 0;
  if (!gauge_check_ || phase_ != CoordinatorPhase::kRunning || (!fallbacks_.empty() && distrusted_node == 0)) return;
  if (distrusted_node == 0 && !config_.cross_check_names_gauges) return;
  // The check's statics are the plan's; while a resume ramps up, the platform is neither there nor moving as
  // planned (the winches' offsets fade, the clock accelerates).
  if (resumed_ns_ >= 0 && static_cast<double>(now_ns - resumed_ns_) * 1e-9 < config_.resume_ramp_s) return;
  for (int i = 0; i < config_.winch_count; ++i) {
    const WinchView& w = winches_[static_cast<std::size_t>(i)];
    if (w.feedback_count == 0 || w.feedback.state != WinchState::kOperational) return;
  }
  const GaugeCheckResult r = gauge_check_(trajectory_time_s, winches_.data(), config_.winch_count, distrusted_node);
  if (distrusted_node != 0) {
    WatchDistrustedGauge(now_ns, fallbacks_.front(), r.statics_tension_n, r.statics_tension_bound_n);
  } else if (r.node >= 1 && r.node <= config_.winch_count) {
    NameGauge(now_ns, r.node, FaultCode::kTensionInconsistent, r.error_n);
  } else if (r.node == GaugeCheckResult::kNoSingleGauge) {
    RaiseFault(now_ns, 0, FaultCode::kTensionInconsistent, FaultCode::kNone, r.error_n);
  }
}

// The distrusted gauge's cable from the statics, its range kept for the summary. A lost gauge's cable possibly
// outside the winch's tension range (the estimate and its bound) stops the run: what its own slack and
// over-tension checks would have stopped it for, had they a reading. A noisy or drifting gauge's winch still
// checks its own reading, until it reports the gauge lost.
void CoordinatorNode::WatchDistrustedGauge(std::int64_t now_ns, GaugeFallback& f, float tension_n, float bound_n) {
  if (std::isnan(tension_n)) return;
  f.statics_tension_min_n =
      std::isnan(f.statics_tension_min_n) ? tension_n : std::fmin(f.statics_tension_min_n, tension_n);
  f.statics_tension_max_n =
      std::isnan(f.statics_tension_max_n) ? tension_n : std::fmax(f.statics_tension_max_n, tension_n);
  f.statics_tension_bound_n =
      std::isnan(f.statics_tension_bound_n) ? bound_n : std::fmax(f.statics_tension_bound_n, bound_n);
  if (!f.gauge_lost) return;
  const int node = f.node;
  if (tension_n - bound_n < config_.lost_gauge_tension_min_n) {
    RaiseFault(now_ns, node, FaultCode::kSlackCable, FaultCode::kTensionGaugeLost, tension_n);
  } else if (tension_n + bound_n > config_.lost_gauge_tension_max_n) {
    RaiseFault(now_ns, node, FaultCode::kOverTension, FaultCode::kTensionGaugeLost, tension_n);
  }
}

void CoordinatorNode::NameGauge(std::int64_t now_ns, int node, FaultCode code, float detail) {
  if (!config_.fall_back_on_named_gauge) {
    RaiseFault(now_ns, node, code, FaultCode::kNone, detail);
    return;
  }
  const bool lost = code == FaultCode::kTensionGaugeLost;
  for (GaugeFallback& distrusted : fallbacks_) {
    if (distrusted.node != node) continue;
    distrusted.gauge_lost = distrusted.gauge_lost || lost;  // a named gauge its winch then loses
    return;
  }
  GaugeFallback f;
  f.time_ns = now_ns;
  f.node = node;
  f.code = code;
  f.detail = detail;
  f.gauge_lost = lost;
  fallbacks_.push_back(f);
  fallback_writes_.Request(node, protocol::ParameterKey::kFeedbackUse, kPlannedTensionFeedback);
  fallback_writes_.Send(now_ns, can_);  // at once: the gauge feeds the winch's loop until it is taken
}

void CoordinatorNode::ServeFallbacks(std::int64_t now_ns) {
  for (GaugeFallback& f : fallbacks_) {
    const ParameterWrite& w = fallback_writes_.write(f.node);
    if (w.pending) continue;
    if (w.answered && w.status == protocol::ParameterStatus::kOk) {
      if (f.in_force_ns < 0) f.in_force_ns = now_ns;
    } else {
      RaiseFault(now_ns, f.node, f.code, FaultCode::kNone, f.detail);
      return;
    }
  }
}

void CoordinatorNode::Exchange(std::int64_t now_ns) {
  ServeFallbacks(now_ns);
  protocol::Sync sync;
  sync.counter = sync_counter_;
  hal::CanFrame frame;
  if (protocol::Encode(sync, frame) == hal::Status::kOk) Send(frame);  // a counter always encodes
  const int n = config_.winch_count;
  float length[kMaxWinches] = {};
  float tension[kMaxWinches] = {};
  bool stream = false;
  if (phase_ == CoordinatorPhase::kStarting || phase_ == CoordinatorPhase::kRunning) {
    const double lead_s = static_cast<double>(config_.setpoint_lead_ns) * 1e-9;
    const double t_now = trajectory_time_s(now_ns);
    const std::int64_t lead_ns = now_ns + config_.setpoint_lead_ns;
    double t_lead = phase_ == CoordinatorPhase::kRunning ? t_now + lead_s : 0.0;
    if (resumed_ns_ >= 0) t_lead = trajectory_time_s(lead_ns);  // the resumed clock runs slower in its ramp
    float now_length[kMaxWinches] = {};
    if (!PlanAt(t_now, now_ns, now_length, tension) || !PlanAt(t_lead, lead_ns, length, tension)) {
      RaiseFault(now_ns, 0, FaultCode::kSetpointOutOfRange, FaultCode::kNone, static_cast<float>(t_lead));
    } else {
      for (int i = 0; i < n; ++i) commanded_now_m_[static_cast<std::size_t>(i)] = now_length[i];
      stream = true;
      CheckGauges(now_ns, t_now);
      if (phase_ == CoordinatorPhase::kFaulted) stream = false;
    }
  } else if (phase_ == CoordinatorPhase::kRecovered) {
    // Hold where every winch stood when it rejoined: its fed-back length and horizontal tension. The plan of
    // the instant the trajectory stopped is not where the platform is (the silent winch held before the
    // others, which ran on until the fault was seen), so streaming it would move the platform at the rejoin.
    for (int i = 0; i < n; ++i) {
      length[i] = hold_length_m_[static_cast<std::size_t>(i)];
      tension[i] = hold_tension_n_[static_cast<std::size_t>(i)];
    }
    stream = true;
  }
  if (stream) {
    for (int i = 0; i < n; ++i) {
      protocol::WinchSetpoint sp;
      sp.unstrained_length_m = length[i];
      sp.horizontal_tension_n = tension[i];
      sp.sequence = sync_counter_;
      commanded_lead_m_[static_cast<std::size_t>(i)] = length[i];
      if (protocol::Encode(sp, static_cast<std::uint8_t>(i + 1), frame) != hal::Status::kInvalidArgument) Send(frame);
    }
  }
  if (phase_ == CoordinatorPhase::kFaulted && config_.recover_after_fault && recover_candidate_ns_ >= 0) {
    protocol::WinchFeedback feedback[kMaxWinches];
    for (int i = 0; i < n; ++i) feedback[i] = winches_[static_cast<std::size_t>(i)].feedback;
    static_cast<void>(rest_.Add(now_ns, feedback, n));
  }
  if ((phase_ == CoordinatorPhase::kFaulted || phase_ == CoordinatorPhase::kFinished ||
       phase_ == CoordinatorPhase::kStopped) &&
      hold_repeats_left_ > 0) {
    // At a trajectory's end long at rest each winch brakes once its drum has settled on the low-passed
    // target (not on its gauge's last noise). A fault or the operator's stop brakes at once.
    const bool settle = phase_ == CoordinatorPhase::kFinished && config_.settle_at_end;
    SendStateCommand(settle ? protocol::StateCommandCode::kSettleAndHold : protocol::StateCommandCode::kHold, 0);
    --hold_repeats_left_;
  }
  ++sync_counter_;
}

}  // namespace cdpr::coordinator
