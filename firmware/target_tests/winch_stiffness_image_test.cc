// The writes the coordinator makes while the winch runs, on the Cortex-M4F under QEMU: the calibrated EA0,
// then the fallback to planned tension (feedback_use 0). The coordinator script starts the winch, holds the
// length with a plan 15 % below the measured tbx (so the feedback correction is some millimetres), writes a
// 13 % lower EA0 once the estimator has settled, then the fallback, commits while operational (refused),
// holds, and commits again. A drum model turns at the commanded speed (1 ms speed-loop lag).
// Passes (exit 0) when each write is answered ok with its value and the loop takes it within an exchange
// period without a step in the target (the cycle that takes it commands what the loop would have, within the
// float rounding; no later step above the estimator's alpha of the change); when the correction settles at
// the new EA0's (the ratio of the two corrections is the ratio of the stiffnesses: the cable is taut, nu
// 0.005), then after the fallback fades to the plan (1e-4 of it left after 250 exchanges: (1 - alpha)^250 =
// 5e-6); when the commit is refused while operational and taken in hold; and when storage holds both values
// after a power cycle. It prints the figures and the instructions of the cycles that take the writes.
#include <cmath>
#include <cstdint>

#include "board/console.h"
#include "board/hal_backend.h"
#include "protocol/frames.h"
#include "winch/feedback_correction.h"
#include "winch/winch_controller.h"
#include "winch_image_rig.h"

