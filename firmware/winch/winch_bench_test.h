// The one controller test harness: the controller on the HAL test doubles, with a drum that integrates its
// speed command and a coordinator that speaks the protocol; what every controller test drives.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "hal/testing/fake_cable_sensors.h"
#include "hal/testing/fake_can.h"
#include "hal/testing/fake_drum.h"
#include "hal/testing/fake_parameter_storage.h"
#include "hal/testing/fake_watchdog.h"
#include "hal/testing/manual_clock.h"
#include "protocol/frames.h"
#include "winch/winch_controller.h"

namespace cdpr::winch::testing {

inline constexpr double kTwoPi = 6.283185307179586;

// The plant side: a drum that follows its speed command exactly, and sensors the test sets.
struct Plant {
  hal::testing::ManualClock clock{1'000'000'000};  // 1 s: no time stamp is 0
  hal::testing::FakeCan can;
  hal::testing::FakeDrumActuator drum{100.0f, 1000.0f};
  hal::testing::FakeDrumEncoder encoder;
  hal::testing::FakeTensionSensor tension;
  hal::testing::FakeSlopeSensor slope;
  hal::testing::FakeParameterStorage<> storage;
  hal::testing::FakeWatchdog watchdog{clock};
  double drum_angle_rad = 0.0;
  bool drum_frozen = false;  // the drum ignores its command (a jammed drive)

  WinchHal Hal() { return WinchHal{clock, can, drum, encoder, tension, slope, storage, &watchdog}; }

  static double MetersPerCount(const WinchConfig& c) { return kTwoPi * c.drum_radius_m / c.encoder_counts_per_turn; }
  void SetLength(double length_m, const WinchConfig& c) {
    drum_angle_rad = (length_m - c.length_at_zero_count_m) / c.drum_radius_m;
    UpdateEncoder(c);
  }
  // The cable at rest: the drum at `length_m`, the sensors reading a constant tension and slope.
  void SetSteadyCable(double length_m, float tension_n, float slope_rad, const WinchConfig& c) {
    SetLength(length_m, c);
    tension.Set(tension_n);
    slope.Set(slope_rad);
  }
  double Length(const WinchConfig& c) const { return c.length_at_zero_count_m + drum_angle_rad * c.drum_radius_m; }
  void UpdateEncoder(const WinchConfig& c) {
    encoder.Set(static_cast<std::int64_t>(std::llround(drum_angle_rad / kTwoPi * c.encoder_counts_per_turn)),
                clock.NowNs());
  }
  // One period of the drum turning at the speed it was last commanded.
  void Advance(std::int64_t dt_ns, const WinchConfig& c) {
    if (!drum_frozen) drum_angle_rad += double{drum.last_velocity_rad_per_s()} * static_cast<double>(dt_ns) * 1e-9;
    clock.AdvanceNs(dt_ns);
    UpdateEncoder(c);
  }
};

// Coordinator frames. Encode's status is not checked: a test may send saturated values on purpose
// (kOutOfRange), and the controller's handling of the frame is what the tests assert.
inline hal::CanFrame CommandFrame(protocol::StateCommandCode code, std::uint8_t node = 0, std::uint8_t sequence = 0) {
  protocol::StateCommand m;
  m.command = code;
  m.target_node = node;
  m.sequence = sequence;
  hal::CanFrame f;
  (void)protocol::Encode(m, f);
  return f;
}
inline hal::CanFrame SyncFrame(std::uint8_t counter) {
  protocol::Sync m;
  m.counter = counter;
  hal::CanFrame f;
  (void)protocol::Encode(m, f);
  return f;
}
inline hal::CanFrame SetpointFrame(std::uint8_t node, float length_m, float horizontal_n, std::uint8_t sequence) {
  protocol::WinchSetpoint m;
  m.unstrained_length_m = length_m;
  m.horizontal_tension_n = horizontal_n;
  m.sequence = sequence;
  hal::CanFrame f;
  (void)protocol::Encode(m, node, f);
  return f;
}
inline hal::CanFrame HeartbeatFrame(std::uint8_t sequence) {
  protocol::CoordinatorHeartbeat m;
  m.state = protocol::CoordinatorState::kRunning;
  m.sequence = sequence;
  hal::CanFrame f;
  (void)protocol::Encode(m, f);
  return f;
}
inline hal::CanFrame ParameterFrame(std::uint8_t node, protocol::ParameterCommand command, protocol::ParameterKey key,
                                    float value, std::uint8_t sequence = 0) {
  protocol::ParameterRequest m;
  m.command = command;
  m.key = key;
  m.value = value;
  m.sequence = sequence;
  hal::CanFrame f;
  (void)protocol::Encode(m, node, f);
  return f;
}

// One frame the controller sent, decoded, and the instant it was sent at.
struct Sent {
  std::int64_t time_ns;
  protocol::AnyMessage message;
};

// Decodes every frame the controller sent since the last call: all of them in time order, and the count and
// the newest of each kind.
struct SentFrames {
  int feedback = 0, heartbeats = 0, fault_reports = 0, parameter_responses = 0;
  protocol::WinchFeedback last_feedback;
  protocol::WinchHeartbeat last_heartbeat;
  protocol::FaultReport last_fault_report;
  protocol::ParameterResponse last_parameter_response;
  std::vector<Sent> all;

