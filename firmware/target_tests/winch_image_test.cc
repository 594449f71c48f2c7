// The winch controller on the Cortex-M4F under QEMU: SysTick runs the 1 kHz control
// tick; a coordinator script in the image sends heartbeats, a start command, then Sync + setpoint frames
// at 250 Hz for a smooth 1 m length profile, then stops sending setpoints. A drum model turns at the
// commanded speed (1 ms speed-loop lag) and the sensors read a fixed tension and slope.
// Passes (exit 0) when the controller boots, reaches operational, tracks the profile within
// kToleranceM, answers every Sync with feedback, and holds with kSetpointTimeout (reported in a fault
// report frame) within the timeout after the last setpoint, feeding the watchdog every cycle. It prints
// the tracking error, the instructions per control cycle (-icount shift=0: SysTick counts x 40; all,
// plain and exchange cycles) and the stack high-water mark.
#include <cmath>
#include <cstdint>

#include "board/console.h"
#include "board/hal_backend.h"
#include "board/stack_usage.h"
#include "cable/catenary.h"
#include "cable/forward_model.h"
#include "cable/length_sensitivity.h"
#include "drum_plant.h"
#include "hal/testing/fake_cable_sensors.h"
#include "hal/testing/fake_drum.h"
#include "hal/testing/fake_parameter_storage.h"
#include "protocol/frames.h"
#include "winch/slope_tangent.h"
#include "winch/winch_controller.h"