namespace cdpr::target_tests {
namespace {

using protocol::ParameterCommand;
using protocol::ParameterKey;
using protocol::ParameterStatus;
using protocol::StateCommandCode;
using winch::WinchState;

constexpr std::uint8_t kNode = 1;
constexpr float kTension = 1500.0f;
constexpr float kSlope = -0.45f;
constexpr float kLength = 10.0f;
constexpr float kCalibratedStiffnessN = 250000.0f;
constexpr float kBandwidthHz = 2.0f;  // the estimator settles in 2 s (e^-25 of a change left)
constexpr int kStartCycle = 10;
constexpr int kMotionStart = 12;
constexpr int kWriteCycle = 2501;  // between two Syncs: taken at the next one
constexpr int kWindowEnd = kWriteCycle + 400;
constexpr int kFallbackCycle = 4001;  // 375 exchanges after the EA0: settled (e^-19 of its change left)
constexpr int kOperationalCommitCycle = 5001;
constexpr int kHoldCycle = 5010;
constexpr int kCommitCycle = 5020;
constexpr int kEndCycle = 5030;
// Two float targets near 10 m that agree in exact arithmetic differ by at most their rounding, 2 ulp.
constexpr float kRoundingM = 2e-6f;

winch::WinchConfig ImageConfig() {
  winch::WinchConfig c;
  c.node_id = kNode;
  c.feedback_bandwidth_hz = kBandwidthHz;
  return c;
}

const winch::WinchConfig g_config = ImageConfig();
WinchImageRig g_rig{g_config};
winch::WinchController g_controller{g_rig.Hal(), g_config};

struct Results {
  ParameterStatus write_status = ParameterStatus::kBadCommand;
  float write_value = 0.0f;
  ParameterStatus fallback_status = ParameterStatus::kBadCommand;
  float fallback_value = -1.0f;
  int fallback_taken_cycle = -1;
  std::uint32_t fallback_insns = 0;
  float fallback_step_m = 1.0f;
  float fallback_largest_step_m = 0.0f;
  float correction_faded_m = 1.0f;
  ParameterStatus operational_commit = ParameterStatus::kOk;
  ParameterStatus hold_commit = ParameterStatus::kBadCommand;
  int taken_cycle = -1;
  std::uint32_t taken_insns = 0;
  float taken_step_m = 1.0f;
  float largest_step_m = 0.0f;
  float correction_before_m = 0.0f;
  float correction_after_m = 0.0f;
  bool left_operational = false;
};
Results g_results;

void Send(const hal::CanFrame& frame) { g_rig.can.Inject(frame); }

void SendParameter(ParameterCommand command, float value, ParameterKey key = ParameterKey::kCableAxialStiffnessN) {
  protocol::ParameterRequest request;
  request.command = command;
  request.key = command == ParameterCommand::kWrite ? key : ParameterKey::kNone;
  request.value = value;
  hal::CanFrame frame;
  if (protocol::Encode(request, kNode, frame) == hal::Status::kOk) Send(frame);
}

void SendCommand(StateCommandCode code) {
  protocol::StateCommand command;
  command.command = code;
  command.target_node = kNode;
  hal::CanFrame frame;
  if (protocol::Encode(command, frame) == hal::Status::kOk) Send(frame);
}

void Coordinator(int cycle, std::uint8_t& sync_counter, std::uint8_t& heartbeat_sequence) {
  hal::CanFrame frame;
  if (cycle % 100 == 1) {
    protocol::CoordinatorHeartbeat hb;
    hb.state = protocol::CoordinatorState::kRunning;
    hb.sequence = heartbeat_sequence;
    heartbeat_sequence = protocol::NextSequence<4>(heartbeat_sequence);
    if (protocol::Encode(hb, frame) == hal::Status::kOk) Send(frame);
  }
  if (cycle == kStartCycle) SendCommand(StateCommandCode::kEnterOperational);
  if (cycle == kHoldCycle) SendCommand(StateCommandCode::kHold);
  if (cycle == kWriteCycle) SendParameter(ParameterCommand::kWrite, kCalibratedStiffnessN);
  if (cycle == kFallbackCycle) SendParameter(ParameterCommand::kWrite, 0.0f, ParameterKey::kFeedbackUse);
  if (cycle == kOperationalCommitCycle || cycle == kCommitCycle) SendParameter(ParameterCommand::kCommit, 0.0f);
  if (cycle >= kMotionStart && (cycle - kMotionStart) % 4 == 0) {
    protocol::Sync sync;
    sync.counter = sync_counter;
    if (protocol::Encode(sync, frame) == hal::Status::kOk) Send(frame);
    protocol::WinchSetpoint setpoint;
    setpoint.unstrained_length_m = kLength;
    setpoint.horizontal_tension_n = 0.85f * kTension * std::cos(kSlope);
    setpoint.sequence = sync_counter;
    if (protocol::Encode(setpoint, kNode, frame) == hal::Status::kOk) Send(frame);
    sync_counter = static_cast<std::uint8_t>(sync_counter + 1);
  }
}

void TakeResponses(int cycle) {
  hal::CanFrame frame;
  protocol::AnyMessage m;
  while (g_rig.can.TakeSent(frame)) {
    if (protocol::DecodeAny(frame, m) != hal::Status::kOk || m.kind != protocol::MessageKind::kParameterResponse) {
      continue;
    }
    const protocol::ParameterResponse& r = m.as.parameter_response;
    if (r.command == ParameterCommand::kWrite && r.key == ParameterKey::kFeedbackUse) {
      g_results.fallback_status = r.status;
      g_results.fallback_value = r.value;
    } else if (r.command == ParameterCommand::kWrite) {
      g_results.write_status = r.status;
      g_results.write_value = r.value;
    } else if (cycle == kOperationalCommitCycle) {
      g_results.operational_commit = r.status;
    } else {
      g_results.hold_commit = r.status;
    }
  }
}

float Correction() {
  const winch::CycleRecord& r = g_controller.last_cycle();
  return r.target_length_m - r.setpoint_length_m;
}

void Observe(int cycle, float previous_target, std::uint32_t insns) {
  const float step = std::fabs(g_controller.last_cycle().target_length_m - previous_target);
  if (cycle == kWriteCycle - 1) g_results.correction_before_m = Correction();
  if (cycle >= kWriteCycle - 100 && cycle <= kWindowEnd && step > g_results.largest_step_m) {
    g_results.largest_step_m = step;
  }
  if (g_results.taken_cycle < 0 && g_controller.axial_stiffness_in_force_n() == kCalibratedStiffnessN) {
    g_results.taken_cycle = cycle;
    g_results.taken_insns = insns;
    g_results.taken_step_m = step;
  }
  if (cycle == kFallbackCycle - 1) g_results.correction_after_m = Correction();
  if (cycle >= kFallbackCycle && cycle < kHoldCycle && step > g_results.fallback_largest_step_m) {
    g_results.fallback_largest_step_m = step;
  }
  if (g_results.fallback_taken_cycle < 0 && g_controller.feedback_weight_in_force() == 0.0f) {
    g_results.fallback_taken_cycle = cycle;
    g_results.fallback_insns = insns;
    g_results.fallback_step_m = step;
  }
  if (cycle == kHoldCycle - 1) g_results.correction_faded_m = Correction();
  if (cycle > kMotionStart + 40 && cycle < kHoldCycle && g_controller.state() != WinchState::kOperational) {
    g_results.left_operational = true;
  }
}

void PutMicrometres(float metres) { board::PutUnsigned(static_cast<std::uint64_t>(std::fabs(metres) * 1e6f + 0.5f)); }

void PrintResults() {
  board::PutString("winch_stiffness_image: write=");
  board::PutString(protocol::Name(g_results.write_status));
  board::PutString(" taken_after_cycles=");
  board::PutSigned(g_results.taken_cycle - kWriteCycle);
  board::PutString(" taken_step_um=");
  PutMicrometres(g_results.taken_step_m);
  board::PutString(" largest_step_um=");
  PutMicrometres(g_results.largest_step_m);
  board::PutString(" correction_um before=");
  PutMicrometres(g_results.correction_before_m);
  board::PutString(" after=");
  PutMicrometres(g_results.correction_after_m);
  board::PutString("\nwinch_stiffness_image: fallback=");
  board::PutString(protocol::Name(g_results.fallback_status));
  board::PutString(" taken_after_cycles=");
  board::PutSigned(g_results.fallback_taken_cycle - kFallbackCycle);
  board::PutString(" taken_step_um=");
  PutMicrometres(g_results.fallback_step_m);
  board::PutString(" largest_step_um=");
  PutMicrometres(g_results.fallback_largest_step_m);
  board::PutString(" correction_um at_hold=");
  PutMicrometres(g_results.correction_faded_m);
  board::PutString("\nwinch_stiffness_image: commit operational=");
  board::PutString(protocol::Name(g_results.operational_commit));
  board::PutString(" hold=");
  board::PutString(protocol::Name(g_results.hold_commit));
  board::PutString("\nea0_write_cycle_insns=");
  board::PutUnsigned(g_results.taken_insns);
  board::PutString(" fallback_cycle_insns=");
  board::PutUnsigned(g_results.fallback_insns);
  board::PutString(" (resolution 40)\n");
}

// 0 when every check passed, else the first failed check's number.
int Verdict() {
  if (g_results.left_operational) return 1;
  if (g_results.write_status != ParameterStatus::kOk || g_results.write_value != kCalibratedStiffnessN) return 2;
  if (g_results.taken_cycle < kWriteCycle || g_results.taken_cycle > kWriteCycle + 4) return 3;
  if (g_results.taken_step_m > kRoundingM) return 4;
  const float full_change = g_results.correction_after_m - g_results.correction_before_m;
  const float alpha = winch::EstimatorGain(kBandwidthHz, 0.004f);
  if (g_results.largest_step_m > alpha * std::fabs(full_change) + kRoundingM) return 5;
  const float ratio = g_results.correction_after_m / g_results.correction_before_m;
  if (std::fabs(ratio - g_config.axial_stiffness_n / kCalibratedStiffnessN) > 2e-3f) return 6;
  if (g_results.operational_commit != ParameterStatus::kWrongState) return 7;
  if (g_results.hold_commit != ParameterStatus::kOk) return 8;
  g_rig.storage.PowerCycle();
  float stored = 0.0f;
  if (g_rig.storage.Read(static_cast<std::uint16_t>(ParameterKey::kCableAxialStiffnessN), stored) != hal::Status::kOk ||
      stored != kCalibratedStiffnessN) {
    return 9;
  }
  if (g_results.fallback_status != ParameterStatus::kOk || g_results.fallback_value != 0.0f) return 12;
  if (g_results.fallback_taken_cycle < kFallbackCycle || g_results.fallback_taken_cycle > kFallbackCycle + 4) return 13;
  if (g_results.fallback_step_m > kRoundingM) return 14;
  const float correction = std::fabs(g_results.correction_after_m);
  if (g_results.fallback_largest_step_m > alpha * correction + kRoundingM) return 15;
  if (std::fabs(g_results.correction_faded_m) > 1e-4f * correction + kRoundingM) return 16;
  if (g_rig.storage.Read(static_cast<std::uint16_t>(ParameterKey::kFeedbackUse), stored) != hal::Status::kOk ||
      stored != 0.0f) {
    return 17;
  }
  return 0;
}

int Run() {
  const float dt_s = static_cast<float>(g_controller.control_period_ns()) * 1e-9f;
  g_rig.SetLength(kLength);
  if (g_rig.tick.Start(g_controller.control_period_ns()) != hal::Status::kOk) return 10;
  std::uint8_t sync_counter = 0;
  std::uint8_t heartbeat_sequence = 0;
  hal::Tick tick;
  for (int cycle = 0; cycle <= kEndCycle; ++cycle) {
    if (g_rig.tick.Wait(tick) != hal::Status::kOk) return 11;
    g_rig.Advance(dt_s, kTension, kSlope);
    Coordinator(cycle, sync_counter, heartbeat_sequence);
    const float previous_target = g_controller.last_cycle().target_length_m;
    const std::uint32_t insns = g_rig.CountedStep(g_controller, tick);
    TakeResponses(cycle);
    Observe(cycle, previous_target, insns);
  }
  PrintResults();
  const int verdict = Verdict();
  board::PutString("winch_stiffness_image: verdict=");
  board::PutSigned(verdict);
  board::PutString("\n");
  return verdict;
}

}  // namespace
}  // namespace cdpr::target_tests

int main() { return cdpr::target_tests::Run(); }
