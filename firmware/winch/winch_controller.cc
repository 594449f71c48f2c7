#include "winch/winch_controller.h"

#include <cmath>
#include <cstdint>

#include "cable/catenary.h"
#include "cable/length_sensitivity.h"
#include "hal/finite.h"
#include "winch/clamp.h"
#include "winch/feedback_correction.h"
#include "winch/state_machine.h"

namespace cdpr::winch {
namespace {

using hal::Status;
using protocol::StateCommandCode;

constexpr std::uint32_t kWatchdogTimeoutMs = 100;
constexpr std::int64_t kHeartbeatPeriodNs = std::int64_t{protocol::WinchHeartbeat::kCycleTimeMs} * 1000000;
constexpr float kNoDetail = __builtin_nanf("");
// Error allowed in the feedback-tension correction from dL0/dtbx: a tenth of the protocol's length step,
// and below the float rounding of the difference of two lengths of tens of metres it replaces.
constexpr float kCorrectionToleranceM = 1e-6f;
// A settle_and_hold settles first (BeginSettle) where that moves the drum at most 2 mm, stopping distance
// included: 5 sigma of the drum's jitter at rest with the tolerance envelope's 10 N RMS gauge noise (0.34 mm
// RMS, docs/feedback_design.md). Farther, the low-passed target is not a rest position (the drum is moving,
// or the estimate lags a change), and the drum brakes where it is.
constexpr float kSettleMoveMaxM = 2e-3f;
// The settle lasts until the position loop's error is e^-5 (0.7 %) of the move.
constexpr float kSettleTimeConstants = 5.0f;
// A settle is the hold's last fraction of a second (0.24 s with the default gains: 5 m/s^2, 50 /s); one that
// the configured acceleration limit and position gain would make longer than this brakes at once.
constexpr float kSettleMaxS = 2.0f;
// ControlLoop::written_change's bits.
constexpr std::uint8_t kStiffnessWritten = 1;
constexpr std::uint8_t kFallbackWritten = 2;
constexpr std::uint8_t kPriming = 4;
// A start's first exchanges whose mean tension error primes a damped estimator (Prime): the mean of 25 has a
// fifth of one reading's noise, and 0.1 s is short against the platform's 2-3 s swing.
constexpr std::uint8_t kPrimingExchanges = 25;

// The heartbeat's can_error_state is the HAL's state by value (kStopped is never tracked).
static_assert(
    static_cast<int>(hal::CanBusState::kErrorActive) == static_cast<int>(protocol::CanErrorState::kErrorActive) &&
        static_cast<int>(hal::CanBusState::kErrorWarning) == static_cast<int>(protocol::CanErrorState::kErrorWarning) &&
        static_cast<int>(hal::CanBusState::kErrorPassive) == static_cast<int>(protocol::CanErrorState::kErrorPassive) &&
        static_cast<int>(hal::CanBusState::kBusOff) == static_cast<int>(protocol::CanErrorState::kBusOff),
    "hal::CanBusState and the DBC's CanErrorState differ");

cable::CableProperties<float> CableOf(const WinchConfig& c) {
  return cable::CableProperties<float>{c.weight_per_length_n_per_m, c.axial_stiffness_n};
}

}  // namespace

WinchController::WinchController(const WinchHal& hal, const WinchConfig& defaults)
    : hal_(hal), config_(defaults), node_id_(defaults.node_id), parameters_(hal.storage) {
  ApplyTiming();
}

// Float seconds to int64 nanoseconds costs a soft-float conversion on the M4 (about 150 instructions):
// done here, when the configuration changes, not every cycle.
[[gnu::noinline]] void WinchController::ApplyTiming() {
  const auto to_ns = [](float s) { return static_cast<std::int64_t>(s * 1e9f); };
  timing_.control_period_ns = ControlPeriodNs(config_);
  timing_.exchange_period_ns = ExchangePeriodNs(config_);
  timing_.dt_s = 1.0f / config_.control_rate_hz;
  timing_.setpoint_timeout_ns = to_ns(config_.setpoint_timeout_s);
  timing_.heartbeat_timeout_ns = to_ns(config_.heartbeat_timeout_s);
  sensors_.Configure(config_, to_ns(config_.sensor_timeout_s));
  link_.heartbeat_deadline_ns = link_.last_heartbeat_ns + timing_.heartbeat_timeout_ns;
  link_.setpoint_deadline_ns = link_.last_setpoint_ns + timing_.setpoint_timeout_ns;
  model_.estimator = EstimatorGainsOf(config_, 1.0f / config_.exchange_rate_hz);
  ApplyModel();
}

[[gnu::noinline]] void WinchController::ApplyModel() {
  model_.cable = CableOf(config_);
  model_.order = config_.model_order;
  model_.feedback_use = loop_.settling ? FeedbackUse::kPlannedTension : config_.feedback_use;
}

void WinchController::Step(const hal::Tick& tick) {
  counters_.deadline_misses += tick.missed;
  Step();
}

// Flattened: the cycle's stages and the cable-model calls inlined into one function leave out ~90
// instructions of calls, prologues and register saves per cycle on the M4; the HAL's virtual calls and the
// boot and the configuration updates ([[gnu::noinline]]) stay calls. Which calls stay matters: keeping
// the state-command and parameter handlers out of line costs the cycle ~17 instructions of spills.
[[gnu::flatten]] void WinchController::Step() {
  const std::int64_t now_ns = hal_.clock.NowNs();
  // kFailedPrecondition only before Start (Boot starts it in the first cycle, before any drum command).
  if (hal_.watchdog != nullptr) (void)hal_.watchdog->Feed();
  ++counters_.cycles;
  record_.time_ns = now_ns;
  record_.warnings = bus_.warnings;  // the CAN controller's, until Supervise reads it again
  record_.drum_velocity_rad_per_s = 0.0f;
  if (status_.state == WinchState::kBoot) Boot(now_ns);
  Measure(now_ns);
  ReceiveFrames(now_ns);
  Supervise(now_ns);
  Control(now_ns);
  Publish(now_ns);
}

[[gnu::noinline]] void WinchController::Boot(std::int64_t now_ns) {
  status_.tension_gauge_lost = false;
  ParameterKey bad_key = ParameterKey::kNone;
  const bool storage_ok = parameters_.Load(config_, bad_key);
  const bool config_ok =
      storage_ok && bad_key == ParameterKey::kNone && ValidateConfig(config_, bad_key) == ParameterStatus::kOk;
  // The frame ids need a node id in kFirstWinchNode..kLastWinchNode: a broken one (set in code, not over the bus) keeps
  // the default's.
  if (ValidateParameter(ParameterKey::kNodeId, static_cast<float>(config_.node_id)) == ParameterStatus::kOk) {
    node_id_ = config_.node_id;
  }
  if (config_ok) {
    ApplyTiming();
  } else {
    ApplyModel();  // the forward model still runs (and says what it thinks of the stored cable)
  }

  const hal::CanFilter filters[] = {
      {protocol::StateCommand::kId, 0x7FF, false},
      {protocol::Sync::kId, 0x7FF, false},
      {protocol::WinchSetpoint::IdOf(node_id_), 0x7FF, false},
      {protocol::ParameterRequest::IdOf(node_id_), 0x7FF, false},
      {protocol::CoordinatorHeartbeat::kId, 0x7FF, false},
  };
  // A controller with fewer filter slots keeps a wider set: every handler checks the node, so that costs
  // only cycles; counted so a port sees it.
  if (hal_.can.SetFilters(filters, sizeof(filters) / sizeof(filters[0])) != Status::kOk) ++counters_.filter_failures;

  if (hal_.watchdog != nullptr) {
    if (hal_.watchdog->LastResetWasWatchdog()) {
      fault_counters_.Count(FaultCode::kWatchdogReset);
      ReportFault(FaultCode::kWatchdogReset, false, kNoDetail);
    }
    // kFailedPrecondition after a reset command: still running, at the same timeout. The constant timeout
    // is in every backend's range; a backend that cannot start at all shows as a watchdog reset.
    (void)hal_.watchdog->Start(kWatchdogTimeoutMs);
  }
  out_.next_heartbeat_ns = now_ns;
  link_.setpoint_sequence.Reset();
  link_.heartbeat_sequence.Reset();
  EnterPreOperational(StateEvent::kBooted);
  if (!config_ok && !status_.drive_fault_latched) {
    EnterFault(FaultCode::kParameterInvalid, static_cast<float>(static_cast<int>(bad_key)));
  }
}

void WinchController::Measure(std::int64_t now_ns) {
  const bool relied_on = status_.state == WinchState::kOperational || status_.state == WinchState::kHold;
  const SensorFault fault = sensors_.Read(CableSensors{hal_.encoder, hal_.tension, hal_.slope}, now_ns, relied_on,
                                          status_.tension_gauge_lost, config_, record_);
  if (fault.code != FaultCode::kNone) Raise(fault.code, fault.detail);
  SensorFrontEnd::EstimateCable(model_.cable, record_);
}

void WinchController::ReceiveFrames(std::int64_t now_ns) {
  // Most cycles take no frame: they leave before the loop and the state request's check.
  if (hal_.can.Receive(out_.rx_frame) != Status::kOk) return;
  protocol::AnyMessage message;
  do {
    if (protocol::DecodeAny(out_.rx_frame, message) != Status::kOk) {
      ++counters_.frames_undecodable;
      continue;
    }
    switch (message.kind) {
      case protocol::MessageKind::kStateCommand: HandleStateCommand(message.as.state_command); break;
      case protocol::MessageKind::kSync:
        // The instant t_k of exchange cycle k: setpoints sent after it are for t_(k+2).
        link_.last_sync_counter = message.as.sync.counter;
        link_.last_sync_ns = now_ns;
        link_.have_sync = true;
        link_.feedback_due = true;
        break;
      case protocol::MessageKind::kWinchSetpoint:
        if (message.node == node_id_) HandleSetpoint(message.as.winch_setpoint, now_ns);
        break;
      case protocol::MessageKind::kParameterRequest:
        if (message.node == node_id_) HandleParameterRequest(message.as.parameter_request);
        break;
      case protocol::MessageKind::kCoordinatorHeartbeat: {
        std::uint32_t lost = 0;
        // Only the loss count matters: a duplicated heartbeat still proves the coordinator alive.
        (void)link_.heartbeat_sequence.Observe(message.as.coordinator_heartbeat.sequence, &lost);
        counters_.heartbeats_lost += lost;
        link_.last_heartbeat_ns = now_ns;
        link_.heartbeat_deadline_ns = now_ns + timing_.heartbeat_timeout_ns;
        break;
      }
      default: break;  // other nodes' frames that passed a wide hardware filter
    }
  } while (hal_.can.Receive(out_.rx_frame) == Status::kOk);
  if (status_.requested_command != StateCommandCode::kNone) ApplyRequestedState(now_ns);
}

// Only requested here: the newest command of the cycle is applied after all its frames
// (ApplyRequestedState); one it supersedes counts as rejected.
void WinchController::HandleStateCommand(const protocol::StateCommand& command) {
  if (command.target_node != 0 && command.target_node != node_id_) return;
  if (status_.requested_command != StateCommandCode::kNone || command.command == StateCommandCode::kNone) {
    ++counters_.commands_rejected;
  }
  status_.requested_command = command.command;
}

// The cycle's command through the transition table (state_machine.h) and the guards the table leaves to
// the controller: where it leads, then whether it may, then the entry action.
[[gnu::noinline, gnu::cold]] void WinchController::ApplyRequestedState(std::int64_t now_ns) {
  const StateCommandCode code = status_.requested_command;
  status_.requested_command = StateCommandCode::kNone;
  StateEvent event = StateEvent::kEnterOperational;
  const WinchState to = EventOf(code, event) ? NextState(status_.state, event) : kNoTransition;
  bool applied = false;
  switch (to) {
    case WinchState::kOperational:
      // Starting needs this cycle's measurements (to resynchronise to), a live coordinator, and the bus. With
      // the gauge lost they are invalid for its silence alone: any other sensor's fault has stopped the winch.
      if ((record_.measurements_valid || status_.tension_gauge_lost) && bus_.state != hal::CanBusState::kBusOff &&
          link_.last_heartbeat_ns != 0 && now_ns - link_.last_heartbeat_ns <= timing_.heartbeat_timeout_ns) {
        EnterOperational(now_ns);
        applied = true;
      }
      break;
    case WinchState::kPreOperational:
      applied = event == StateEvent::kResetFault ? ResetFault() : true;
      if (applied && event != StateEvent::kResetFault) {
        if (status_.fault != FaultCode::kNone) ReportFault(status_.fault, false, kNoDetail);
        EnterPreOperational(event);
      }
      break;
    case WinchState::kHold:
      // settle_and_hold brakes once the drum has settled (a repeated one leaves the settle as it is); hold
      // brakes at once, settling or not.
      if (code != StateCommandCode::kSettleAndHold ||
          !(loop_.settling || (status_.state == WinchState::kOperational && BeginSettle(now_ns)))) {
        EnterHold(event, FaultCode::kNone, kNoDetail);
      }
      applied = true;
      break;
    case WinchState::kBoot:
      EnterBoot();
      applied = true;
      break;
    default: break;
  }
  if (!applied) ++counters_.commands_rejected;
}

// Fault -> pre-operational, unless a drive fault is latched. Writes in fault are range-checked one field at
// a time, so the whole is checked here: a configuration that breaks a relation refuses the reset and
// becomes the fault, naming the key.
bool WinchController::ResetFault() {
  if (status_.drive_fault_latched) return false;
  ParameterKey bad_key = ParameterKey::kNone;
  if (ValidateConfig(config_, bad_key) != ParameterStatus::kOk) {
    if (status_.fault != FaultCode::kParameterInvalid) {
      ReportFault(status_.fault, false, kNoDetail);
      EnterFault(FaultCode::kParameterInvalid, static_cast<float>(static_cast<int>(bad_key)));
    }
    return false;
  }
  ApplyTiming();
  ReportFault(status_.fault, false, kNoDetail);
  EnterPreOperational(StateEvent::kResetFault);
  return true;
}

void WinchController::HandleSetpoint(const protocol::WinchSetpoint& setpoint, std::int64_t now_ns) {
  // Settling, the target is the hold's: a setpoint must not move it, nor put off the brake.
  if (status_.state != WinchState::kOperational || loop_.settling) {
    ++counters_.setpoints_ignored;
    return;
  }
  std::uint32_t lost = 0;
  const protocol::SequenceResult order = link_.setpoint_sequence.Observe(setpoint.sequence, &lost);
  if (order == protocol::SequenceResult::kDuplicate) {
    ++counters_.setpoints_duplicated;
    return;
  }
  counters_.setpoints_lost += lost;
  if (!(setpoint.unstrained_length_m >= config_.length_min_m && setpoint.unstrained_length_m <= config_.length_max_m)) {
    Raise(FaultCode::kSetpointOutOfRange, setpoint.unstrained_length_m);
    return;
  }
  if (!(setpoint.horizontal_tension_n > 0.0f && setpoint.horizontal_tension_n <= config_.tension_max_n)) {
    Raise(FaultCode::kSetpointOutOfRange, setpoint.horizontal_tension_n);
    return;
  }
  // For t_(k+2): two exchange periods after the Sync it names (counted from the newest Sync seen).
  std::int64_t target_ns = now_ns + 2 * timing_.exchange_period_ns;
  if (link_.have_sync) {
    const auto cycles_after_sync = static_cast<std::int8_t>(setpoint.sequence - link_.last_sync_counter);
    target_ns = link_.last_sync_ns + (std::int64_t{cycles_after_sync} + 2) * timing_.exchange_period_ns;
  }
  loop_.interpolator.Push(CableSetpoint{setpoint.unstrained_length_m, setpoint.horizontal_tension_n}, target_ns,
                          now_ns);
  link_.last_setpoint_ns = now_ns;
  link_.setpoint_deadline_ns = now_ns + timing_.setpoint_timeout_ns;
  ++counters_.setpoints_accepted;
}

void WinchController::HandleParameterRequest(const protocol::ParameterRequest& request) {
  bool changed = false;
  const protocol::ParameterResponse response = parameters_.Handle(request, AccessFor(request), config_, changed);
  if (changed) TakeWrittenParameter(request.key);
  if (response.status != ParameterStatus::kOk) ++counters_.parameter_writes_rejected;
  if (protocol::Encode(response, node_id_, out_.tx_frame) != Status::kInvalidArgument) Send(out_.tx_frame);
}

// Pre-operational and fault take every key. A winch in fault (drive off, brake on) is repaired one field at
// a time: whatever stopped it, a bad stored configuration, or a written range that the cable's own readings
// fall outside of (those fault again in the first cycle after a reset, before any frame is taken). Hold
// and operational take only the cable's EA0, which the coordinator calibrates during a run, and
// feedback_use set to planned tension, the coordinator's fallback for a gauge it distrusts. Commits where
// the drum is stopped.
[[gnu::noinline, gnu::cold]] ParameterAccess WinchController::AccessFor(
    const protocol::ParameterRequest& request) const {
  const ParameterKey key = request.key;
  ParameterAccess access;
  access.repairing = status_.state == WinchState::kFault;
  access.commit = status_.state == WinchState::kPreOperational || status_.state == WinchState::kFault ||
                  status_.state == WinchState::kHold;
  if (status_.state == WinchState::kPreOperational || access.repairing) {
    access.write = ParameterStatus::kOk;
  } else if (key == ParameterKey::kCableAxialStiffnessN) {
    access.write = StiffnessWriteAccess();
  } else if (key == ParameterKey::kFeedbackUse) {
    access.write = FeedbackUseWriteAccess(request.value);
  }
  return access;
}

// Hold: the drum is braked and no length is commanded (the next start resynchronises to the drum).
// Operational: while the cable model is valid, this cycle and since the last feedback (a cable end, nu and
// eta within their limits); else kModelInvalid, and a retry succeeds once it is. The new EA0 then enters
// without a step in the target (TakeWrittenStiffness), which takes the model at both EA0. Whether the
// reference runs at its speed or acceleration limits does not matter: the target stays continuous, and the
// reference follows it within the limits as it does any target.
ParameterStatus WinchController::StiffnessWriteAccess() const {
  if (status_.state == WinchState::kHold) return ParameterStatus::kOk;
  if (status_.state != WinchState::kOperational) return ParameterStatus::kWrongState;
  // Without its gauge the winch is on planned tension: the EA0 enters no commanded length.
  if (status_.tension_gauge_lost) return ParameterStatus::kOk;
  const bool model_valid = record_.measurements_valid && record_.estimate_valid && ModelValidSinceFeedback();
  return model_valid ? ParameterStatus::kOk : ParameterStatus::kModelInvalid;
}

// Hold and operational: only towards planned tension, which needs no gauge (the drum follows the plan; the
// winch's own tension checks stay in force). Back to the gauge only where the drum is stopped: the estimator
// then starts again from the plan at the next start.
ParameterStatus WinchController::FeedbackUseWriteAccess(float value) const {
  if (status_.state != WinchState::kOperational && status_.state != WinchState::kHold) {
    return ParameterStatus::kWrongState;
  }
  return value == static_cast<float>(FeedbackUse::kPlannedTension) ? ParameterStatus::kOk
                                                                   : ParameterStatus::kWrongState;
}

// Stopped (pre-operational, fault), a write re-derives every cycle constant, as at boot. In hold, and with
// planned feedback (the target is the setpoint: EA0 enters no commanded length), the cable model at once.
// With the correction in force the control loop takes it at its next exchange cycle.
[[gnu::noinline, gnu::cold]] void WinchController::TakeWrittenParameter(ParameterKey key) {
  if (status_.state == WinchState::kOperational && model_.feedback_use != FeedbackUse::kPlannedTension) {
    loop_.written_change |= key == ParameterKey::kFeedbackUse ? kFallbackWritten : kStiffnessWritten;
  } else if (status_.state == WinchState::kOperational || status_.state == WinchState::kHold) {
    ApplyModel();
  } else {
    ApplyTiming();
  }
}

void WinchController::Supervise(std::int64_t now_ns) {
  if (status_.state == WinchState::kBoot) return;
  if (status_.state != WinchState::kFault && hal_.drum.GetStatus().drive_fault)
    Raise(FaultCode::kDriveFault, kNoDetail);
  // The CAN controller, every cycle in every state (one compare when nothing changed: the cycle gate).
  const hal::CanBusState bus = hal_.can.GetBusStatus().state;
  if (bus != bus_.state) TrackBusState(bus, now_ns);
  if (status_.state != WinchState::kOperational) return;
  if (now_ns > link_.heartbeat_deadline_ns) {
    Raise(FaultCode::kCoordinatorHeartbeatLost, Seconds(now_ns - link_.last_heartbeat_ns));
  } else if (now_ns > link_.setpoint_deadline_ns) {
    // A settle's deadline is its end (BeginSettle); the hold it put off is applied.
    if (loop_.settling) {
      EnterHold(StateEvent::kHold, FaultCode::kNone, kNoDetail);
    } else {
      Raise(FaultCode::kSetpointTimeout, Seconds(now_ns - link_.last_setpoint_ns));
    }
  } else if (record_.measurements_valid && record_.tension_n < config_.tension_min_n) {
    Raise(FaultCode::kSlackCable, record_.tension_n);
  } else if (record_.measurements_valid && record_.tension_n > config_.tension_max_n) {
    Raise(FaultCode::kOverTension, record_.tension_n);
  } else if (record_.measurements_valid && !record_.estimate_valid) {
    Raise(FaultCode::kInvalidModelInput, static_cast<float>(static_cast<int>(record_.model_status)));
  } else if (record_.measured_length_m < config_.length_min_m || record_.measured_length_m > config_.length_max_m) {
    // Operational, the length is this cycle's reading (a failed encoder read faulted the winch in Measure),
    // also while a lost gauge leaves the measurements invalid.
    Raise(FaultCode::kEncoderFault, record_.measured_length_m);
  }
}

// A bus-off is counted wherever it happens, and operational it holds the winch in the cycle it is seen,
// before Control commands the drum. Bus off, the winch hears no coordinator and nobody hears it (so no start
// command comes while it lasts, and ApplyRequestedState refuses one that would); the controller rejoins by
// itself (ISO 11898-1: after 128 occurrences of 11 recessive bits; SocketCAN: restart-ms), and the hold
// lasts until the coordinator's start command, which resynchronises to the drum (EnterOperational).
// kStopped (not started, or the interface down) is not a fault confinement state: it leaves the tracked
// state as it was (the heartbeat timeouts on both sides cover a controller that stopped).
[[gnu::noinline, gnu::cold]] void WinchController::TrackBusState(hal::CanBusState bus, std::int64_t now_ns) {
  if (bus == hal::CanBusState::kStopped) return;
  const bool was_bus_off = bus_.state == hal::CanBusState::kBusOff;
  bus_.state = bus;
  const bool degraded = bus == hal::CanBusState::kErrorWarning || bus == hal::CanBusState::kErrorPassive;
  bus_.warnings = degraded ? warning::kCanErrorWarning : 0;
  record_.warnings = static_cast<std::uint8_t>((record_.warnings & ~warning::kCanErrorWarning) | bus_.warnings);
  if (bus == hal::CanBusState::kBusOff) {
    ++counters_.bus_off_events;
    bus_.bus_off_since_ns = now_ns;
    if (status_.state == WinchState::kOperational)
      Raise(FaultCode::kBusOff, static_cast<float>(counters_.bus_off_events));
  } else if (was_bus_off) {
    // Back on the bus: what could not be sent while it was off. The report says how long (detail, in s)
    // and whether the winch still holds for it; the heartbeat with the new count goes out this cycle.
    ReportFault(FaultCode::kBusOff, status_.fault == FaultCode::kBusOff, Seconds(now_ns - bus_.bus_off_since_ns));
    out_.next_heartbeat_ns = now_ns;
  }
}

void WinchController::Control(std::int64_t now_ns) {
  if (status_.state != WinchState::kOperational) {
    loop_.previous_target_valid = false;
    // Stopped before the loop took a written EA0 or fallback: no length is commanded, so at once.
    if (loop_.written_change != 0) {
      loop_.written_change = 0;
      ApplyModel();
    }
    return;
  }
  // The drum command acts over the coming period, so the reference is taken one period ahead: the drum
  // is told to be at target(t + dt) at t + dt (the setpoints are known 1-2 exchange periods ahead).
  CableSetpoint setpoint{loop_.reference.length_m(), 0.0f};
  bool stale = false;
  const bool have_setpoint = loop_.interpolator.Sample(now_ns + timing_.control_period_ns, setpoint, stale);
  if (stale) record_.warnings |= warning::kSetpointStale;
  record_.setpoint_length_m = setpoint.unstrained_length_m;
  float target = setpoint.unstrained_length_m;
  if (have_setpoint && !CorrectedTarget(setpoint, target)) return;
  record_.target_length_m = target;
  CommandDrum(target);
}

// The coordinator computed its length at the planned tbx. The feedback correction (feedback_correction.h:
// the cable-state estimator) says which tbx the cable really carries, and the length is corrected for it:
// L0 = L0_sp + L0(tbx_used, B^) - L0(tbx_planned, B^), (31) at the geometry the forward model sees. The
// difference comes from dL0/dtbx at the midpoint (one evaluation, cable/length_sensitivity.h); where its
// error estimate exceeds kCorrectionToleranceM (a sagging cable far from its planned tension), from two
// full evaluations.
bool WinchController::CorrectedTarget(const CableSetpoint& setpoint, float& target_m) {
  const float planned = setpoint.planned_horizontal_force_n;
  const float measured = record_.horizontal_force_n;
  float used = planned;
  cable::Status ms = cable::Status::kOk;
  if (model_.feedback_use != FeedbackUse::kPlannedTension) {
    // The low-pass part is updated once per exchange cycle (the cycle that answers a Sync): at its 0.2 Hz
    // that is 1000 times its bandwidth, and the cycles between pay only for the direct part.
    const float error = measured - planned;
    if (link_.feedback_due) {
      loop_.estimator_state = UpdateEstimator(error, model_.estimator, loop_.estimator_state);
      if (loop_.written_change != 0) TakeWrittenChange(planned, error);
    }
    used = UsedHorizontalForce(planned, error, model_.estimator, loop_.estimator_state);
    cable::LengthChange<float> change{0.0f, 0.0f};
    ms = cable::UnstrainedLengthChange(planned, used, record_.estimated_end, model_.cable, model_.order, &change);
    if (ms == cable::Status::kOk && change.error_estimate_m <= kCorrectionToleranceM) {
      target_m += change.change_m;
    } else if (ms == cable::Status::kOk) {
      ms = ExactLengthChange(planned, used, target_m);
    }
  } else {
    cable::CableEvaluation<float> at_used;  // written on kOk only
    ms = cable::Evaluate(used, record_.estimated_end, model_.cable, model_.order, &at_used);
    if (ms == cable::Status::kOk) {
      record_.nu = at_used.nu;
      record_.eta = at_used.eta;
    }
  }
  if (ms != cable::Status::kOk) {
    record_.model_status = ms;
    Raise(FaultCode::kInvalidModelInput, static_cast<float>(static_cast<int>(ms)));
    return false;
  }
  if (record_.nu > config_.nu_limit) record_.warnings |= warning::kNuAboveLimit;
  if (record_.eta > config_.eta_limit) record_.warnings |= warning::kEtaAboveLimit;
  target_m = Clamp(target_m, config_.length_min_m, config_.length_max_m);
  return true;
}

void WinchController::CommandDrum(float target_m) {
  const float dt_s = timing_.dt_s;
  const float target_velocity = loop_.previous_target_valid ? (target_m - loop_.previous_target_length_m) / dt_s : 0.0f;
  loop_.previous_target_length_m = target_m;
  loop_.previous_target_valid = true;
  // Where the drum should be now (the reference of the previous cycle) against where it is.
  const float following_error_m = loop_.reference.length_m() - record_.measured_length_m;
  const MotionLimits limits{config_.velocity_limit_m_per_s, config_.acceleration_limit_m_per_s2};
  if (loop_.reference.Step(target_m, target_velocity, limits, dt_s)) record_.warnings |= warning::kMotionLimited;
  record_.reference_length_m = loop_.reference.length_m();
  record_.reference_velocity_m_per_s = loop_.reference.velocity_m_per_s();

  if (std::fabs(following_error_m) > config_.following_error_max_m) {
    Raise(FaultCode::kFollowingError, following_error_m);
    return;
  }
  // Position loop with velocity feedforward, at the drum: paying out (L0 growing) is positive.
  const float velocity_m_per_s = loop_.reference.velocity_m_per_s() + config_.position_gain_per_s * following_error_m;
  const float drum_velocity = velocity_m_per_s / config_.drum_radius_m;
  record_.drum_velocity_rad_per_s = drum_velocity;
  const Status ds = hal_.drum.CommandVelocity(drum_velocity);
  if (ds != Status::kOk && ds != Status::kOutOfRange) Raise(FaultCode::kDriveFault, drum_velocity);
}

// Out of line: the rare path (a sagging cable far from its planned tension) would cost the cycle spills.
[[gnu::noinline]] cable::Status WinchController::ExactLengthChange(float planned_n, float used_n,
                                                                   float& target_m) const {
  cable::CableEvaluation<float> at_used;  // written on kOk only
  cable::CableEvaluation<float> at_planned;
  cable::Status ms = cable::Evaluate(used_n, record_.estimated_end, model_.cable, model_.order, &at_used);
  if (ms == cable::Status::kOk)
    ms = cable::Evaluate(planned_n, record_.estimated_end, model_.cable, model_.order, &at_planned);
  if (ms == cable::Status::kOk) target_m += at_used.unstrained_length_m - at_planned.unstrained_length_m;
  return ms;
}

// An EA0 written while the correction is in force enters without a step in the target length. The
// correction L0(used, B^) - L0(planned, B^) depends on EA0 through L0 and through B^ (the forward model
// places B with it), so the estimator's state is moved by the tbx that makes this cycle's correction with
// the new EA0 equal to the one with the old. From there the loop runs with the new EA0 and reaches its
// correction at the estimator's own rate, as it does after a start (docs/winch_firmware.md, "Parameters").
// Where either model fails the new one is taken as it is: the cycle's own model check then holds the winch.
[[gnu::noinline, gnu::cold]] void WinchController::TakeWrittenChange(float planned_n, float error_n) {
  const std::uint8_t written = loop_.written_change;
  loop_.written_change = written & kPriming;
  if (written & kPriming) Prime(error_n);
  if (written & kStiffnessWritten) TakeWrittenStiffness(planned_n, error_n);
  if (written & kFallbackWritten) TakeFallback(error_n);
}

// With feedback_damping_gain g > 1 the estimator's step response 1 - e^-s (1 + g s) first goes the wrong way
// (to 1 - g e^(1/g - 1) at s = 1 - 1/g: -1.6 for g = 6), so an error present at the start (a carried mass
// off its plan, which puts the platform off its target before the first move) is first made worse. The
// start's first kPrimingExchanges exchanges instead only average the error, the correction held at the plan;
// then the state is set to what that mean would have left after a long wait with the output still 0: x = w
// (1 - d) e, x2 = (g - 1) / g x. From there the output rises without a step and without a dip,
// e (1 - (1 - alpha)^k) after k exchanges, and the estimator goes on as always. g <= 1 has no dip and is
// not primed.
void WinchController::Prime(float error_n) {
  const float k = static_cast<float>(++loop_.primed_exchanges);
  loop_.priming_mean_n += (error_n - loop_.priming_mean_n) / k;
  EstimatorState primed;
  if (loop_.primed_exchanges >= kPrimingExchanges) {
    const EstimatorGains& gains = model_.estimator;
    primed.filtered_n = gains.filtered * loop_.priming_mean_n;
    primed.second_n = primed.filtered_n * ((gains.damping - 1.0f) / gains.damping);
    primed.used_n = 0.0f;
    loop_.written_change &= static_cast<std::uint8_t>(~kPriming);
  }
  loop_.estimator_state = primed;
}

void WinchController::TakeWrittenStiffness(float planned_n, float error_n) {
  const float used_n = UsedHorizontalForce(planned_n, error_n, model_.estimator, loop_.estimator_state);
  float before_m = 0.0f;
  const bool have_before = Correction(planned_n, used_n, before_m) == cable::Status::kOk;
  model_.cable = CableOf(config_);
  SensorFrontEnd::EstimateCable(model_.cable, record_);
  float matching_n = used_n;
  if (!have_before || !record_.estimate_valid || !MatchingForce(planned_n, before_m, matching_n)) return;
  const float shift_n = matching_n - used_n;
  loop_.estimator_state.filtered_n += shift_n;
  loop_.estimator_state.second_n += shift_n;
  loop_.estimator_state.used_n += shift_n;
}

// A fallback to planned tension taken while the correction is in force: the gauge is no longer used, and the
// correction already made fades out instead of stepping. This cycle's direct share w d e joins the
// estimator's state, so the tbx used is the same as before it; from here the estimator takes no error
// (w = 0) and its state decays towards the plan at its own rate, e^(-omega t): what is left after 5 / omega
// (4 s at 0.2 Hz) is under 1 % of the correction. The loop keeps evaluating the (vanishing) correction until
// the drum next stops; the next start runs with planned feedback (ApplyModel from config_).
void WinchController::TakeFallback(float error_n) {
  const float direct_n = model_.estimator.direct * error_n;
  loop_.estimator_state.filtered_n += direct_n;
  loop_.estimator_state.second_n += direct_n;
  loop_.estimator_state.used_n += direct_n;
  model_.estimator = MakeEstimatorGains(0.0f, 0.0f, model_.estimator.alpha, model_.estimator.damping);
}

// The tbx at which the model in force gives the correction `correction_m`, from `used_n`. The correction is
// the tbx difference times dL0/dtbx at the midpoint, so scaling the difference by the ratio of the
// corrections converges at the relative change of that slope across the shift: below 1e-4 on a taut cable
// (elastic, nearly constant), a few percent on a sagging one far from its plan (the sag's share goes as
// 1 / tbx^3). Three steps leave at most about 1e-4 of the shift.
bool WinchController::MatchingForce(float planned_n, float correction_m, float& used_n) const {
  if (correction_m == 0.0f) {
    used_n = planned_n;
    return true;
  }
  for (int i = 0; i < 3; ++i) {
    float change_m = 0.0f;
    if (Correction(planned_n, used_n, change_m) != cable::Status::kOk || change_m == 0.0f) return false;
    used_n = planned_n + (used_n - planned_n) * (correction_m / change_m);
  }
  return hal::IsFinite(used_n);
}

// L0(used, B^) - L0(planned, B^) as the control loop computes it (out of the cycle: the loop keeps its own).
[[gnu::noinline]] cable::Status WinchController::Correction(float planned_n, float used_n, float& change_m) const {
  cable::LengthChange<float> change{0.0f, 0.0f};
  const cable::Status ms =
      cable::UnstrainedLengthChange(planned_n, used_n, record_.estimated_end, model_.cable, model_.order, &change);
  change_m = 0.0f;
  if (ms != cable::Status::kOk) return ms;
  if (change.error_estimate_m > kCorrectionToleranceM) return ExactLengthChange(planned_n, used_n, change_m);
  change_m = change.change_m;
  return ms;
}

void WinchController::Publish(std::int64_t now_ns) {
  if (record_.warnings & warning::kModelInvalidMask) ++counters_.warning_cycles;
  out_.warnings_since_feedback |= record_.warnings;
  if (link_.feedback_due) {
    link_.feedback_due = false;
    protocol::WinchFeedback feedback;
    feedback.unstrained_length_m = record_.measured_length_m;
    feedback.tension_n = record_.tension_n;
    feedback.slope_rad = record_.slope_rad;
    feedback.state = status_.state;
    feedback.sequence = static_cast<std::uint8_t>(link_.last_sync_counter & 0x0F);
    feedback.fault_active = status_.fault != FaultCode::kNone;
    feedback.model_valid = ModelValidSinceFeedback();
    if (protocol::Encode(feedback, node_id_, out_.tx_frame) != Status::kInvalidArgument) Send(out_.tx_frame);
    out_.warnings_since_feedback = record_.warnings;  // the next feedback covers from this cycle on
  }
  if (now_ns >= out_.next_heartbeat_ns) {
    out_.next_heartbeat_ns = now_ns + kHeartbeatPeriodNs;
    const hal::DrumActuatorStatus drum = hal_.drum.GetStatus();
    protocol::WinchHeartbeat heartbeat;
    heartbeat.state = status_.state;
    heartbeat.sequence = out_.heartbeat_sequence;
    out_.heartbeat_sequence = protocol::NextSequence<4>(out_.heartbeat_sequence);
    heartbeat.fault_code = status_.fault;
    heartbeat.model_valid = (record_.warnings & warning::kModelInvalidMask) == 0;
    heartbeat.brake_engaged = drum.brake_engaged;
    heartbeat.drive_enabled = drum.enabled;
    heartbeat.can_error_state = static_cast<protocol::CanErrorState>(bus_.state);
    heartbeat.bus_off_count =
        static_cast<std::uint8_t>(counters_.bus_off_events > 0xFF ? 0xFF : counters_.bus_off_events);
    if (protocol::Encode(heartbeat, node_id_, out_.tx_frame) != Status::kInvalidArgument) Send(out_.tx_frame);
  }
}

void WinchController::Transition(StateEvent event) {
  const WinchState to = NextState(status_.state, event);
  if (to != kNoTransition) status_.state = to;
}

void WinchController::EnterPreOperational(StateEvent event) {
  const StopCommand refused = StopDrum(/*disable=*/true);
  Transition(event);
  status_.fault = FaultCode::kNone;
  if (refused != StopCommand::kNone) LatchDriveFault(refused);
}

// ResetNode: the drive is stopped as for pre-operational, and the next Step reloads the configuration. The
// latch is cleared first: the stop commands latch it again if the drive still refuses.
void WinchController::EnterBoot() {
  status_.drive_fault_latched = false;
  const StopCommand refused = StopDrum(/*disable=*/true);
  Transition(StateEvent::kResetNode);
  status_.fault = FaultCode::kNone;
  if (refused != StopCommand::kNone) LatchDriveFault(refused);
}

void WinchController::EnterOperational(std::int64_t now_ns) {
  if (hal_.drum.Enable(true) != Status::kOk || hal_.drum.SetBrake(false) != Status::kOk) {
    EnterFault(FaultCode::kDriveFault, kNoDetail);
    return;
  }
  if (status_.fault != FaultCode::kNone) ReportFault(status_.fault, false, kNoDetail);
  // Resynchronisation: the reference starts where the drum is, at rest, whatever was commanded before a
  // hold or a restart; the first setpoint is approached within the speed and acceleration limits.
  loop_.reference.Reset(record_.measured_length_m);
  loop_.interpolator.Reset();
  link_.setpoint_sequence.Reset();
  loop_.previous_target_valid = false;
  loop_.estimator_state = EstimatorState{};  // the correction starts from the plan and ramps in at the estimator's rate
  loop_.primed_exchanges = 0;
  loop_.priming_mean_n = 0.0f;
  if (model_.estimator.damping > 1.0f && model_.feedback_use != FeedbackUse::kPlannedTension) {
    loop_.written_change |= kPriming;  // taken by the exchange cycles' pending-change test, out of the cycle
  }
  link_.last_setpoint_ns = now_ns;
  link_.setpoint_deadline_ns = now_ns + timing_.setpoint_timeout_ns;
  Transition(StateEvent::kEnterOperational);
  status_.fault = FaultCode::kNone;
}

void WinchController::EnterHold(StateEvent event, FaultCode code, float detail) {
  const StopCommand refused = StopDrum(/*disable=*/false);
  Transition(event);
  status_.fault = code;
  if (code != FaultCode::kNone) {
    fault_counters_.Count(code);
    ReportFault(code, true, detail);
  }
  if (refused != StopCommand::kNone) LatchDriveFault(refused);
}

// The coordinator's settle_and_hold (its trajectory's end, at rest) does not brake at the instantaneous
// target: under feedback that carries the direct share of this cycle's gauge noise (d e,
// feedback_correction.h), and the drum would be braked at one noise sample. It first moves the drum to the low-passed
// target of the setpoint in force, the estimator's error whole,
//   L0 = L0_sp + L0(planned + w e_hat, B^) - L0(planned, B^),   w e_hat = used (w d + w (1 - d)) / (w (1 - d)),
// the length the loop settles to at rest without the noise, and brakes once the reference has reached it and
// the position loop has closed on it. Moving, the drum stops at the setpoint in force: a creeping drum (its
// stopping distance within kSettleMoveMaxM) stops there under control. The settle's end is the setpoint
// deadline, so the cycle pays for none of it: planned feedback with the target frozen as the setpoint,
// setpoints ignored, and every check of the operational state in force (a fault or a plain hold command brakes
// at once, as always). False, and the hold brakes at once: planned feedback or no filtered share, the model refusing,
// a move above kSettleMoveMaxM, or a settle longer than kSettleMaxS.
[[gnu::noinline, gnu::cold]] bool WinchController::BeginSettle(std::int64_t now_ns) {
  const EstimatorGains& gains = model_.estimator;
  if (model_.feedback_use == FeedbackUse::kPlannedTension || !(gains.filtered > 0.0f)) return false;
  CableSetpoint setpoint{0.0f, 0.0f};
  bool stale = false;
  if (!loop_.interpolator.Sample(now_ns + timing_.control_period_ns, setpoint, stale)) return false;
  const float planned_n = setpoint.planned_horizontal_force_n;
  const float whole_n = loop_.estimator_state.used_n * ((gains.direct + gains.filtered) / gains.filtered);
  float change_m = 0.0f;
  if (Correction(planned_n, planned_n + whole_n, change_m) != cable::Status::kOk) return false;
  const float target_m = Clamp(setpoint.unstrained_length_m + change_m, config_.length_min_m, config_.length_max_m);
  const float a = config_.acceleration_limit_m_per_s2;
  const float speed = std::fabs(loop_.reference.velocity_m_per_s());
  const float move_m = std::fabs(target_m - loop_.reference.length_m()) + speed * speed / (2.0f * a);
  if (!(move_m <= kSettleMoveMaxM)) return false;
  // The reference stops (|v| / a), covers the move at the acceleration limit (2 sqrt(move / a)), and the
  // position loop closes on it (kSettleTimeConstants / gain).
  const float settle_s = speed / a + 2.0f * std::sqrt(move_m / a) + kSettleTimeConstants / config_.position_gain_per_s;
  if (!(settle_s <= kSettleMaxS)) return false;  // also an infinite one (a zero gain): end_ns stays in range
  const std::int64_t end_ns = now_ns + static_cast<std::int64_t>(settle_s * 1e9f);
  loop_.interpolator.Reset();
  loop_.interpolator.Push(CableSetpoint{target_m, planned_n}, end_ns, now_ns);  // held, not stale, to the end
  loop_.previous_target_valid = false;  // no feedforward speed from the step to the frozen target
  loop_.settling = true;
  model_.feedback_use = FeedbackUse::kPlannedTension;
  link_.setpoint_deadline_ns = end_ns;
  return true;
}

// Every fault code that comes here is of the fault class; in fault already, the state stays and the new
// cause is the one reported (a reset refused for the configuration).
void WinchController::EnterFault(FaultCode code, float detail) {
  const StopCommand refused = StopDrum(/*disable=*/true);
  Transition(StateEvent::kFault);
  status_.fault = code;
  fault_counters_.Count(code);
  ReportFault(code, true, detail);
  if (refused != StopCommand::kNone) LatchDriveFault(refused);
}

// Speed 0 first (kFailedPrecondition: the drive is already off or braked, nothing drives the drum), then
// the brake, then for a fault the power stage. Every command is tried even after a refusal: a drive that
// will not brake may still switch off.
[[gnu::noinline]] StopCommand WinchController::StopDrum(bool disable) {
  // A settle's planned feedback, or a fallback's fading correction: stopped, the configuration's feedback.
  if (loop_.settling || model_.feedback_use != config_.feedback_use) {
    loop_.settling = false;
    model_.feedback_use = config_.feedback_use;
  }
  StopCommand refused = StopCommand::kNone;
  const Status vs = hal_.drum.CommandVelocity(0.0f);
  if (vs != Status::kOk && vs != Status::kFailedPrecondition) refused = StopCommand::kZeroSpeed;
  if (hal_.drum.SetBrake(true) != Status::kOk && refused == StopCommand::kNone) refused = StopCommand::kBrake;
  if (disable && hal_.drum.Enable(false) != Status::kOk && refused == StopCommand::kNone)
    refused = StopCommand::kDisable;
  return refused;
}

// The drum may still be free to turn: fault kDriveFault (detail = the refused StopCommand), reported at
// once and in every heartbeat, and kept until the node restarts (ResetFault is refused while it stands; a
// ResetNode tries the stop commands again in its boot).
[[gnu::noinline]] void WinchController::LatchDriveFault(StopCommand refused) {
  status_.drive_fault_latched = true;
  // From hold the power stage is still on: the fault state's drive off is tried too (a refusal of that
  // is the same fault, reported below).
  (void)hal_.drum.Enable(false);
  Transition(EventOf(FaultCode::kDriveFault));
  status_.fault = FaultCode::kDriveFault;
  fault_counters_.Count(FaultCode::kDriveFault);
  ReportFault(FaultCode::kDriveFault, true, static_cast<float>(static_cast<int>(refused)));
}

[[gnu::noinline, gnu::cold]] void WinchController::Raise(FaultCode code, float detail) {
  if (IsTensionGaugeFault(code) && GoOnWithoutGauge(code == FaultCode::kTensionSensorStale ? detail : kNoDetail)) {
    return;
  }
  // No transition (a hold fault when already stopped, anything in fault): the first cause stays reported.
  const StateEvent event = EventOf(code);
  const WinchState to = NextState(status_.state, event);
  if (to == WinchState::kHold) {
    EnterHold(event, code, detail);
  } else if (to == WinchState::kFault) {
    EnterFault(code, detail);
  }
}

// A tension gauge that stopped delivering readings (silent past sensor_timeout_s, a reading not finite, a
// sensor error: IsTensionGaugeFault), where the configuration says to go on (gauge_loss_fallback 1):
// operational or in hold, the winch takes planned tension as the coordinator's written fallback does (config_
// at once; with the correction in force, at the next exchange cycle without a step), reports
// tension_gauge_lost once (detail: the silence's age in s; NaN for a reading not finite or a sensor error), and
// from then on those are no faults until the node restarts (SensorFrontEnd::Read): the measurements are
// invalid while they last, and the slack and over-tension checks have no reading to check: the coordinator
// that set the key watches that cable's tension through the statics. A reading in range is used again; a
// finite one out of its range is still the fault.
bool WinchController::GoOnWithoutGauge(float stale_s) {
  if (config_.gauge_loss_fallback == 0.0f) return false;
  if (status_.state != WinchState::kOperational && status_.state != WinchState::kHold) return false;
  status_.tension_gauge_lost = true;
  config_.feedback_use = FeedbackUse::kPlannedTension;
  TakeWrittenParameter(ParameterKey::kFeedbackUse);
  fault_counters_.Count(FaultCode::kTensionGaugeLost);
  ReportFault(FaultCode::kTensionGaugeLost, true, stale_s);
  return true;
}

void WinchController::ReportFault(FaultCode code, bool active, float detail) {
  protocol::FaultReport report;
  report.fault_code = code;
  report.state = status_.state;
  report.active = active;
  report.sequence = out_.fault_report_sequence;
  out_.fault_report_sequence = protocol::NextSequence<4>(out_.fault_report_sequence);
  report.detail = detail;
  if (protocol::Encode(report, node_id_, out_.tx_frame) != Status::kInvalidArgument) Send(out_.tx_frame);
}

void WinchController::Send(const hal::CanFrame& frame) {
  if (hal_.can.Send(frame) != Status::kOk) ++counters_.send_failures;
}

}  // namespace cdpr::winch