  void Drain(hal::testing::FakeCan& can, std::int64_t now_ns) {
    hal::CanFrame frame;
    protocol::AnyMessage m;
    while (can.sent().Pop(frame)) {
      if (protocol::DecodeAny(frame, m) != hal::Status::kOk) continue;
      all.push_back(Sent{now_ns, m});
      switch (m.kind) {
        case protocol::MessageKind::kWinchFeedback:
          ++feedback;
          last_feedback = m.as.winch_feedback;
          break;
        case protocol::MessageKind::kWinchHeartbeat:
          ++heartbeats;
          last_heartbeat = m.as.winch_heartbeat;
          break;
        case protocol::MessageKind::kFaultReport:
          ++fault_reports;
          last_fault_report = m.as.fault_report;
          break;
        case protocol::MessageKind::kParameterResponse:
          ++parameter_responses;
          last_parameter_response = m.as.parameter_response;
          break;
        default: break;
      }
    }
  }
  std::vector<protocol::FaultReport> FaultReports() const {
    std::vector<protocol::FaultReport> out;
    for (const Sent& s : all) {
      if (s.message.kind == protocol::MessageKind::kFaultReport) out.push_back(s.message.as.fault_report);
    }
    return out;
  }
};

// A controller on the plant with a coordinator that speaks the protocol at the default rates once its
// streams run: heartbeats every 100 cycles, Sync + setpoint (at setpoint_length_m_, the sensors' tbx) every 4
// (1 ms cycles). With neither running, a test sends its own frames (Inject) between cycles.
class Bench : public ::testing::Test {
 protected:
  static constexpr std::int64_t kPeriodNs = 1'000'000;
  static constexpr std::int64_t kMs = 1'000'000;
  static constexpr float kTension = 1000.0f;
  static constexpr float kSlope = -0.3f;

