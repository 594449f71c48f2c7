// The per-winch controller: one object, one Step() per control tick, every dependency a HAL interface.
//
//   cdpr::winch::WinchHal hal{clock, can, drum, encoder, tension, slope, storage, &watchdog};
//   cdpr::winch::WinchController controller(hal, cdpr::winch::WinchConfig{});
//   tick.Start(controller.control_period_ns());
//   while (tick.Wait(t) == cdpr::hal::Status::kOk) controller.Step(t);
//
// Per cycle: read the encoder, tension and slope sensors; run the forward model (cable end and tbx from
// the measurements); take the frames of the cycle (Sync, setpoint, parameters, coordinator heartbeat; a
// state command is only requested); apply the requested state through the one transition table
// (state_machine.h); supervise; in operation interpolate the setpoints, correct the target length
// for the feedback tension with the cable model, limit it in speed and acceleration and command the drum
// speed; answer each Sync with feedback, send heartbeats and fault reports. docs/winch_firmware.md.
#pragma once

#include <cstdint>

#include "cable/cable_types.h"
#include "cable/status.h"
#include "hal/cable_sensors.h"
#include "hal/can.h"
#include "hal/clock.h"
#include "hal/drum_actuator.h"
#include "hal/parameter_storage.h"
#include "hal/watchdog.h"
#include "protocol/frames.h"
#include "protocol/sequence.h"
#include "winch/config.h"
#include "winch/cycle_record.h"
#include "winch/fault.h"
#include "winch/feedback_correction.h"
#include "winch/length_reference.h"
#include "winch/parameter_service.h"
#include "winch/sensor_front_end.h"
#include "winch/setpoint.h"
#include "winch/state_machine.h"

namespace cdpr::winch {

using protocol::WinchState;

// The HAL implementations the controller runs on (injected; the controller owns none of them).
struct WinchHal {
  hal::Clock& clock;
  hal::Can& can;
  hal::DrumActuator& drum;
  hal::DrumEncoder& encoder;
  hal::TensionSensor& tension;
  hal::SlopeSensor& slope;
  hal::ParameterStorage& storage;
  hal::Watchdog* watchdog = nullptr;  // optional: started at boot, fed every cycle
};

struct WinchCounters {
  std::uint32_t cycles = 0;
  std::uint32_t deadline_misses = 0;  // ticks the caller reported missed (Step(const Tick&))
  std::uint32_t setpoints_accepted = 0;
  std::uint32_t setpoints_ignored = 0;  // not operational
  std::uint32_t setpoints_lost = 0;     // sequence gaps
  std::uint32_t setpoints_duplicated = 0;
  std::uint32_t commands_rejected = 0;   // not allowed in the current state, or unknown
  std::uint32_t heartbeats_lost = 0;     // coordinator heartbeat sequence gaps
  std::uint32_t frames_undecodable = 0;  // accepted by the filters but not a valid protocol frame
  std::uint32_t send_failures = 0;
  std::uint32_t parameter_writes_rejected = 0;
  std::uint32_t warning_cycles = 0;   // cycles with any model-validity warning
  std::uint32_t filter_failures = 0;  // the CAN controller refused the boot's acceptance filters
  std::uint32_t bus_off_events = 0;   // times the CAN controller went bus off (in any state)
};

// The stop command a drive refused on the way into pre-operational, hold or fault (the detail of the
// kDriveFault report it latches).
enum class StopCommand : std::uint8_t { kNone = 0, kZeroSpeed = 1, kBrake = 2, kDisable = 3 };

class WinchController {
 public:
  // `defaults` is the configuration for every parameter parameter storage does not hold.
  WinchController(const WinchHal& hal, const WinchConfig& defaults);

  WinchController(const WinchController&) = delete;
  WinchController& operator=(const WinchController&) = delete;

  // One control cycle at the HAL clock's time.
  void Step();
  // The same, counting the ticks the caller's ControlTick reports missed.
  void Step(const hal::Tick& tick);

