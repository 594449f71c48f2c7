// The coordinator's CAN node against a fake bus: start-up handshake, setpoint streaming, and the safe stop
// with node + fault on a lost winch and on a winch's own fault report.
#include "coordinator/coordinator_node.h"

#include <gtest/gtest.h>

#include "hal/testing/fake_can.h"

namespace cdpr::coordinator {
namespace {

using protocol::FaultCode;
using protocol::WinchState;

constexpr std::int64_t kMs = 1'000'000;

struct Bench {
  hal::testing::FakeCan can;
  CoordinatorConfig config;
  int source_calls = 0;
  std::unique_ptr<CoordinatorNode> node;

  Bench() {
    config.winch_count = 2;
    node = std::make_unique<CoordinatorNode>(
        config, can,
        [this](double t, int n, float* l, float* h) {
          ++source_calls;
          for (int i = 0; i < n; ++i) {
            l[i] = static_cast<float>(5.0 + 0.1 * t + i);
            h[i] = 1000.0f;
          }
          return true;
        },
        1.0);
  }
  void Heartbeat(std::uint8_t node_id, WinchState state, FaultCode code = FaultCode::kNone) {
    protocol::WinchHeartbeat hb;
    hb.state = state;
    hb.fault_code = code;
    hal::CanFrame f;
    ASSERT_EQ(protocol::Encode(hb, node_id, f), hal::Status::kOk);
    ASSERT_TRUE(can.InjectReceive(f));
  }
  void Feedback(std::uint8_t node_id, WinchState state, float length) {
    protocol::WinchFeedback fb;
    fb.state = state;
    fb.unstrained_length_m = length;
    fb.tension_n = 1000.0f;
    hal::CanFrame f;
    ASSERT_EQ(protocol::Encode(fb, node_id, f), hal::Status::kOk);
    ASSERT_TRUE(can.InjectReceive(f));
  }
  // Sent frames of one kind since the last call.
  int CountSent(protocol::MessageKind kind, protocol::AnyMessage* last = nullptr) {
    int n = 0;
    hal::CanFrame f;
    while (can.sent().Pop(f)) {
      protocol::AnyMessage m;
      if (protocol::DecodeAny(f, m) == hal::Status::kOk && m.kind == kind) {
        ++n;
        if (last != nullptr) *last = m;
      }
    }
    return n;
  }
  void StartRunning() {
    node->Step(0);
    Heartbeat(1, WinchState::kPreOperational);
    Heartbeat(2, WinchState::kPreOperational);
    node->Step(1 * kMs);
    Heartbeat(1, WinchState::kOperational);
    Heartbeat(2, WinchState::kOperational);
    node->Step(2 * kMs);
    ASSERT_EQ(node->phase(), CoordinatorPhase::kRunning);
  }
};

TEST(CoordinatorNode, CommandsOperationOnlyOnceEveryWinchIsReady) {
  Bench b;
  b.node->Step(0);
  b.Heartbeat(1, WinchState::kPreOperational);
  b.node->Step(1 * kMs);
  EXPECT_EQ(b.CountSent(protocol::MessageKind::kStateCommand), 0);  // winch 2 not heard yet
  b.Heartbeat(2, WinchState::kPreOperational);
  b.node->Step(2 * kMs);
  protocol::AnyMessage m;
  EXPECT_EQ(b.CountSent(protocol::MessageKind::kStateCommand, &m), 1);
  EXPECT_EQ(m.as.state_command.command, protocol::StateCommandCode::kEnterOperational);
  EXPECT_EQ(m.as.state_command.target_node, 0);
  EXPECT_EQ(b.node->phase(), CoordinatorPhase::kStarting);  // until the winches say they are operational
  b.node->Step(3 * kMs);
  EXPECT_EQ(b.CountSent(protocol::MessageKind::kStateCommand), 0);  // asked once, not every tick
}

TEST(CoordinatorNode, StreamsSyncAndOneSetpointPerWinchEveryExchange) {
  Bench b;
  b.StartRunning();
  b.can.sent().Clear();
  for (std::int64_t t = 3; t <= 10; ++t) {
    b.Feedback(1, WinchState::kOperational, 5.0f);
    b.Feedback(2, WinchState::kOperational, 6.0f);
    b.node->Step(t * kMs);
  }
  // Exchanges at 4 and 8 ms: 2 Syncs and 2 x 2 setpoints.
  hal::CanFrame f;
  int syncs = 0, setpoints = 0;
  while (b.can.sent().Pop(f)) {
    protocol::AnyMessage m;
    ASSERT_EQ(protocol::DecodeAny(f, m), hal::Status::kOk);
    if (m.kind == protocol::MessageKind::kSync) ++syncs;
    if (m.kind == protocol::MessageKind::kWinchSetpoint) {
      ++setpoints;
      EXPECT_NEAR(m.as.winch_setpoint.unstrained_length_m, 5.0f + (m.node - 1), 0.01f);
      EXPECT_FLOAT_EQ(m.as.winch_setpoint.horizontal_tension_n, 1000.0f);
    }
  }
  EXPECT_EQ(syncs, 2);
  EXPECT_EQ(setpoints, 4);
}

TEST(CoordinatorNode, LostWinchIsNamedAndEveryWinchIsToldToHold) {
  Bench b;
  b.StartRunning();
  b.can.sent().Clear();
  // Winch 2 answers no more; winch 1 keeps answering. Feedback timeout is 30 ms after the last feedback.
  std::int64_t t = 3;
  for (; t < 60 && b.node->faults().empty(); ++t) {
    b.Feedback(1, WinchState::kOperational, 5.0f);
    b.node->Step(t * kMs);
  }
  ASSERT_EQ(b.node->faults().size(), 1u);
  EXPECT_EQ(b.node->faults()[0].node, 2);
  EXPECT_EQ(b.node->faults()[0].code, FaultCode::kFeedbackTimeout);
  // Running since 2 ms and never heard from: detected once 30 ms have passed, not before.
  EXPECT_GT(b.node->faults()[0].time_ns, 2 * kMs + b.config.feedback_timeout_ns);
  EXPECT_LE(b.node->faults()[0].time_ns, 2 * kMs + b.config.feedback_timeout_ns + kMs);
  protocol::AnyMessage m;
  EXPECT_GE(b.CountSent(protocol::MessageKind::kStateCommand, &m), 1);
  EXPECT_EQ(m.as.state_command.command, protocol::StateCommandCode::kHold);
  EXPECT_EQ(m.as.state_command.target_node, 0);  // every winch
  EXPECT_EQ(b.node->phase(), CoordinatorPhase::kFaulted);
  // No more setpoints after the stop.
  for (int k = 0; k < 10; ++k) b.node->Step((t + k) * kMs);
  EXPECT_EQ(b.CountSent(protocol::MessageKind::kWinchSetpoint), 0);
}

TEST(CoordinatorNode, WinchFaultReportStopsWithTheWinchsCode) {
  Bench b;
  b.StartRunning();
  protocol::FaultReport r;
  r.fault_code = FaultCode::kOverTension;
  r.state = WinchState::kHold;
  r.active = true;
  r.detail = 5123.0f;
  hal::CanFrame f;
  ASSERT_EQ(protocol::Encode(r, 1, f), hal::Status::kOk);
  ASSERT_TRUE(b.can.InjectReceive(f));
  b.node->Step(3 * kMs);
  ASSERT_EQ(b.node->faults().size(), 1u);
  EXPECT_EQ(b.node->faults()[0].node, 1);
  EXPECT_EQ(b.node->faults()[0].code, FaultCode::kWinchFault);
  EXPECT_EQ(b.node->faults()[0].winch_code, FaultCode::kOverTension);
  EXPECT_FLOAT_EQ(b.node->faults()[0].detail, 5123.0f);
  // The heartbeat carries the stop reason and node.
  for (std::int64_t t = 4; t <= 110; ++t) b.node->Step(t * kMs);
  protocol::AnyMessage m;
  ASSERT_GE(b.CountSent(protocol::MessageKind::kCoordinatorHeartbeat, &m), 1);
  EXPECT_EQ(m.as.coordinator_heartbeat.state, protocol::CoordinatorState::kFault);
  EXPECT_EQ(m.as.coordinator_heartbeat.fault_code, FaultCode::kWinchFault);
  EXPECT_EQ(m.as.coordinator_heartbeat.fault_node, 1);
}

TEST(CoordinatorNode, SilentCoordinatorSendsNothing) {
  Bench b;
  b.StartRunning();
  b.can.sent().Clear();
  b.node->GoSilent();
  for (std::int64_t t = 3; t < 300; ++t) b.node->Step(t * kMs);
  EXPECT_EQ(b.can.sent().size(), 0u);
}

// The operator's stop: hold to every winch at once and on the next hold_repeats - 1 exchanges, then no more;
// no fault; held once every winch reports hold, not before.
TEST(CoordinatorNode, StopHoldsEveryWinchWithoutAFaultAndWaitsForTheirHold) {
  Bench b;
  b.StartRunning();
  b.CountSent(protocol::MessageKind::kStateCommand);
  b.node->RequestStop();
  EXPECT_EQ(b.node->phase(), CoordinatorPhase::kStopped);
  protocol::AnyMessage m;
  EXPECT_EQ(b.CountSent(protocol::MessageKind::kStateCommand, &m), 1);
  EXPECT_EQ(m.as.state_command.command, protocol::StateCommandCode::kHold);
  EXPECT_EQ(m.as.state_command.target_node, 0);  // every winch
  int holds = 0;
  for (int k = 1; k <= 20; ++k) {
    b.node->Step(2 * kMs + k * b.config.exchange_period_ns);
    holds += b.CountSent(protocol::MessageKind::kStateCommand);
  }
  EXPECT_EQ(holds, b.config.hold_repeats - 1);
  EXPECT_FALSE(b.node->all_holding());
  b.Heartbeat(1, WinchState::kHold);
  b.node->Step(100 * kMs);
  EXPECT_FALSE(b.node->all_holding());  // winch 2 has not confirmed
  b.Heartbeat(2, WinchState::kHold);
  b.node->Step(104 * kMs);
  EXPECT_TRUE(b.node->all_holding());
  EXPECT_TRUE(b.node->faults().empty());
  EXPECT_EQ(b.node->phase(), CoordinatorPhase::kStopped);
}

}  // namespace
}  // namespace cdpr::coordinator
