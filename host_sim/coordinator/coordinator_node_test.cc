// The coordinator's CAN node against a fake bus: start-up handshake, setpoint streaming, and the safe stop
// with node + fault on a lost winch and on a winch's own fault report.
#include "coordinator/coordinator_node.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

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

  explicit Bench(bool recover_after_fault = false, double resume_ramp_s = CoordinatorConfig{}.resume_ramp_s,
                 bool settle_at_end = false, bool fall_back_on_named_gauge = false) {
    config.winch_count = 2;
    config.fall_back_on_named_gauge = fall_back_on_named_gauge;
    config.recover_after_fault = recover_after_fault;
    config.resume_ramp_s = resume_ramp_s;
    config.settle_at_end = settle_at_end;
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
  void Feedback(std::uint8_t node_id, WinchState state, float length, float tension_n = 1000.0f) {
    protocol::WinchFeedback fb;
    fb.state = state;
    fb.unstrained_length_m = length;
    fb.tension_n = tension_n;
    hal::CanFrame f;
    ASSERT_EQ(protocol::Encode(fb, node_id, f), hal::Status::kOk);
    ASSERT_TRUE(can.InjectReceive(f));
  }
  // Winch `node_id`'s active fault report with `code`, in `state` (holding unless said).
  void ActiveFaultReport(std::uint8_t node_id, FaultCode code, WinchState state = WinchState::kHold,
                         float detail = 0.0f) {
    protocol::FaultReport r;
    r.fault_code = code;
    r.state = state;
    r.active = true;
    r.detail = detail;
    hal::CanFrame f;
    ASSERT_EQ(protocol::Encode(r, node_id, f), hal::Status::kOk);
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
  // One millisecond of winches that follow: each operational, feeding back the length commanded for now
  // (heartbeats every 50 ms), then the coordinator steps.
  void FollowingTick(std::int64_t t_ms) {
    Feedback(1, WinchState::kOperational, node->commanded_length_m(1));
    Feedback(2, WinchState::kOperational, node->commanded_length_m(2));
    if (t_ms % 50 == 0) {
      Heartbeat(1, WinchState::kOperational);
      Heartbeat(2, WinchState::kOperational);
    }
    node->Step(t_ms * kMs);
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

// The trajectory's end (1 s of plan): with settle_at_end, settle_and_hold to every winch on hold_repeats
// exchanges (each brakes once its drum has settled), else hold; then no more; no fault.
void ExpectTheEndsCommand(bool settle_at_end) {
  Bench b(false, CoordinatorConfig{}.resume_ramp_s, settle_at_end);
  b.StartRunning();
  std::int64_t t = 3;
  int settle_and_holds = 0, holds = 0;
  for (; t < 1400; ++t) {
    b.FollowingTick(t);
    hal::CanFrame f;
    while (b.can.sent().Pop(f)) {
      protocol::AnyMessage m;
      if (protocol::DecodeAny(f, m) != hal::Status::kOk || m.kind != protocol::MessageKind::kStateCommand) continue;
      settle_and_holds += m.as.state_command.command == protocol::StateCommandCode::kSettleAndHold;
      holds += m.as.state_command.command == protocol::StateCommandCode::kHold;
      EXPECT_EQ(m.as.state_command.target_node, 0);
    }
  }
  EXPECT_EQ(b.node->phase(), CoordinatorPhase::kFinished);
  EXPECT_EQ(settle_and_holds, settle_at_end ? b.config.hold_repeats : 0);
  EXPECT_EQ(holds, settle_at_end ? 0 : b.config.hold_repeats);
  EXPECT_TRUE(b.node->faults().empty());
}

TEST(CoordinatorNode, TheEndOfATrajectoryAtRestSettlesAndHoldsEveryWinch) { ExpectTheEndsCommand(true); }
TEST(CoordinatorNode, TheEndOfATrajectoryNotLongAtRestHoldsEveryWinch) { ExpectTheEndsCommand(false); }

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
  b.ActiveFaultReport(1, FaultCode::kOverTension, WinchState::kHold, 5123.0f);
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

// One millisecond of a held platform: winch 1 at 5.25 m and winch 2 at 6.5 m report `state1`/`state2` (and
// their heartbeats every 50 ms), then the coordinator steps.
void HeldTick(Bench& b, std::int64_t t_ms, WinchState state1, WinchState state2, float tension1_n = 1000.0f,
              float tension2_n = 1000.0f) {
  if (t_ms % 50 == 0) {
    b.Heartbeat(1, state1);
    b.Heartbeat(2, state2);
  }
  b.Feedback(1, state1, 5.25f, tension1_n);
  b.Feedback(2, state2, 6.5f, tension2_n);
  b.node->Step(t_ms * kMs);
}

// Winch 2 falls silent (feedback_timeout); both winches then report hold, winch 2 with the bus-off report it
// could not send. The platform's tensions swing (`swing_n` amplitude at 1.25 Hz, no noise) about 1000 N and
// 1200 N until `rest_from_ms`, then stay. Returns the time of the rejoin (-1: none by `until_ms`) and the last
// setpoints sent.
std::int64_t RecoverAfterSilence(Bench& b, float swing_n, std::int64_t rest_from_ms, std::int64_t until_ms,
                                 protocol::WinchSetpoint* last) {
  b.StartRunning();
  std::int64_t t = 3;
  for (; t < 60 && b.node->faults().empty(); ++t) {
    b.Feedback(1, WinchState::kOperational, 5.0f);
    b.node->Step(t * kMs);
  }
  EXPECT_EQ(b.node->phase(), CoordinatorPhase::kFaulted);
  b.ActiveFaultReport(2, FaultCode::kBusOff);
  for (; t <= until_ms && b.node->phase() == CoordinatorPhase::kFaulted; ++t) {
    b.can.sent().Clear();  // the fake bus's queue holds less than the seconds of Syncs sent meanwhile
    const float swing = t < rest_from_ms ? swing_n * static_cast<float>(std::sin(2 * M_PI * 1.25e-3 * t)) : 0.0f;
    HeldTick(b, t, WinchState::kHold, WinchState::kHold, 1000.0f + swing, 1200.0f - swing);
  }
  for (std::int64_t k = 0; k < 8; ++k) {
    b.Feedback(1, WinchState::kOperational, 5.25f);
    b.Feedback(2, WinchState::kOperational, 6.5f);
    b.node->Step((t + k) * kMs);
  }
  hal::CanFrame sent;
  while (b.can.sent().Pop(sent)) {
    protocol::AnyMessage m;
    if (protocol::DecodeAny(sent, m) == hal::Status::kOk && m.kind == protocol::MessageKind::kWinchSetpoint) {
      last[m.node - 1] = m.as.winch_setpoint;
    }
  }
  return b.node->rejoined_ns();
}

TEST(CoordinatorNode, RecoveryWaitsForRestAndHoldsEveryWinchWhereItStands) {
  Bench b(true, 0.0);  // no resume: the winches hold where they stand
  protocol::WinchSetpoint last[2];
  const std::int64_t rejoined = RecoverAfterSilence(b, 0.0f, 0, 5000, last);
  ASSERT_GE(rejoined, 0);
  EXPECT_EQ(b.node->phase(), CoordinatorPhase::kRecovered);
  // Both back (holding, heard) from the tick after the fault: then the settle time, and steady_blocks + 1
  // blocks of steady tensions (the first block has nothing to be compared with), whichever is longer, from
  // the next exchange on, and the first exchange after the last block closes it.
  const RestCheckConfig& rest = b.config.recover_rest;
  const std::int64_t wait = std::max(b.config.recover_settle_ns, (rest.steady_blocks + 1) * rest.block_ns);
  const std::int64_t back = b.node->faults()[0].time_ns + kMs;
  EXPECT_GE(rejoined, back + wait);
  EXPECT_LE(rejoined, back + wait + 3 * b.config.exchange_period_ns);
  // The setpoints are where each winch stands: its fed-back length and the mean of its horizontal tension,
  // not the trajectory's plan (5.0 + 0.1 t + i).
  EXPECT_FLOAT_EQ(last[0].unstrained_length_m, 5.25f);
  EXPECT_FLOAT_EQ(last[1].unstrained_length_m, 6.5f);
  EXPECT_FLOAT_EQ(last[0].horizontal_tension_n, 1000.0f);
  EXPECT_FLOAT_EQ(last[1].horizontal_tension_n, 1200.0f);
  // The silent winch's late report says why it was silent.
  ASSERT_EQ(b.node->faults().size(), 1u);
  EXPECT_EQ(b.node->faults()[0].code, FaultCode::kFeedbackTimeout);
  EXPECT_EQ(b.node->faults()[0].winch_code, FaultCode::kBusOff);
}

// The resume after the rejoin, against its definition (coordinator_node.h): the trajectory's clock stands at
// the fault's instant t_f until every winch is operational again at t_r, then runs at the smoothstep speed
// 3 u^2 - 2 u^3 (u = (t - t_r) / ramp), i.e. t_f + ramp (u^3 - u^4 / 2), and at full speed after the ramp;
// each setpoint is the plan there (5.0 + 0.1 t + i) plus (1 - smoothstep(u)) of (where the winch stood - the
// plan at t_f), u taken at the setpoint's own instant (the send time + the 8 ms lead).
TEST(CoordinatorNode, AResumeRampsTheClockUpFromTheStopAndFadesEachWinchsOffset) {
  constexpr double kRamp = 0.4;
  Bench b(true, kRamp);
  protocol::WinchSetpoint unused[2];
  const std::int64_t rejoined = RecoverAfterSilence(b, 0.0f, 0, 5000, unused);
  ASSERT_GE(rejoined, 0);
  ASSERT_EQ(b.node->phase(), CoordinatorPhase::kRunning);
  const std::int64_t resumed = b.node->resumed_ns();
  ASSERT_GE(resumed, rejoined);
  const double stopped_s = static_cast<double>(b.node->faults()[0].time_ns - b.node->running_since_ns()) * 1e-9;
  EXPECT_DOUBLE_EQ(b.node->trajectory_time_s(resumed), stopped_s);
  const auto clock = [&](std::int64_t t_ns) {
    const double x = static_cast<double>(t_ns - resumed) * 1e-9;
    const double u = x / kRamp;
    return x >= kRamp ? stopped_s + kRamp / 2 + (x - kRamp) : stopped_s + kRamp * (u * u * u - u * u * u * u / 2);
  };
  for (const double x : {0.1, 0.2, 0.3, 0.4, 0.5}) {
    const std::int64_t t = resumed + static_cast<std::int64_t>(x * 1e9);
    EXPECT_NEAR(b.node->trajectory_time_s(t), clock(t), 1e-12) << x;
  }
  // The setpoints of every exchange until the trajectory's end (1 s of plan).
  std::int64_t t_ms = resumed / kMs + 1;
  int checked = 0;
  for (; b.node->phase() == CoordinatorPhase::kRunning && t_ms < 5000; ++t_ms) {
    b.FollowingTick(t_ms);
    hal::CanFrame f;
    while (b.can.sent().Pop(f)) {
      protocol::AnyMessage m;
      if (protocol::DecodeAny(f, m) != hal::Status::kOk || m.kind != protocol::MessageKind::kWinchSetpoint) continue;
      const std::int64_t at = t_ms * kMs + b.config.setpoint_lead_ns;
      const double u = std::min(1.0, static_cast<double>(at - resumed) * 1e-9 / kRamp);
      const double fade = 1.0 - u * u * (3.0 - 2.0 * u);
      const int i = m.node - 1;
      const double held = i == 0 ? 5.25 : 6.5;
      const double planned = 5.0 + 0.1 * clock(at) + i;
      const double planned_at_stop = 5.0 + 0.1 * stopped_s + i;
      // The wire's length step is 1e-5 m (docs/protocol.md): half of it, plus the float sums'.
      EXPECT_NEAR(m.as.winch_setpoint.unstrained_length_m, planned + fade * (held - planned_at_stop), 6e-6)
          << t_ms << " ms, node " << m.node;
      ++checked;
    }
  }
  EXPECT_GT(checked, 100);
  // The plan's 1 s end, reached 1 s - t_f + ramp / 2 after the resume (the ramp's lag).
  EXPECT_EQ(b.node->phase(), CoordinatorPhase::kFinished);
  EXPECT_NEAR(static_cast<double>(t_ms * kMs - resumed) * 1e-9, 1.0 - stopped_s + kRamp / 2, 5e-3);
  ASSERT_EQ(b.node->faults().size(), 1u);
}

TEST(CoordinatorNode, OnlyABusOffReportExplainsASilence) {
  // A restarted winch's own fault after its silence is not why it was silent.
  Bench b;
  b.StartRunning();
  for (std::int64_t t = 3; t < 60 && b.node->faults().empty(); ++t) {
    b.Feedback(1, WinchState::kOperational, 5.0f);
    b.node->Step(t * kMs);
  }
  ASSERT_EQ(b.node->faults().size(), 1u);
  b.ActiveFaultReport(2, FaultCode::kTensionOutOfRange);
  b.node->Step(60 * kMs);
  EXPECT_EQ(b.node->faults()[0].winch_code, FaultCode::kNone);
  b.ActiveFaultReport(2, FaultCode::kBusOff);
  b.node->Step(61 * kMs);
  EXPECT_EQ(b.node->faults()[0].winch_code, FaultCode::kBusOff);
}

TEST(CoordinatorNode, RecoveryWaitsWhileThePlatformSwings) {
  // A swing of twice the steady band moves adjacent 250 ms block means by more than the band: no rejoin while
  // it lasts, and one within the blocks it takes once it stops at 3 s.
  Bench b(true);
  protocol::WinchSetpoint last[2];
  const float swing_n = static_cast<float>(2 * b.config.recover_rest.steady_n);
  const std::int64_t rejoined = RecoverAfterSilence(b, swing_n, 3000, 5000, last);
  ASSERT_GE(rejoined, 0);
  const std::int64_t block = b.config.recover_rest.block_ns;
  EXPECT_GT(rejoined, 3000 * kMs);
  EXPECT_LE(rejoined, 3000 * kMs + (b.config.recover_rest.steady_blocks + 2) * block + 4 * kMs);
  EXPECT_NEAR(last[0].horizontal_tension_n, 1000.0f, 1e-3f);
}

TEST(CoordinatorNode, AfterTheRejoinAStaleHoldIsNoFaultAndAWinchThatDoesNotStartIsAskedAgainThenNamed) {
  // Winch 2 silent, then both back in hold; after the rejoin winch 1's stale hold report (sent before the
  // start command arrived), and winch 2 that never starts (its start command lost, say).
  Bench c(true);
  c.StartRunning();
  std::int64_t t = 3;
  for (; t < 60 && c.node->faults().empty(); ++t) {
    c.Feedback(1, WinchState::kOperational, 5.0f);
    c.node->Step(t * kMs);
  }
  for (; c.node->phase() == CoordinatorPhase::kFaulted && t < 5000; ++t) {
    c.can.sent().Clear();
    HeldTick(c, t, WinchState::kHold, WinchState::kHold);
  }
  ASSERT_EQ(c.node->phase(), CoordinatorPhase::kRecovered);
  const std::int64_t rejoined = c.node->rejoined_ns();
  c.Feedback(1, WinchState::kHold, 5.25f);  // sent before it heard the start command
  c.node->Step(t++ * kMs);
  EXPECT_EQ(c.node->phase(), CoordinatorPhase::kRecovered);
  int asked = 0;
  for (; c.node->phase() == CoordinatorPhase::kRecovered && t < 5000; ++t) {
    HeldTick(c, t, WinchState::kOperational, WinchState::kHold);
    hal::CanFrame f;
    while (c.can.sent().Pop(f)) {
      protocol::AnyMessage m;
      if (protocol::DecodeAny(f, m) == hal::Status::kOk && m.kind == protocol::MessageKind::kStateCommand &&
          m.as.state_command.command == protocol::StateCommandCode::kEnterOperational) {
        ++asked;
      }
    }
  }
  // The start command at the rejoin, asked again at 100, 200 and 300 ms after it; named at 400 ms.
  EXPECT_EQ(asked, 4);
  ASSERT_EQ(c.node->faults().size(), 2u);
  EXPECT_EQ(c.node->faults()[1].node, 2);
  EXPECT_EQ(c.node->faults()[1].code, FaultCode::kWinchFault);
  const std::int64_t retry = 25 * c.config.exchange_period_ns;
  EXPECT_GE(c.node->faults()[1].time_ns, rejoined + 4 * retry);
  EXPECT_LE(c.node->faults()[1].time_ns, rejoined + 4 * retry + kMs);
  // A fault after the rejoin stops for good: both back in hold and at rest for 2 s, no second rejoin.
  for (const std::int64_t until = t + 2000; t < until; ++t) {
    c.can.sent().Clear();
    HeldTick(c, t, WinchState::kHold, WinchState::kHold);
  }
  EXPECT_EQ(c.node->phase(), CoordinatorPhase::kFaulted);
  EXPECT_EQ(c.node->rejoined_ns(), rejoined);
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

namespace cdpr::coordinator {
namespace {

// --- A named gauge: the fallback to planned tension, or the stop -------------------------------------------

// Two following winches whose cross-check names winch 2's gauge once `named` (150 N off).
struct NamedGaugeBench : Bench {
  explicit NamedGaugeBench(bool fall_back) : Bench(false, CoordinatorConfig{}.resume_ramp_s, false, fall_back) {
    node->AttachGaugeCheck([this](double, const WinchView*, int, int distrusted_node) {
      ++checks;
      asked_about = distrusted_node;
      return named ? GaugeCheckResult{2, 150.0f} : GaugeCheckResult{};
    });
  }
  // Ticks until the first parameter request is sent (at most `until_ms`), which it returns.
  bool RunUntilARequest(std::int64_t& t_ms, std::int64_t until_ms, protocol::ParameterRequest* request) {
    for (; t_ms < until_ms; ++t_ms) {
      FollowingTick(t_ms);
      protocol::AnyMessage m;
      if (CountSent(protocol::MessageKind::kParameterRequest, &m) > 0) {
        *request = m.as.parameter_request;
        return true;
      }
    }
    return false;
  }
  // Running, the gauge named at once: the fallback's first request.
  void StartNamed(std::int64_t& t_ms, protocol::ParameterRequest* request) {
    StartRunning();
    t_ms = 3;
    named = true;
    ASSERT_TRUE(RunUntilARequest(t_ms, 20, request));
  }
  void Answer(std::uint8_t node_id, const protocol::ParameterRequest& request, protocol::ParameterStatus status) {
    protocol::ParameterResponse r;
    r.command = request.command;
    r.sequence = request.sequence;
    r.key = request.key;
    r.status = status;
    r.value = status == protocol::ParameterStatus::kOk ? request.value : NAN;
    hal::CanFrame f;
    ASSERT_EQ(protocol::Encode(r, node_id, f), hal::Status::kOk);
    ASSERT_TRUE(can.InjectReceive(f));
  }
  bool named = false;
  int checks = 0;
  int asked_about = -1;  // the distrusted node the last check was told of
};

TEST(CoordinatorNamedGauge, FallsBackToPlannedTensionOnItsWinchAndTheRunGoesOn) {
  NamedGaugeBench b(/*fall_back=*/true);
  b.StartRunning();
  std::int64_t t = 3;
  for (; t < 100; ++t) b.FollowingTick(t);
  EXPECT_EQ(b.CountSent(protocol::MessageKind::kParameterRequest), 0);
  b.named = true;
  protocol::ParameterRequest request;
  ASSERT_TRUE(b.RunUntilARequest(t, 110, &request));
  // Named at the exchange that checked: the write goes out at once, to that winch only.
  ASSERT_EQ(b.node->gauge_fallbacks().size(), 1u);
  const GaugeFallback& f = b.node->gauge_fallbacks().front();
  EXPECT_EQ(f.node, 2);
  EXPECT_EQ(f.code, FaultCode::kTensionInconsistent);
  EXPECT_EQ(f.detail, 150.0f);
  EXPECT_EQ(f.time_ns, t * kMs);
  EXPECT_EQ(f.in_force_ns, -1);
  EXPECT_EQ(request.command, protocol::ParameterCommand::kWrite);
  EXPECT_EQ(request.key, protocol::ParameterKey::kFeedbackUse);
  EXPECT_EQ(request.value, 0.0f) << "planned tension";
  EXPECT_TRUE(b.node->gauge_distrusted(2));
  EXPECT_FALSE(b.node->gauge_distrusted(1));
  EXPECT_TRUE(b.node->faults().empty());
  EXPECT_EQ(b.node->phase(), CoordinatorPhase::kRunning);
  // The winch answers ok: in force at the next exchange, and the run streams on to its end.
  b.Answer(2, request, protocol::ParameterStatus::kOk);
  const std::int64_t answered_ns = (t + 1) * kMs;  // read in the next step
  const int checks_at_the_naming = b.checks;
  for (++t; t < 1200; ++t) b.FollowingTick(t);
  EXPECT_GE(b.node->gauge_fallbacks().front().in_force_ns, answered_ns);
  EXPECT_LE(b.node->gauge_fallbacks().front().in_force_ns, answered_ns + b.config.exchange_period_ns);
  // The cross-check needs every gauge: after the fallback it only estimates that cable (told which), and what
  // it still reports names nothing.
  EXPECT_GT(b.checks, checks_at_the_naming);
  EXPECT_EQ(b.asked_about, 2);
  EXPECT_EQ(b.node->gauge_fallbacks().size(), 1u);
  EXPECT_TRUE(b.node->faults().empty());
  EXPECT_TRUE(b.node->done());
}

TEST(CoordinatorNamedGauge, ARefusedFallbackStopsTheRunWithTheNamedFault) {
  NamedGaugeBench b(/*fall_back=*/true);
  std::int64_t t = 0;
  protocol::ParameterRequest request;
  b.StartNamed(t, &request);
  b.Answer(2, request, protocol::ParameterStatus::kWrongState);
  const std::int64_t answered_ms = t;
  for (++t; t < 30 && b.node->faults().empty(); ++t) b.FollowingTick(t);
  ASSERT_EQ(b.node->faults().size(), 1u);
  EXPECT_EQ(b.node->faults()[0].node, 2);
  EXPECT_EQ(b.node->faults()[0].code, FaultCode::kTensionInconsistent);
  EXPECT_EQ(b.node->faults()[0].detail, 150.0f);
  // Seen at the first exchange after the answer.
  EXPECT_LE(b.node->faults()[0].time_ns, answered_ms * kMs + b.config.exchange_period_ns);
  EXPECT_EQ(b.node->phase(), CoordinatorPhase::kFaulted);
}

TEST(CoordinatorNamedGauge, AnUnansweredFallbackIsSentThreeTimesThenStopsTheRun) {
  NamedGaugeBench b(/*fall_back=*/true);
  std::int64_t t = 0;
  protocol::ParameterRequest request;
  b.StartNamed(t, &request);
  const std::int64_t first_ms = t;
  int sends = 1;
  for (++t; t < 400 && b.node->faults().empty(); ++t) {
    b.FollowingTick(t);
    sends += b.CountSent(protocol::MessageKind::kParameterRequest);
  }
  EXPECT_EQ(sends, ParameterWriter<2>::kMaxSends);
  ASSERT_EQ(b.node->faults().size(), 1u);
  EXPECT_EQ(b.node->faults()[0].code, FaultCode::kTensionInconsistent);
  // Given up kResendAfterNs after the last send, seen at the next exchange.
  const std::int64_t given_up_ns = first_ms * kMs + ParameterWriter<2>::kMaxSends * ParameterWriter<2>::kResendAfterNs;
  EXPECT_GE(b.node->faults()[0].time_ns, given_up_ns);
  EXPECT_LE(b.node->faults()[0].time_ns, given_up_ns + b.config.exchange_period_ns + kMs);
}

TEST(CoordinatorNamedGauge, WithoutTheFallbackStopsTheRunAtOnce) {
  NamedGaugeBench b(/*fall_back=*/false);
  b.StartRunning();
  std::int64_t t = 3;
  b.named = true;
  for (; t < 20 && b.node->faults().empty(); ++t) b.FollowingTick(t);
  ASSERT_EQ(b.node->faults().size(), 1u);
  EXPECT_EQ(b.node->faults()[0].node, 2);
  EXPECT_EQ(b.node->faults()[0].code, FaultCode::kTensionInconsistent);
  EXPECT_TRUE(b.node->gauge_fallbacks().empty());
  EXPECT_EQ(b.CountSent(protocol::MessageKind::kParameterRequest), 0);
  EXPECT_EQ(b.node->phase(), CoordinatorPhase::kFaulted);
}

TEST(CoordinatorNamedGauge, ANoisyGaugeFallsBackAndIsNoLongerWatched) {
  NamedGaugeBench b(/*fall_back=*/true);
  b.StartRunning();
  // Winch 1's tension alternates +-100 N: second differences of 400 N, an estimate of 163 N RMS against the
  // 16 N limit, named once a full window (63 differences, 65 readings) is in.
  std::int64_t t = 3;
  protocol::ParameterRequest request{};
  bool requested = false;
  for (int k = 0; t < 1200; ++t, ++k) {
    b.Feedback(1, WinchState::kOperational, b.node->commanded_length_m(1), k % 2 == 0 ? 1100.0f : 900.0f);
    b.Feedback(2, WinchState::kOperational, b.node->commanded_length_m(2));
    if (t % 50 == 0) {
      b.Heartbeat(1, WinchState::kOperational);
      b.Heartbeat(2, WinchState::kOperational);
    }
    b.node->Step(t * kMs);
    protocol::AnyMessage m;
    if (!requested && b.CountSent(protocol::MessageKind::kParameterRequest, &m) > 0) {
      requested = true;
      request = m.as.parameter_request;
      EXPECT_EQ(k + 1, 65) << "feedback frames when named";
      b.Answer(1, request, protocol::ParameterStatus::kOk);
    }
  }
  ASSERT_TRUE(requested);
  ASSERT_EQ(b.node->gauge_fallbacks().size(), 1u);
  EXPECT_EQ(b.node->gauge_fallbacks().front().node, 1);
  EXPECT_EQ(b.node->gauge_fallbacks().front().code, FaultCode::kTensionNoisy);
  // The estimate then: the exponential mean (alpha = T / window = 0.016) of 63 equal squares from 0.
  const double alpha = 0.004 / 0.25;
  const double expected_rms = 400.0 / std::sqrt(6.0) * std::sqrt(1.0 - std::pow(1.0 - alpha, 63));
  EXPECT_NEAR(b.node->gauge_fallbacks().front().detail, expected_rms, 1e-3 * expected_rms);
  EXPECT_GE(b.node->gauge_fallbacks().front().in_force_ns, 0);
  EXPECT_TRUE(b.node->faults().empty()) << "the noisy gauge, distrusted, raises nothing more";
  EXPECT_TRUE(b.node->done());
}

// --- A lost gauge: the winch goes on with planned tension, the coordinator watches its cable --------------

// Two following winches; winch 2 reports its gauge lost. The check's estimate of that cable's tension is
// `statics_n` (what it is asked for is recorded).
struct LostGaugeBench : NamedGaugeBench {
  explicit LostGaugeBench(bool fall_back) : NamedGaugeBench(fall_back) {
    node->AttachGaugeCheck([this](double, const WinchView*, int, int distrusted_node) {
      asked_for = distrusted_node;
      GaugeCheckResult r;
      if (distrusted_node != 0) r.statics_tension_n = statics_n;
      return r;
    });
  }
  // A new node on `config` with the limits [100, 5000] N, holding still for a 10 s trajectory (its gauge check
  // is to be attached).
  void RebuildWithLimits() {
    config.lost_gauge_tension_min_n = 100;
    config.lost_gauge_tension_max_n = 5000;
    node = std::make_unique<CoordinatorNode>(
        config, can,
        [](double, int n, float* l, float* h) {
          for (int i = 0; i < n; ++i) l[i] = 5.0f + static_cast<float>(i), h[i] = 1000.0f;
          return true;
        },
        10.0);
  }
  void ReportLost(std::uint8_t node_id) {
    ActiveFaultReport(node_id, FaultCode::kTensionGaugeLost, WinchState::kOperational, 0.006f);
  }
  // A following tick whose fallback write, if one went out, the winch answers ok.
  void AnsweringTick(std::int64_t t_ms) {
    FollowingTick(t_ms);
    protocol::AnyMessage m;
    if (CountSent(protocol::MessageKind::kParameterRequest, &m) > 0) {
      Answer(m.node, m.as.parameter_request, protocol::ParameterStatus::kOk);
    }
  }
  float statics_n = 1500.0f;
  int asked_for = -1;
};

TEST(CoordinatorLostGauge, TheReportIsAFallbackConfirmedByAWriteAndTheRunGoesOn) {
  LostGaugeBench b(/*fall_back=*/true);
  b.StartRunning();
  std::int64_t t = 3;
  for (; t < 100; ++t) b.FollowingTick(t);
  EXPECT_EQ(b.asked_for, 0) << "no gauge lost: a plain cross-check";
  b.ReportLost(2);
  b.FollowingTick(t);
  ASSERT_EQ(b.node->gauge_fallbacks().size(), 1u);
  const GaugeFallback& f = b.node->gauge_fallbacks().front();
  EXPECT_EQ(f.node, 2);
  EXPECT_EQ(f.code, FaultCode::kTensionGaugeLost);
  EXPECT_EQ(f.detail, 0.006f);
  EXPECT_EQ(f.time_ns, t * kMs);
  protocol::AnyMessage m;
  ASSERT_EQ(b.CountSent(protocol::MessageKind::kParameterRequest, &m), 1);
  EXPECT_EQ(m.as.parameter_request.key, protocol::ParameterKey::kFeedbackUse);
  EXPECT_EQ(m.as.parameter_request.value, 0.0f);
  EXPECT_TRUE(b.node->gauge_distrusted(2));
  b.Answer(2, m.as.parameter_request, protocol::ParameterStatus::kOk);
  for (++t; t < 1200; ++t) b.FollowingTick(t);
  EXPECT_GE(b.node->gauge_fallbacks().front().in_force_ns, 0);
  EXPECT_EQ(b.asked_for, 2) << "the cross-check now estimates the lost gauge's cable";
  EXPECT_EQ(b.node->gauge_fallbacks().front().statics_tension_min_n, 1500.0f);
  EXPECT_EQ(b.node->gauge_fallbacks().front().statics_tension_max_n, 1500.0f);
  EXPECT_TRUE(b.node->faults().empty()) << "within the default limits [0, inf)";
}

// The statics' tension of the lost gauge's cable, less or plus its 50 N bound, against the winch's range
// [100, 5000] N, at its edges.
TEST(CoordinatorLostGauge, ItsCablePossiblyOutsideTheTensionRangeStopsTheRunOnThatNode) {
  struct Case {
    float statics_n;
    FaultCode expected;
  };
  for (const Case c : {Case{150.0f, FaultCode::kNone}, Case{149.9f, FaultCode::kSlackCable},
                       Case{4950.0f, FaultCode::kNone}, Case{4950.1f, FaultCode::kOverTension}}) {
    LostGaugeBench b(/*fall_back=*/true);
    b.RebuildWithLimits();
    b.node->AttachGaugeCheck([&b](double, const WinchView*, int, int distrusted_node) {
      GaugeCheckResult r;
      if (distrusted_node != 0) r.statics_tension_n = b.statics_n, r.statics_tension_bound_n = 50.0f;
      return r;
    });
    b.statics_n = c.statics_n;
    b.StartRunning();
    std::int64_t t = 3;
    b.ReportLost(2);
    for (; t < 200 && b.node->faults().empty(); ++t) b.AnsweringTick(t);
    if (c.expected == FaultCode::kNone) {
      EXPECT_TRUE(b.node->faults().empty()) << c.statics_n;
      continue;
    }
    ASSERT_EQ(b.node->faults().size(), 1u) << c.statics_n;
    EXPECT_EQ(b.node->faults()[0].node, 2);
    EXPECT_EQ(b.node->faults()[0].code, c.expected);
    EXPECT_EQ(b.node->faults()[0].winch_code, FaultCode::kTensionGaugeLost);
    EXPECT_EQ(b.node->faults()[0].detail, c.statics_n);
    EXPECT_EQ(b.node->phase(), CoordinatorPhase::kFaulted);
  }
}

// Where no loop uses the gauges (planned feedback) the cross-check is not run to name one, even one it would
// name; a lost gauge's cable is still watched from the statics.
TEST(CoordinatorLostGauge, WhereTheCrossCheckNamesNoGaugeItStillWatchesALostOnesCable) {
  LostGaugeBench b(/*fall_back=*/true);
  b.config.cross_check_names_gauges = false;
  b.RebuildWithLimits();
  int checks = 0;
  b.node->AttachGaugeCheck([&](double, const WinchView*, int, int distrusted_node) {
    ++checks;
    b.asked_for = distrusted_node;
    GaugeCheckResult r{2, 150.0f};  // names winch 2 when asked to name
    if (distrusted_node != 0) r = GaugeCheckResult{}, r.statics_tension_n = b.statics_n;
    return r;
  });
  b.StartRunning();
  std::int64_t t = 3;
  for (; t < 100; ++t) b.AnsweringTick(t);
  EXPECT_EQ(checks, 0);
  EXPECT_TRUE(b.node->gauge_fallbacks().empty());
  EXPECT_TRUE(b.node->faults().empty());
  b.ReportLost(1);
  b.statics_n = 99.0f;  // below the 100 N minimum
  for (; t < 200 && b.node->faults().empty(); ++t) b.AnsweringTick(t);
  ASSERT_EQ(b.node->gauge_fallbacks().size(), 1u);
  EXPECT_EQ(b.node->gauge_fallbacks().front().node, 1);
  EXPECT_GT(checks, 0);
  EXPECT_EQ(b.asked_for, 1);
  ASSERT_EQ(b.node->faults().size(), 1u);
  EXPECT_EQ(b.node->faults()[0].node, 1);
  EXPECT_EQ(b.node->faults()[0].code, FaultCode::kSlackCable);
  EXPECT_EQ(b.node->faults()[0].winch_code, FaultCode::kTensionGaugeLost);
}

// A gauge the cross-check named, whose winch then reports it lost (a noisy gauge's reading out of its range):
// one fallback, and from the report on its cable is held to the range through the statics.
TEST(CoordinatorLostGauge, ANamedGaugeItsWinchThenLosesHasItsCableWatched) {
  LostGaugeBench b(/*fall_back=*/true);
  b.RebuildWithLimits();
  b.node->AttachGaugeCheck([&b](double, const WinchView*, int, int distrusted_node) {
    GaugeCheckResult r{2, 150.0f};  // names winch 2
    if (distrusted_node != 0) r = GaugeCheckResult{}, r.statics_tension_n = b.statics_n;
    return r;
  });
  b.statics_n = 99.0f;  // below the 100 N minimum
  b.StartRunning();
  std::int64_t t = 3;
  for (; t < 100; ++t) b.AnsweringTick(t);
  ASSERT_EQ(b.node->gauge_fallbacks().size(), 1u);
  EXPECT_EQ(b.node->gauge_fallbacks().front().code, FaultCode::kTensionInconsistent);
  EXPECT_FALSE(b.node->gauge_fallbacks().front().gauge_lost);
  EXPECT_TRUE(b.node->faults().empty()) << "its winch still checks its own reading";
  b.ReportLost(2);
  for (; t < 200 && b.node->faults().empty(); ++t) b.AnsweringTick(t);
  ASSERT_EQ(b.node->gauge_fallbacks().size(), 1u);
  EXPECT_TRUE(b.node->gauge_fallbacks().front().gauge_lost);
  ASSERT_EQ(b.node->faults().size(), 1u);
  EXPECT_EQ(b.node->faults()[0].node, 2);
  EXPECT_EQ(b.node->faults()[0].code, FaultCode::kSlackCable);
}

TEST(CoordinatorLostGauge, WithoutTheFallbackTheReportStopsTheRun) {
  LostGaugeBench b(/*fall_back=*/false);
  b.StartRunning();
  b.ReportLost(2);
  for (std::int64_t t = 3; t < 20 && b.node->faults().empty(); ++t) b.FollowingTick(t);
  ASSERT_EQ(b.node->faults().size(), 1u);
  EXPECT_EQ(b.node->faults()[0].node, 2);
  EXPECT_EQ(b.node->faults()[0].code, FaultCode::kTensionGaugeLost);
  EXPECT_TRUE(b.node->gauge_fallbacks().empty());
  EXPECT_EQ(b.node->phase(), CoordinatorPhase::kFaulted);
}

}  // namespace
}  // namespace cdpr::coordinator