  WinchState state() const { return status_.state; }
  FaultCode fault() const { return status_.fault; }  // kNone unless in hold or fault because of one
  bool drive_fault_latched() const { return status_.drive_fault_latched; }
  // The tension gauge stopped delivering and the winch went on with planned tension (gauge_loss_fallback).
  bool tension_gauge_lost() const { return status_.tension_gauge_lost; }
  // Operational, a settle_and_hold waiting for the drum to reach the low-passed target (BeginSettle).
  bool settling() const { return loop_.settling; }
  const WinchConfig& config() const { return config_; }
  // The EA0 the cable model runs with: config().axial_stiffness_n, except between a write while
  // operational and the exchange cycle that takes it.
  float axial_stiffness_in_force_n() const { return model_.cable.axial_stiffness_n; }
  // The share of the measured tension error the correction takes (feedback_correction.h's w d + w (1 - d)):
  // 0 once a fallback to planned tension is in force, and with planned feedback.
  float feedback_weight_in_force() const {
    return model_.feedback_use == FeedbackUse::kPlannedTension ? 0.0f
                                                               : model_.estimator.direct + model_.estimator.filtered;
  }
  const CycleRecord& last_cycle() const { return record_; }
  const WinchCounters& counters() const { return counters_; }
  const FaultCounters& fault_counters() const { return fault_counters_; }
  std::uint8_t node_id() const { return node_id_; }
  // The CAN controller's fault confinement state as the last cycle saw it (kStopped is not tracked).
  hal::CanBusState can_bus_state() const { return bus_.state; }
  // The period Step() must be called at (from the configuration loaded at boot).
  std::int64_t control_period_ns() const { return timing_.control_period_ns; }

 private:
  void ApplyTiming();
  void ApplyModel();
  void Boot(std::int64_t now_ns);
  void Measure(std::int64_t now_ns);
  void ReceiveFrames(std::int64_t now_ns);
  void HandleStateCommand(const protocol::StateCommand& command);
  void ApplyRequestedState(std::int64_t now_ns);
  [[nodiscard]] bool ResetFault();
  void HandleSetpoint(const protocol::WinchSetpoint& setpoint, std::int64_t now_ns);
  void HandleParameterRequest(const protocol::ParameterRequest& request);
  [[nodiscard]] ParameterAccess AccessFor(const protocol::ParameterRequest& request) const;
  [[nodiscard]] ParameterStatus StiffnessWriteAccess() const;
  [[nodiscard]] ParameterStatus FeedbackUseWriteAccess(float value) const;
  void TakeWrittenParameter(ParameterKey key);
  // In the exchange cycle after a write while operational: the EA0, then the fallback, each without a step.
  void TakeWrittenChange(float planned_n, float error_n);
  void TakeWrittenStiffness(float planned_n, float error_n);
  void TakeFallback(float error_n);
  // A damped estimator's start (g > 1): the first exchanges' mean error, then the state that rises to it.
  void Prime(float error_n);
  [[nodiscard]] bool GoOnWithoutGauge(float stale_s);
  [[nodiscard]] bool MatchingForce(float planned_n, float correction_m, float& used_n) const;
  [[nodiscard]] cable::Status Correction(float planned_n, float used_n, float& change_m) const;
  void Supervise(std::int64_t now_ns);
  // A change of the CAN controller's fault confinement state: counted, its warning, and the report when
  // it comes back from bus off.
  void TrackBusState(hal::CanBusState bus, std::int64_t now_ns);
  void Control(std::int64_t now_ns);
  // The setpoint's length corrected for the feedback tension (false: the cable model refused, raised).
  [[nodiscard]] bool CorrectedTarget(const CableSetpoint& setpoint, float& target_m);
  // The length reference to `target_m` and the drum's speed command from it.
  void CommandDrum(float target_m);
  void Publish(std::int64_t now_ns);

  // The one writer of the state: where `event` leads from it by the table (state_machine.h); an event
  // the table gives no transition for leaves it.
  void Transition(StateEvent event);
  // Entry actions, each after the transition `event` makes (the drum stopped or started, the fault set).
  void EnterPreOperational(StateEvent event);
  void EnterBoot();
  void EnterOperational(std::int64_t now_ns);
  void EnterHold(StateEvent event, FaultCode code, float detail);
  // settle_and_hold: settle to the low-passed target before the brake (false: brake at once).
  [[nodiscard]] bool BeginSettle(std::int64_t now_ns);
  void EnterFault(FaultCode code, float detail);
  // Hold or fault by the code's class, unless the winch already stopped for as much.
  void Raise(FaultCode code, float detail);
  [[nodiscard]] StopCommand StopDrum(bool disable);
  void LatchDriveFault(StopCommand refused);
  void ReportFault(FaultCode code, bool active, float detail);
  void Send(const hal::CanFrame& frame);
  // target_m += L0(used_n, B^) - L0(planned_n, B^) from two evaluations of (31).
  cable::Status ExactLengthChange(float planned_n, float used_n, float& target_m) const;
  bool ModelValidSinceFeedback() const { return (out_.warnings_since_feedback & warning::kModelInvalidMask) == 0; }