namespace cdpr::target_tests {
namespace {

using protocol::StateCommandCode;
using winch::FaultCode;
using winch::WinchState;

constexpr std::uint8_t kNode = 1;
constexpr float kTwoPi = 6.28318530718f;
constexpr float kToleranceM = 2e-3f;  // |measured L0 - profile|: 0.79 m/s x the 1 ms drive lag, twice
constexpr int kStartCycle = 10;       // the coordinator's start command
constexpr int kMotionStart = 12;      // first setpoint
constexpr int kMotionCycles = 2000;   // 2 s profile
constexpr int kLastSetpointCycle = kMotionStart + kMotionCycles;
constexpr int kEndCycle = kLastSetpointCycle + 100;
constexpr int kTrackFrom = kMotionStart + 40;  // after the start transient
constexpr float kTension = 1500.0f;
constexpr float kSlope = -0.45f;

// 10 m + 0.5 (1 - cos(pi t)) m over 2 s: up to 0.79 m/s and 2.5 m/s^2 (limits 2 m/s, 5 m/s^2).
float ProfileLength(int cycle) {
  if (cycle < kMotionStart) return 10.0f;
  if (cycle > kLastSetpointCycle) cycle = kLastSetpointCycle;
  const float t_s = static_cast<float>(cycle - kMotionStart) * 1e-3f;
  return 10.0f + 0.5f * (1.0f - std::cos(kTwoPi * 0.5f * t_s));
}

winch::WinchConfig ImageConfig() {
  winch::WinchConfig c;
  c.node_id = kNode;
  return c;
}

// Everything static: the RAM the image reports is the whole state (no heap, no stack-allocated objects).
board::SysTickControlTick g_tick;
board::LoopbackCan g_can;
hal::testing::FakeDrumActuator g_drum{100.0f, 200.0f};
hal::testing::FakeDrumEncoder g_encoder;
hal::testing::FakeTensionSensor g_tension;
hal::testing::FakeSlopeSensor g_slope;
hal::testing::FakeParameterStorage<8> g_storage;
board::TickWatchdog g_watchdog;
const winch::WinchConfig g_config = ImageConfig();
const float g_meters_per_count = kTwoPi * g_config.drum_radius_m / g_config.encoder_counts_per_turn;
DrumPlant g_plant{g_config.encoder_counts_per_turn / kTwoPi, 1e-3f};
winch::WinchController g_controller{
    winch::WinchHal{g_tick, g_can, g_drum, g_encoder, g_tension, g_slope, g_storage, &g_watchdog}, g_config};

// Instructions per Step() over a class of cycles.
struct CycleInsns {
  std::uint64_t sum = 0;
  std::uint32_t count = 0;
  std::uint32_t max = 0;
  void Add(std::uint32_t insns) {
    sum += insns;
    ++count;
    if (insns > max) max = insns;
  }
  std::uint64_t mean() const { return count == 0 ? 0 : (sum + count / 2) / count; }
};

struct Results {
  bool reached_operational = false;
  float max_error_m = 0.0f;
  int feedback_frames = 0;
  int syncs_sent = 0;
  int hold_cycle = -1;
  bool fault_report_seen = false;
  CycleInsns all;       // every tracked cycle
  CycleInsns plain;     // no frame received or sent
  CycleInsns exchange;  // Sync + setpoint received, feedback sent
  std::uint32_t deadline_misses = 0;
  bool watchdog_expired = false;
};
Results g_results;

void Send(const hal::CanFrame& frame) { g_can.Inject(frame); }

// Returns the number of frames sent to the winch this cycle.
int Coordinator(int cycle, std::uint8_t& sync_counter, std::uint8_t& heartbeat_sequence) {
  hal::CanFrame frame;
  int frames = 0;
  if (cycle % 100 == 1) {
    protocol::CoordinatorHeartbeat hb;
    hb.state = protocol::CoordinatorState::kRunning;
    hb.sequence = heartbeat_sequence;
    heartbeat_sequence = protocol::NextSequence<4>(heartbeat_sequence);
    if (protocol::Encode(hb, frame) == hal::Status::kOk) Send(frame);
    ++frames;
  }
  if (cycle == kStartCycle) {
    protocol::StateCommand command;
    command.command = StateCommandCode::kEnterOperational;
    command.target_node = kNode;
    if (protocol::Encode(command, frame) == hal::Status::kOk) Send(frame);
    ++frames;
  }
  if (cycle >= kMotionStart && cycle <= kLastSetpointCycle && (cycle - kMotionStart) % 4 == 0) {
    protocol::Sync sync;
    sync.counter = sync_counter;
    if (protocol::Encode(sync, frame) == hal::Status::kOk) Send(frame);
    protocol::WinchSetpoint setpoint;
    setpoint.unstrained_length_m = ProfileLength(cycle + 8);  // for t_(k+2), two exchange periods ahead
    setpoint.horizontal_tension_n = kTension * std::cos(kSlope);
    setpoint.sequence = sync_counter;
    if (protocol::Encode(setpoint, kNode, frame) == hal::Status::kOk) Send(frame);
    sync_counter = static_cast<std::uint8_t>(sync_counter + 1);
    ++g_results.syncs_sent;
    frames += 2;
  }
  return frames;
}

// Returns the number of frames the winch sent.
int DrainSent() {
  hal::CanFrame frame;
  protocol::AnyMessage m;
  int frames = 0;
  while (g_can.TakeSent(frame)) {
    ++frames;
    if (protocol::DecodeAny(frame, m) != hal::Status::kOk) continue;
    if (m.kind == protocol::MessageKind::kWinchFeedback) ++g_results.feedback_frames;
    if (m.kind == protocol::MessageKind::kFaultReport && m.as.fault_report.active &&
        m.as.fault_report.fault_code == FaultCode::kSetpointTimeout) {
      g_results.fault_report_seen = true;
    }
  }
  return frames;
}

void PutMicrometres(float metres) { board::PutUnsigned(static_cast<std::uint64_t>(metres * 1e6f + 0.5f)); }

// Instructions of the model calls one cycle makes, for the breakdown line (each timed over kCalls calls on
// volatile inputs, so none is folded away).
volatile float g_in_tension = kTension;
volatile float g_in_slope = kSlope;
volatile float g_in_length = 10.0f;
volatile float g_sink = 0.0f;

template <typename F>
std::uint32_t InsnsPerCall(F f) {
  constexpr std::uint32_t kCalls = 64;
  const std::uint32_t i0 = board::SysTickControlTick::Interrupts();
  const std::uint32_t c0 = board::SysTickControlTick::CounterNow();
  for (std::uint32_t i = 0; i < kCalls; ++i) f();
  const std::uint32_t c1 = board::SysTickControlTick::CounterNow();
  const std::uint32_t i1 = board::SysTickControlTick::Interrupts();
  return ((i1 - i0) * (g_tick.reload() + 1) + c0 - c1) * 40 / kCalls;
}

void PrintBreakdown() {
  const cable::CableProperties<float> props{g_config.weight_per_length_n_per_m, g_config.axial_stiffness_n};
  const std::uint32_t tan_insns = InsnsPerCall([] { g_sink = winch::TangentOfSlope(g_in_slope); });
  cable::CableEndEstimate<float> est{};
  const std::uint32_t forward_insns = InsnsPerCall([&] {
    (void)cable::EstimateCableEnd<float>(g_in_tension, -0.48f, g_in_length, props, &est);
    g_sink = est.end.span_m;
  });
  // A long, lightly loaded cable takes the forward model's log1p path (d >= 1e-2) instead of its series.
  const std::uint32_t forward_long_insns = InsnsPerCall([&] {
    (void)cable::EstimateCableEnd<float>(g_in_tension * 0.2f, -0.48f, g_in_length * 3.0f, props, &est);
    g_sink = est.end.span_m;
  });
  // The calls below count instructions on valid inputs (the sinks keep them alive); their statuses are
  // the model's and tested on the host.
  (void)cable::EstimateCableEnd<float>(kTension, std::tan(kSlope), 10.0f, props, &est);
  const std::uint32_t change_insns = InsnsPerCall([&] {
    cable::LengthChange<float> c{};
    (void)cable::UnstrainedLengthChange<float>(g_in_tension, 1400.0f, est.end, props, cable::SeriesOrder::kThirdOrder,
                                               &c);
    g_sink = c.change_m;
  });
  const std::uint32_t evaluate_insns = InsnsPerCall([&] {
    cable::CableEvaluation<float> e{};
    (void)cable::Evaluate<float>(g_in_tension, est.end, props, cable::SeriesOrder::kThirdOrder, &e);
    g_sink = e.unstrained_length_m;
  });
  board::PutString("insns_breakdown tangent=");
  board::PutUnsigned(tan_insns);
  board::PutString(" forward_model=");
  board::PutUnsigned(forward_insns);
  board::PutString(" forward_model_log1p=");
  board::PutUnsigned(forward_long_insns);
  board::PutString(" length_change=");
  board::PutUnsigned(change_insns);
  board::PutString(" evaluate=");
  board::PutUnsigned(evaluate_insns);
  board::PutString(" (out of line, each including its loop; evaluate: twice on the exact fallback)\n");
}

// The figures the ctest regexes and scripts/winch_insns_check.sh read.
void PrintResults() {
  board::PutString("winch_image: max_tracking_error_um=");
  PutMicrometres(g_results.max_error_m);
  board::PutString(" tolerance_um=");
  PutMicrometres(kToleranceM);
  board::PutString("\nwinch_image: feedback_frames=");
  board::PutUnsigned(static_cast<std::uint64_t>(g_results.feedback_frames));
  board::PutString(" syncs=");
  board::PutUnsigned(static_cast<std::uint64_t>(g_results.syncs_sent));
  board::PutString(" hold_after_last_setpoint_ms=");
  board::PutSigned(g_results.hold_cycle < 0 ? -1 : g_results.hold_cycle - kLastSetpointCycle);
  board::PutString(" fault=");
  board::PutString(protocol::Name(g_controller.fault()));
  board::PutString(" deadline_misses=");
  board::PutUnsigned(g_results.deadline_misses);
  board::PutString("\ninsns_per_cycle mean=");
  board::PutUnsigned(g_results.all.mean());
  board::PutString(" max=");
  board::PutUnsigned(g_results.all.max);
  board::PutString(" plain_mean=");
  board::PutUnsigned(g_results.plain.mean());
  board::PutString(" plain_max=");
  board::PutUnsigned(g_results.plain.max);
  board::PutString(" exchange_mean=");
  board::PutUnsigned(g_results.exchange.mean());
  board::PutString(" exchange_max=");
  board::PutUnsigned(g_results.exchange.max);
  board::PutString(" cycles=");
  board::PutUnsigned(g_results.all.count);
  board::PutString(" (resolution 40)\nsizeof_controller=");
  board::PutUnsigned(sizeof(winch::WinchController));
  board::PutString(" stack_high_water=");
  board::PutUnsigned(board::StackHighWaterBytes());
  board::PutString(" of ");
  board::PutUnsigned(board::StackReserveBytes());
  board::PutString("\n");
}

// SysTick counts every 40 instructions, so one Step() is measured to a multiple of 40; with the counter at the
// same phase at every Step() that rounding would not average out (a cycle 8 instructions longer could read 40
// more in every cycle). A delay of 3 (k + 1) instructions ahead of cycle k's measurement, k = cycle mod 41,
// moves the phase across all 40 values (3 and 40 coprime) in every class of cycles (41 and the exchange
// period 4 coprime), so the means are the true means to about one instruction; a single cycle's count, and
// so each max, still reads up to 39 high.
void ShiftCounterPhase(int cycle) {
  std::uint32_t iterations = static_cast<std::uint32_t>(cycle % 41) + 1;
  asm volatile(
      "1: subs %0, %0, #1\n"
      "   nop\n"
      "   bne 1b\n"
      : "+r"(iterations)
      :
      : "cc");
}

int Run() {
  const float dt_s = static_cast<float>(g_controller.control_period_ns()) * 1e-9f;
  g_plant.SetCounts(static_cast<std::int64_t>(10.0f / g_meters_per_count));
  g_tension.Set(kTension);
  g_slope.Set(kSlope);
  if (g_tick.Start(g_controller.control_period_ns()) != hal::Status::kOk) return 10;
  std::uint8_t sync_counter = 0;
  std::uint8_t heartbeat_sequence = 0;
  hal::Tick tick;
  for (int cycle = 0; cycle <= kEndCycle; ++cycle) {
    if (g_tick.Wait(tick) != hal::Status::kOk) return 11;
    g_plant.Advance(g_drum, dt_s);
    g_encoder.Set(g_plant.counts(), g_tick.NowNs());
    g_tension.Set(kTension, g_tick.NowNs());
    g_slope.Set(kSlope, g_tick.NowNs());
    const int frames_in = Coordinator(cycle, sync_counter, heartbeat_sequence);

    ShiftCounterPhase(cycle);
    const std::uint32_t interrupts_before = board::SysTickControlTick::Interrupts();
    const std::uint32_t counter_before = board::SysTickControlTick::CounterNow();
    g_controller.Step(tick);
    const std::uint32_t counter_after = board::SysTickControlTick::CounterNow();
    const std::uint32_t interrupts_after = board::SysTickControlTick::Interrupts();
    const std::uint32_t counts =
        (interrupts_after - interrupts_before) * (g_tick.reload() + 1) + counter_before - counter_after;
    const std::uint32_t insns = counts * 40;  // -icount shift=0: 1 ns per instruction, 25 MHz SysTick

    const int frames_out = DrainSent();
    if (g_watchdog.Expired()) g_results.watchdog_expired = true;
    const WinchState state = g_controller.state();
    if (state == WinchState::kOperational) g_results.reached_operational = true;
    if (cycle >= kTrackFrom && cycle <= kLastSetpointCycle) {
      if (state != WinchState::kOperational) return 2;
      const float measured =
          g_config.length_at_zero_count_m + static_cast<float>(g_plant.counts()) * g_meters_per_count;
      const float error = std::fabs(measured - ProfileLength(cycle));
      if (error > g_results.max_error_m) g_results.max_error_m = error;
      g_results.all.Add(insns);
      if (frames_in == 0 && frames_out == 0) g_results.plain.Add(insns);
      if ((cycle - kMotionStart) % 4 == 0) g_results.exchange.Add(insns);
    }
    if (cycle > kLastSetpointCycle && g_results.hold_cycle < 0 && state == WinchState::kHold) {
      g_results.hold_cycle = cycle;
    }
  }
  g_results.deadline_misses = g_controller.counters().deadline_misses;

  PrintResults();
  PrintBreakdown();
  if (!g_results.reached_operational) return 1;
  if (g_results.max_error_m > kToleranceM) return 3;
  if (g_results.feedback_frames != g_results.syncs_sent) return 4;
  // 20 ms timeout after the newest setpoint: the hold comes on the first cycle past it.
  if (g_results.hold_cycle < 0 || g_results.hold_cycle - kLastSetpointCycle > 22) return 5;
  if (g_controller.fault() != FaultCode::kSetpointTimeout) return 6;
  if (!g_results.fault_report_seen) return 7;
  if (!g_drum.GetStatus().brake_engaged) return 8;
  if (g_results.watchdog_expired) return 9;
  return 0;
}

}  // namespace
}  // namespace cdpr::target_tests

int main() { return cdpr::target_tests::Run(); }
