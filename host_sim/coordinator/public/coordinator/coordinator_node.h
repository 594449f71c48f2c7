// The coordinator on the CAN bus (docs/protocol.md's cycle): every exchange period a Sync k followed by one
// WinchSetpoint per winch for t_(k+2); a CoordinatorHeartbeat every heartbeat period; StateCommands to bring
// the winches to operation and to stop them. It watches every winch's heartbeat, feedback and fault reports
// and stops the motion safely (hold to every winch) on the first fault, remembering which node and why.
//
// Driven once per simulation tick with the tick's time (lockstep or real time alike). No threads, no clock of
// its own: deterministic for a given sequence of received frames.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "coordinator/gauge_noise_monitor.h"
#include "coordinator/parameter_writer.h"
#include "coordinator/rest_check.h"
#include "hal/can.h"
#include "protocol/frames.h"

namespace cdpr::coordinator {

// The winch nodes the protocol addresses (docs/cdpr.dbc; the generated protocol::kWinchCount).
inline constexpr int kMaxWinches = protocol::kWinchCount;

struct CoordinatorConfig {
  int winch_count = kMaxWinches;
  std::int64_t exchange_period_ns = 4'000'000;  // Sync / setpoints / feedback (protocol: 4 ms)
  std::int64_t heartbeat_period_ns = 100'000'000;
  std::int64_t setpoint_lead_ns = 8'000'000;  // a setpoint sent after Sync k is the target of t_(k+2)
  // Detection thresholds (the times the fault tests assert against).
  std::int64_t winch_heartbeat_timeout_ns = 350'000'000;  // 3.5 heartbeat periods
  std::int64_t feedback_timeout_ns = 30'000'000;          // 7.5 exchange periods without feedback
  std::int64_t startup_timeout_ns = 2'000'000'000;        // every winch operational within this
  double tracking_error_max_m = 0.25;  // |fed-back L0 - commanded L0| while running: a drum not following (the
                                       // winch's own feedback correction is legitimately a few cm)
  int hold_repeats = 5;                // the hold command is repeated on as many exchanges (loss on the bus)
  bool recover_after_fault = false;    // once every winch is alive and no longer faulted, restart them in place
  // Each operational winch's fed-back tension noise (coordinator/gauge_noise_monitor.h): above the limit the
  // run stops with tension_noisy on that node.
  GaugeNoiseConfig gauge_noise;
  // A gauge the noise check or the cross-check names (tension_noisy, tension_inconsistent on one node): true,
  // its winch is written feedback_use = planned tension and the run goes on without that gauge, degraded
  // (gauge_fallbacks()); false, or where the winch refuses the write or does not answer it, the run stops
  // with that fault. From the first fallback on, the cross-check names nothing (it needs every gauge;
  // with one gauge distrusted it estimates that cable's tension) and the noise check leaves the distrusted
  // gauges out.
  bool fall_back_on_named_gauge = false;
  // False where no loop uses the gauges (planned feedback): the cross-check then names none and only estimates
  // a lost gauge's cable (below).
  bool cross_check_names_gauges = true;
  // A winch whose gauge stopped delivering reports tension_gauge_lost and goes on with planned tension (its
  // gauge_loss_fallback, set where fall_back_on_named_gauge is). Its own slack and over-tension checks are
  // then blind: the coordinator takes that cable's tension from the statics (the gauge cross-check's
  // estimate, GaugeCheckResult::statics_tension_n) and stops the run with slack_cable or over_tension on that
  // node once the estimate's bound no longer keeps it inside [min, max]. Without fall_back_on_named_gauge the
  // report stops the run.
  double lost_gauge_tension_min_n = 0.0;
  double lost_gauge_tension_max_n = INFINITY;
  // The recovery restarts the winches once every one has been back for `recover_settle_ns` and the platform
  // has come to rest (coordinator/rest_check.h); until then they stay in hold. It recovers from one fault: a
  // fault after the rejoin stops the run for good.
  std::int64_t recover_settle_ns = 500'000'000;
  RestCheckConfig recover_rest;
  // Once every winch is operational again after the recovery, the trajectory resumes from the instant it
  // stopped at: its clock ramps from standstill to full speed over `resume_ramp_s` (a smoothstep of the
  // speed, so the plan's acceleration there is reached without a step), and each winch's offset from the plan
  // at that instant (where it stands, the tension it carries) fades out over the same time. 0: no resume,
  // every winch holds where it stands until the run is stopped.
  double resume_ramp_s = 4.0;
  // The trajectory's end is at rest long enough for the winches' estimators to have converged: the end's
  // command is settle_and_hold (each drum settles on its low-passed target, then brakes). false: hold, the
  // drums brake where they are.
  bool settle_at_end = false;
};

enum class CoordinatorPhase {
  kStarting,   // waiting for every winch's heartbeat, then commanding operation
  kRunning,    // streaming the trajectory
  kFinished,   // trajectory done, winches told to hold
  kFaulted,    // stopped by a fault; winches told to hold
  kRecovered,  // after a fault, every winch back in operation holding where it stopped (then kRunning: resumed)
  kSilent,     // stopped on purpose (fault injection: the coordinator process is gone)
  kStopped,    // stopped by its operator (RequestStop); winches told to hold
};

struct FaultEvent {
  std::int64_t time_ns = 0;
  int node = 0;                                                 // 1..kMaxWinches, 0 = the coordinator itself
  protocol::FaultCode code = protocol::FaultCode::kNone;        // what the coordinator concluded
  protocol::FaultCode winch_code = protocol::FaultCode::kNone;  // what the winch reported, if it did
  float detail = 0.0f;
};

// A gauge the coordinator stopped trusting, and its winch's fallback to planned tension.
struct GaugeFallback {
  std::int64_t time_ns = 0;  // named
  int node = 0;
  protocol::FaultCode code =
      protocol::FaultCode::kNone;  // why: tension_noisy, tension_inconsistent, tension_gauge_lost
  float detail = 0.0f;             // the fault's detail: the noise RMS, the estimated error
  std::int64_t in_force_ns = -1;   // the winch answered the write ok (-1: not yet)
  // The winch reports its gauge lost (tension_gauge_lost, first or after the fallback): it no longer checks
  // its own tension, and the statics' estimate is held to its range.
  bool gauge_lost = false;
  // The only distrusted gauge: the range of its cable's tension from the statics while the run went on (NaN:
  // none; two distrusted gauges leave the statics without an estimate).
  float statics_tension_min_n = NAN;
  float statics_tension_max_n = NAN;
  float statics_tension_bound_n = NAN;  // the largest bound the estimates came with
};

// What a winch last told the coordinator.
struct WinchView {
  bool heard = false;
  std::int64_t last_heartbeat_ns = 0;
  std::int64_t last_feedback_ns = 0;
  protocol::WinchState state = protocol::WinchState::kBoot;
  protocol::FaultCode fault_code = protocol::FaultCode::kNone;
  protocol::CanErrorState can_error_state = protocol::CanErrorState::kErrorActive;
  std::uint8_t bus_off_count = 0;  // the winch's own count since its power-up (heartbeat)
  protocol::WinchFeedback feedback{};
  std::uint32_t feedback_count = 0;
};

// A check of every winch's gauge against the others (coordinator/gauge_residual_monitor.h), once per exchange
// while running with every winch operational: the winch it names (1-based; 0: all consistent) and that
// gauge's estimated error, or kNoSingleGauge (the statics do not close, no single gauge explains it; the
// error is then the unexplained residual).
// With `distrusted_node` (1-based; 0: none) the gauge of that winch is no longer used (fallen back; a lost one's
// winch sends its last reading): its cable's tension from the statics (the other gauges, its slope, the plan's
// motion and mass) is statics_tension_n (NaN: not computed), within statics_tension_bound_n of the truth on a
// machine within its tolerances, and no gauge is named.
struct GaugeCheckResult {
  static constexpr int kNoSingleGauge = -1;
  int node = 0;
  float error_n = 0.0f;
  float statics_tension_n = NAN;
  float statics_tension_bound_n = 0.0f;
};
using GaugeCheck =
    std::function<GaugeCheckResult(double trajectory_time_s, const WinchView* winches, int count, int distrusted_node)>;

// Per-winch target at a trajectory time: (L0, planned tbx). false when the trajectory cannot be planned
// there (the coordinator then stops, fault on node 0).
using SetpointSource = std::function<bool(double trajectory_time_s, int winch_count, float* unstrained_length_m,
                                          float* horizontal_tension_n)>;

class CoordinatorNode {
 public:
  CoordinatorNode(const CoordinatorConfig& config, hal::Can& can, SetpointSource source, double trajectory_duration_s);