  // Constants of the cycle derived from config_ (ApplyTiming, ApplyModel): float-to-int64 conversions and
  // enum copies done when the configuration changes, not every cycle.
  struct CycleTiming {
    std::int64_t control_period_ns = 0;
    std::int64_t exchange_period_ns = 0;
    std::int64_t setpoint_timeout_ns = 0;
    std::int64_t heartbeat_timeout_ns = 0;
    float dt_s = 0.0f;
  };
  struct ModelInForce {
    cable::CableProperties<float> cable{0.0f, 0.0f};
    cable::SeriesOrder order = cable::SeriesOrder::kThirdOrder;
    FeedbackUse feedback_use = FeedbackUse::kMeasuredTension;
    EstimatorGains estimator{1.0f, 0.0f, 0.0f, 0.0f};  // feedback_correction.h, from the configuration
  };
  // Where the winch is in the state table and why (state_ changes only in Transition).
  struct Supervision {
    WinchState state = WinchState::kBoot;
    FaultCode fault = FaultCode::kNone;
    bool drive_fault_latched = false;  // a stop command was refused: fault until the node restarts
    bool tension_gauge_lost = false;   // gone on without the gauge (gauge_loss_fallback) until the node restarts
    protocol::StateCommandCode requested_command = protocol::StateCommandCode::kNone;  // by this cycle's frames
  };
  // What the coordinator last said and when: the exchange instant, the deadlines of its setpoints and
  // heartbeats, the sequences they are checked against.
  struct CoordinatorLink {
    std::int64_t last_setpoint_ns = 0;
    std::int64_t last_heartbeat_ns = 0;
    // last_*_ns + the timeouts (kept with them: one 64-bit compare per cycle instead of a subtraction too).
    std::int64_t setpoint_deadline_ns = 0;
    std::int64_t heartbeat_deadline_ns = 0;
    std::int64_t last_sync_ns = 0;
    protocol::SequenceTracker<8> setpoint_sequence;
    protocol::SequenceTracker<4> heartbeat_sequence;
    std::uint8_t last_sync_counter = 0;
    bool have_sync = false;
    bool feedback_due = false;
  };
  // The CAN controller's fault confinement state of the last cycle, and since when it is bus off.
  struct BusWatch {
    hal::CanBusState state = hal::CanBusState::kErrorActive;
    std::uint8_t warnings = 0;  // warning::kCanErrorWarning while error-warning or error-passive
    std::int64_t bus_off_since_ns = 0;
  };
  // The control loop's memory between cycles: setpoints, the limited reference, the estimator.
  struct ControlLoop {
    SetpointInterpolator interpolator;
    LengthReference reference;
    EstimatorState estimator_state;  // reset on entering operational
    float previous_target_length_m = 0.0f;
    float priming_mean_n = 0.0f;  // kPriming: the mean tension error of its exchanges so far
    bool previous_target_valid = false;
    // Written while operational, for the loop to take at its next exchange cycle (one test there for all):
    // kStiffnessWritten (config_'s EA0), kFallbackWritten (feedback_use planned), kPriming (a damped
    // estimator's start, over its first exchanges: primed_exchanges of them so far).
    std::uint8_t written_change = 0;
    std::uint8_t primed_exchanges = 0;
    bool settling = false;  // a hold put off until the drum is at the low-passed target
  };
  // What the winch sends: the frame buffers, the heartbeat schedule, the sequences, the warnings since the
  // last feedback.
  struct Outbox {
    // Reused: constructing a frame zeroes its 88 bytes, a byte loop in newlib-nano's memset; the codec's
    // Encode writes only the header and the classic payload.
    hal::CanFrame rx_frame;
    hal::CanFrame tx_frame;
    std::int64_t next_heartbeat_ns = 0;
    std::uint8_t heartbeat_sequence = 0;
    std::uint8_t fault_report_sequence = 0;
    std::uint8_t warnings_since_feedback = 0;
  };

  WinchHal hal_;
  WinchConfig config_;
  Supervision status_;
  std::uint8_t node_id_;
  CycleTiming timing_;
  ModelInForce model_;
  Outbox out_;
  SensorFrontEnd sensors_;
  ParameterService parameters_;
  CycleRecord record_;
  WinchCounters counters_;
  FaultCounters fault_counters_;
  ControlLoop loop_;
  CoordinatorLink link_;
  BusWatch bus_;
};

}  // namespace cdpr::winch