  explicit Bench(std::uint8_t node = 2) : node_(node) {
    config_.node_id = node;
    plant_.SetSteadyCable(10.0, kTension, kSlope, config_);
  }
  // One control period: the drum turns, the coordinator's frames of this instant arrive, the controller
  // steps; what it sent is decoded into sent_.
  void Cycle() {
    plant_.Advance(kPeriodNs, controller_->config());
    if (heartbeats_running_ && cycle_ % 100 == 0) Deliver(HeartbeatFrame(heartbeat_sequence_++ & 0x0F));
    if (setpoints_running_ && cycle_ % 4 == 0) {
      Deliver(SyncFrame(sync_counter_));
      Deliver(SetpointFrame(node_, setpoint_length_m_, setpoint_tbx_n_, sync_counter_));
      ++sync_counter_;
    }
    ++cycle_;
    controller_->Step();
    sent_.Drain(plant_.can, Now());
  }
  void Cycles(int n) {
    for (int i = 0; i < n; ++i) Cycle();
  }
  // Cycles until the one that took a setpoint (within one exchange period).
  void CyclesToASetpoint() {
    const std::uint32_t accepted = controller_->counters().setpoints_accepted;
    for (int i = 0; i < 4 && controller_->counters().setpoints_accepted == accepted; ++i) Cycle();
    ASSERT_EQ(controller_->counters().setpoints_accepted, accepted + 1);
  }
  void Inject(const hal::CanFrame& frame) { ASSERT_TRUE(plant_.can.InjectReceive(frame)); }
  // A parameter write taken in one cycle: its answer's status (sent_.last_parameter_response has the rest).
  protocol::ParameterStatus WriteParameter(protocol::ParameterKey key, float value) {
    const int before = sent_.parameter_responses;
    Inject(ParameterFrame(node_, protocol::ParameterCommand::kWrite, key, value));
    Cycle();
    EXPECT_EQ(sent_.parameter_responses, before + 1);
    return sent_.last_parameter_response.status;
  }
  // The feedback correction the last cycle commanded: its target less the setpoint's length.
  double Correction() const {
    const CycleRecord& r = controller_->last_cycle();
    return double(r.target_length_m) - double(r.setpoint_length_m);
  }
  // A coordinator stream's frame: lost while the winch's controller takes no part in the bus (bus off).
  void Deliver(const hal::CanFrame& frame) {
    if (plant_.can.TakesPart()) Inject(frame);
  }
  void Command(protocol::StateCommandCode code, std::uint8_t node = 0) {
    Inject(CommandFrame(code, node));
    Cycle();
  }
  std::int64_t Now() const { return plant_.clock.NowNs(); }
  void Boot() {
    controller_.emplace(plant_.Hal(), config_);
    Cycle();
  }
  // Boot, heartbeat, start, the streams running (setpoints at setpoint_length_m_): operational and tracking.
  void BootToOperational() {
    Boot();
    heartbeats_running_ = true;
    Inject(HeartbeatFrame(heartbeat_sequence_++ & 0x0F));
    Cycle();
    Command(protocol::StateCommandCode::kEnterOperational);
    ASSERT_EQ(controller_->state(), protocol::WinchState::kOperational);
    setpoints_running_ = true;
    Cycles(8);
    ASSERT_EQ(controller_->state(), protocol::WinchState::kOperational);
  }
  // Boot, one coordinator heartbeat, the start command, and no stream: the test sends what follows.
  // Returns the instant the winch became operational (which counts as its newest setpoint).
  std::int64_t Start() {
    Boot();
    Inject(HeartbeatFrame(heartbeat_sequence_++ & 0x0F));
    Cycle();
    last_heartbeat_ns_ = Now();
    Command(protocol::StateCommandCode::kEnterOperational);
    EXPECT_EQ(controller_->state(), protocol::WinchState::kOperational);
    return Now();
  }
  // One setpoint at the measured length (so nothing moves) with the planned tbx.
  void SendSetpoint() {
    Inject(SetpointFrame(node_, static_cast<float>(plant_.Length(config_)), setpoint_tbx_n_, setpoint_sequence_++));
  }
  // Cycles until `until_ns` (inclusive), the winch operational in every cycle; `every_4_ms` sends setpoints.
  void CyclesOperationalUntil(std::int64_t until_ns, std::int64_t since_ns, bool every_4_ms = false) {
    while (Now() < until_ns) {
      if (every_4_ms && (Now() / kMs) % 4 == 0) SendSetpoint();
      Cycle();
      ASSERT_EQ(controller_->state(), protocol::WinchState::kOperational) << (Now() - since_ns) / kMs << " ms";
    }
  }
  // Stopped in `state` for `code`: counted once, reported active from that state, the drum braked and
  // powered only in hold.
  void ExpectStoppedFor(protocol::WinchState state, FaultCode code) {
    EXPECT_EQ(controller_->state(), state) << protocol::Name(controller_->state());
    EXPECT_EQ(controller_->fault(), code) << protocol::Name(controller_->fault());
    EXPECT_EQ(sent_.last_fault_report.fault_code, code) << protocol::Name(sent_.last_fault_report.fault_code);
    EXPECT_TRUE(sent_.last_fault_report.active);
    EXPECT_EQ(sent_.last_fault_report.state, state);
    EXPECT_EQ(controller_->fault_counters().count(code), 1);
    EXPECT_TRUE(plant_.drum.GetStatus().brake_engaged);
    EXPECT_EQ(plant_.drum.GetStatus().enabled, state == protocol::WinchState::kHold);
  }
  // The same, and the only fault report of the test, with `detail`.
  void ExpectStoppedOnceFor(protocol::WinchState state, FaultCode code, float detail) {
    ExpectStoppedFor(state, code);
    const auto reports = sent_.FaultReports();
    ASSERT_EQ(reports.size(), 1u);
    EXPECT_FLOAT_EQ(reports[0].detail, detail);
  }

  std::uint8_t node_;
  WinchConfig config_;
  Plant plant_;
  std::optional<WinchController> controller_;
  SentFrames sent_;
  bool heartbeats_running_ = false;
  bool setpoints_running_ = false;
  float setpoint_length_m_ = 10.0f;                     // the cable's length at rest
  float setpoint_tbx_n_ = kTension * std::cos(kSlope);  // planned tbx: the one the sensors imply
  std::uint8_t sync_counter_ = 0;
  std::uint8_t heartbeat_sequence_ = 0;
  std::uint8_t setpoint_sequence_ = 0;
  std::int64_t last_heartbeat_ns_ = 0;  // of Start()
  int cycle_ = 0;
};

}  // namespace cdpr::winch::testing