  // One tick at `now_ns`: receive everything pending, check timeouts, send what is due.
  void Step(std::int64_t now_ns);

  // A parameter write to winch `node`, sent on the next step and again while unanswered
  // (coordinator/parameter_writer.h); parameter_write(node) holds its answer.
  void RequestParameterWrite(int node, protocol::ParameterKey key, float value) {
    parameters_.Request(node, key, value);
  }
  const ParameterWrite& parameter_write(int node) const { return parameters_.write(node); }

  // The gauges' cross-check (nullptr-equivalent: none). A gauge it names stops the run with
  // tension_inconsistent on that node.
  void AttachGaugeCheck(GaugeCheck check) { gauge_check_ = std::move(check); }

  // The operator's stop (a signal, a typed `stop`): every winch told to hold at once and on the next
  // hold_repeats exchanges. Not a fault; ignored once finished, faulted or silent.
  void RequestStop();
  // Every winch reports hold (or fault) in its newest heartbeat or feedback.
  bool all_holding() const;

  // Fault injection: the coordinator stops sending anything from now on (as if its process died).
  void GoSilent() { phase_ = CoordinatorPhase::kSilent; }

  CoordinatorPhase phase() const { return phase_; }
  bool done() const { return phase_ == CoordinatorPhase::kFinished; }
  // Streaming setpoints (running, or holding in place after a recovery).
  bool streaming() const { return phase_ == CoordinatorPhase::kRunning || phase_ == CoordinatorPhase::kRecovered; }
  const std::vector<FaultEvent>& faults() const { return faults_; }
  const std::vector<GaugeFallback>& gauge_fallbacks() const { return fallbacks_; }
  // The gauge of `node` is no longer used: named and fallen back (or falling back) to planned tension.
  bool gauge_distrusted(int node) const {
    for (const GaugeFallback& f : fallbacks_) {
      if (f.node == node) return true;
    }
    return false;
  }
  const WinchView& winch(int node) const { return winches_[static_cast<std::size_t>(node - 1)]; }
  // The L0 commanded for `node` at the newest exchange (what the real-time coordinator logs beside the fed-back one).
  float commanded_length_m(int node) const { return commanded_now_m_[static_cast<std::size_t>(node - 1)]; }
  double trajectory_time_s(std::int64_t now_ns) const;
  std::int64_t running_since_ns() const { return running_since_ns_; }
  std::int64_t first_fault_ns() const { return faults_.empty() ? -1 : faults_.front().time_ns; }
  // When the recovery restarted every winch to hold in place (-1: not yet).
  std::int64_t rejoined_ns() const { return rejoined_ns_; }
  // When the trajectory resumed after the recovery (-1: not yet, or not configured), and the newest fault.
  std::int64_t resumed_ns() const { return resumed_ns_; }
  std::int64_t last_fault_ns() const { return faults_.empty() ? -1 : faults_.back().time_ns; }

 private:
  void Receive(std::int64_t now_ns);
  void CheckTimeouts(std::int64_t now_ns);
  void Exchange(std::int64_t now_ns);
  void CheckGauges(std::int64_t now_ns, double trajectory_time_s);
  void WatchDistrustedGauge(std::int64_t now_ns, GaugeFallback& f, float tension_n, float bound_n);
  // A gauge named by the noise check or the cross-check, or reported lost by its winch: the fallback, or the
  // fault.
  void NameGauge(std::int64_t now_ns, int node, protocol::FaultCode code, float detail);
  // Sends each fallback's write until its winch answers it; a refusal or no answer raises the fault.
  void ServeFallbacks(std::int64_t now_ns);
  void SendHeartbeat();
  void SendStateCommand(protocol::StateCommandCode code, std::uint8_t node);
  // After the recovery's start command: asks again those winches not yet operational, then names one.
  void CheckRejoin(std::int64_t now_ns);
  // Every winch operational again after the recovery: the trajectory resumes where it stopped.
  void Resume(std::int64_t now_ns);
  // The share of each winch's offset at the resume still commanded at `now_ns` (1 at the resume, 0 once the
  // ramp is over or without a resume).
  double ResumeOffsetWeight(std::int64_t now_ns) const;
  // The plan at trajectory time `t_s` plus the fading offset of the resume at `now_ns`.
  bool PlanAt(double t_s, std::int64_t now_ns, float* length, float* tension) const;
  // A bus-off winch's late report names the cause of the silence raised on its node.
  void ExplainFault(int node, protocol::FaultCode winch_code);
  void RaiseFault(std::int64_t now_ns, int node, protocol::FaultCode code, protocol::FaultCode winch_code,
                  float detail);
  bool Send(const hal::CanFrame& frame);

  CoordinatorConfig config_;
  hal::Can& can_;
  SetpointSource source_;
  double trajectory_duration_s_;
  CoordinatorPhase phase_ = CoordinatorPhase::kStarting;
  std::array<WinchView, kMaxWinches> winches_{};
  std::array<GaugeNoiseMonitor, kMaxWinches> gauge_noise_{};
  ParameterWriter<kMaxWinches> parameters_;
  ParameterWriter<kMaxWinches> fallback_writes_;  // apart: a fallback never replaces another write
  std::vector<GaugeFallback> fallbacks_;          // at most one per node
  GaugeCheck gauge_check_;
  std::array<float, kMaxWinches> commanded_now_m_{};   // target of the current instant
  std::array<float, kMaxWinches> commanded_lead_m_{};  // last sent (for t + lead)
  std::array<float, kMaxWinches> hold_length_m_{};     // recovery: where each winch stopped
  std::array<float, kMaxWinches> hold_tension_n_{};
  std::array<float, kMaxWinches> resume_length_offset_m_{};  // held - planned, at the resume
  std::array<float, kMaxWinches> resume_tension_offset_n_{};
  double stopped_at_s_ = -1.0;  // the trajectory time of the fault the recovery resumes from
  std::int64_t resumed_ns_ = -1;
  std::vector<FaultEvent> faults_;
  std::int64_t next_exchange_ns_ = 0;
  std::int64_t next_heartbeat_ns_ = 0;
  std::int64_t started_ns_ = -1;
  std::int64_t operational_requested_ns_ = -1;
  std::int64_t running_since_ns_ = -1;
  std::int64_t recover_candidate_ns_ = -1;
  std::int64_t rejoined_ns_ = -1;
  std::int64_t rejoin_requested_ns_ = -1;
  std::array<bool, kMaxWinches> rejoin_pending_{};  // restarted by the recovery, not yet operational again
  RestCheck rest_;
  int hold_repeats_left_ = 0;
  std::uint8_t sync_counter_ = 0;
  std::uint8_t heartbeat_sequence_ = 0;
  std::uint8_t command_sequence_ = 0;
  bool operational_requested_ = false;
};

const char* Name(CoordinatorPhase phase);

}  // namespace cdpr::coordinator
