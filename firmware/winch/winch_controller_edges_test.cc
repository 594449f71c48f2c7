// The controller's deadlines, counters and refusals at their exact edges, through its public API and the
// HAL fakes only: every timeout is checked one control period before it expires (no fault) and in the
// period it does (the fault, with the age as its detail), so a deadline one period late fails; the sequence
// counters of the winch's heartbeats and fault reports step by one and wrap at 16; a drive that refuses a
// velocity command, or a brake that will not release at the start, stops the winch with a drive fault. The blend of
// measured and planned tension is checked on both correction paths against the __float128 oracle of
// cable_oracle_test.h.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "cable/length_sensitivity.h"
#include "cable_oracle_test.h"
#include "winch/winch_controller.h"
#include "winch_bench_test.h"

namespace cdpr::winch {
namespace {

using protocol::StateCommandCode;
using testing::CommandFrame;
using testing::HeartbeatFrame;
using testing::SetpointFrame;

constexpr std::uint8_t kNode = 5;
constexpr std::int64_t kMs = 1'000'000;
// The default configuration's timeouts, by hand: 0.02 s, 0.3 s, 0.005 s, and the heartbeat's 100 ms period.
constexpr std::int64_t kSetpointTimeoutNs = 20 * kMs;
constexpr std::int64_t kHeartbeatTimeoutNs = 300 * kMs;
constexpr std::int64_t kSensorTimeoutNs = 5 * kMs;
constexpr std::int64_t kWinchHeartbeatPeriodNs = 100 * kMs;

class WinchEdgeTest : public testing::Bench {
 protected:
  WinchEdgeTest() : Bench(kNode) {}
};

// --- Timeouts at their edges -----------------------------------------------------------------------------

TEST_F(WinchEdgeTest, SetpointTimeoutExpiresOnePeriodAfterTwentyMilliseconds) {
  const std::int64_t start = Start();  // starting counts as the newest setpoint
  CyclesOperationalUntil(start + kSetpointTimeoutNs, start);
  EXPECT_TRUE(sent_.FaultReports().empty());
  Cycle();  // 21 ms without a setpoint
  ExpectStoppedOnceFor(WinchState::kHold, FaultCode::kSetpointTimeout, 0.021f);
}

TEST_F(WinchEdgeTest, EachAcceptedSetpointRestartsTheSetpointTimeout) {
  Start();
  for (int i = 0; i < 10; ++i) Cycle();
  SendSetpoint();
  Cycle();
  ASSERT_EQ(controller_->counters().setpoints_accepted, 1u);
  const std::int64_t accepted = Now();
  CyclesOperationalUntil(accepted + kSetpointTimeoutNs, accepted);
  Cycle();
  ExpectStoppedOnceFor(WinchState::kHold, FaultCode::kSetpointTimeout, 0.021f);
}

TEST_F(WinchEdgeTest, CoordinatorHeartbeatTimeoutExpiresOnePeriodAfterThreeHundredMilliseconds) {
  Start();
  // Setpoints keep coming every 4 ms; the heartbeat of Start() is the last one.
  CyclesOperationalUntil(last_heartbeat_ns_ + kHeartbeatTimeoutNs, last_heartbeat_ns_, true);
  EXPECT_TRUE(sent_.FaultReports().empty());
  SendSetpoint();
  Cycle();
  ExpectStoppedOnceFor(WinchState::kHold, FaultCode::kCoordinatorHeartbeatLost, 0.301f);
}

TEST_F(WinchEdgeTest, StartIsAcceptedWhileTheHeartbeatIsExactlyAsOldAsItsTimeout) {
  Boot();
  Inject(HeartbeatFrame(0));
  Cycle();
  const std::int64_t heartbeat = Now();
  while (Now() < heartbeat + kHeartbeatTimeoutNs - kPeriodNs) Cycle();
  Inject(CommandFrame(StateCommandCode::kEnterOperational));
  Cycle();  // the command is taken in the cycle at heartbeat + 300 ms
  EXPECT_EQ(controller_->state(), WinchState::kOperational);
  EXPECT_EQ(controller_->counters().commands_rejected, 0u);
}

TEST_F(WinchEdgeTest, StartIsRefusedOnePeriodAfterTheHeartbeatTimeout) {
  Boot();
  Inject(HeartbeatFrame(0));
  Cycle();
  const std::int64_t heartbeat = Now();
  while (Now() < heartbeat + kHeartbeatTimeoutNs) Cycle();
  Inject(CommandFrame(StateCommandCode::kEnterOperational));
  Cycle();  // at heartbeat + 301 ms
  EXPECT_EQ(controller_->state(), WinchState::kPreOperational);
  EXPECT_EQ(controller_->counters().commands_rejected, 1u);
}

TEST_F(WinchEdgeTest, TensionSensorGoesStaleOnePeriodAfterFiveMilliseconds) {
  const std::int64_t last_sample = Start();
  plant_.tension.SetResult(hal::Status::kUnavailable);
  CyclesOperationalUntil(last_sample + kSensorTimeoutNs, last_sample);
  EXPECT_TRUE(controller_->last_cycle().measurements_valid);  // the last sample is 5 ms old: still valid
  Cycle();
  ExpectStoppedOnceFor(WinchState::kFault, FaultCode::kTensionSensorStale, 0.006f);
  EXPECT_FALSE(controller_->last_cycle().measurements_valid);
}

// --- Sequence counters -----------------------------------------------------------------------------------

TEST_F(WinchEdgeTest, HeartbeatsEveryHundredMillisecondsWithConsecutiveSequenceNumbersThatWrapAtSixteen) {
  Boot();
  const std::int64_t boot = Now();
  for (int i = 0; i < 1800; ++i) Cycle();  // 1.8 s: the boot's heartbeat and 18 more
  std::vector<testing::Sent> heartbeats;
  for (const testing::Sent& s : sent_.all) {
    if (s.message.kind == protocol::MessageKind::kWinchHeartbeat) heartbeats.push_back(s);
  }
  ASSERT_EQ(heartbeats.size(), 19u);
  for (std::size_t k = 0; k < heartbeats.size(); ++k) {
    EXPECT_EQ(heartbeats[k].time_ns, boot + static_cast<std::int64_t>(k) * kWinchHeartbeatPeriodNs) << k;
    EXPECT_EQ(heartbeats[k].message.as.winch_heartbeat.sequence, k % 16) << k;  // 0..15, 0, 1, 2
    EXPECT_EQ(heartbeats[k].message.node, kNode);
  }
}

TEST_F(WinchEdgeTest, FaultReportsCarryConsecutiveSequenceNumbersThatWrapAtSixteen) {
  Start();
  // Nine slack-cable holds, each cleared by a start: 18 reports (raised, cleared), sequence 0..15, 0, 1.
  for (int i = 0; i < 9; ++i) {
    plant_.tension.Set(50.0f);
    Cycle();
    ASSERT_EQ(controller_->state(), WinchState::kHold);
    plant_.tension.Set(kTension);
    Inject(HeartbeatFrame(static_cast<std::uint8_t>(i + 1)));
    Inject(CommandFrame(StateCommandCode::kEnterOperational));
    Cycle();
    ASSERT_EQ(controller_->state(), WinchState::kOperational);
  }
  const auto reports = sent_.FaultReports();
  ASSERT_EQ(reports.size(), 18u);
  for (std::size_t k = 0; k < reports.size(); ++k) {
    EXPECT_EQ(reports[k].sequence, k % 16) << k;
    EXPECT_EQ(reports[k].active, k % 2 == 0) << k;
    EXPECT_EQ(reports[k].fault_code, FaultCode::kSlackCable) << k;
  }
  EXPECT_EQ(controller_->fault_counters().count(FaultCode::kSlackCable), 9);
}

TEST_F(WinchEdgeTest, CoordinatorHeartbeatGapsAreCountedExactlyAcrossTheWrap) {
  Boot();
  const auto observe = [&](std::uint8_t sequence) {
    Inject(HeartbeatFrame(sequence));
    Cycle();
    return controller_->counters().heartbeats_lost;
  };
  EXPECT_EQ(observe(14), 0u);  // the first one after boot: nothing to compare with
  EXPECT_EQ(observe(15), 0u);
  EXPECT_EQ(observe(0), 0u);   // 15 -> 0: one step across the wrap
  EXPECT_EQ(observe(3), 2u);   // 1 and 2 lost
  EXPECT_EQ(observe(3), 2u);   // a duplicate is not a loss
  EXPECT_EQ(observe(1), 15u);  // 3 -> 1 wraps: 4..15 and 0 lost (13)
}

// --- The drive refusing a command ------------------------------------------------------------------------

TEST_F(WinchEdgeTest, ABrakeThatWillNotReleaseAtTheStartIsADriveFault) {
  Boot();
  heartbeats_running_ = true;
  Inject(testing::HeartbeatFrame(0));
  Cycle();
  plant_.drum.RefuseBrakeRelease(hal::Status::kInternal);
  Command(StateCommandCode::kEnterOperational);
  EXPECT_EQ(controller_->state(), WinchState::kFault);
  EXPECT_EQ(controller_->fault(), FaultCode::kDriveFault);
  EXPECT_EQ(sent_.last_fault_report.fault_code, FaultCode::kDriveFault);
  // Refused at the start itself, before any speed was commanded: no speed in the detail (a start that let
  // the refusal pass would fault one step later, on the speed command the braked drive refuses).
  EXPECT_TRUE(std::isnan(sent_.last_fault_report.detail)) << sent_.last_fault_report.detail;
  EXPECT_EQ(controller_->fault_counters().count(FaultCode::kDriveFault), 1);
  EXPECT_FALSE(plant_.drum.GetStatus().enabled);
}

TEST_F(WinchEdgeTest, DriveThatRefusesTheVelocityCommandFaultsNamingTheCommand) {
  Start();
  for (int i = 0; i < 8; ++i) {
    if (i % 4 == 0) SendSetpoint();
    Cycle();
  }
  ASSERT_EQ(controller_->state(), WinchState::kOperational);
  // The drive's own brake engages (a safety relay): it answers the next command with kFailedPrecondition.
  // The drive reports no drive fault, so only the refused command can tell the controller.
  ASSERT_EQ(plant_.drum.SetBrake(true), hal::Status::kOk);
  ASSERT_FALSE(plant_.drum.GetStatus().drive_fault);
  const std::uint32_t commands = plant_.drum.command_count();
  Cycle();
  const float refused = controller_->last_cycle().drum_velocity_rad_per_s;
  ExpectStoppedOnceFor(WinchState::kFault, FaultCode::kDriveFault, refused);
  EXPECT_EQ(plant_.drum.command_count(), commands);  // the command was not taken
  EXPECT_FALSE(plant_.drum.GetStatus().enabled);
}

TEST_F(WinchEdgeTest, VelocityCommandClampedByTheDriveIsNotAFault) {
  plant_.drum = hal::testing::FakeDrumActuator{100.0f, 0.5f};  // 0.5 rad/s = 34 mm/s at the drum
  Start();
  // A 5 cm step: the reference accelerates at 5 m/s^2, the drum command passes 0.5 rad/s in the 8th cycle.
  const float target = static_cast<float>(plant_.Length(config_)) + 0.05f;
  bool clamped = false;
  for (int i = 0; i < 40 && !clamped; ++i) {
    if (i % 4 == 0) Inject(SetpointFrame(kNode, target, setpoint_tbx_n_, setpoint_sequence_++));
    Cycle();
    clamped = controller_->last_cycle().drum_velocity_rad_per_s > 0.5f;
  }
  ASSERT_TRUE(clamped);
  EXPECT_EQ(controller_->state(), WinchState::kOperational);  // kOutOfRange: saturated, not refused
  EXPECT_EQ(plant_.drum.last_velocity_rad_per_s(), 0.5f);
  EXPECT_TRUE(sent_.FaultReports().empty());
}

// --- Blend on both correction paths ----------------------------------------------------------------------

// feedback_use 2 (blend 0.25, direct share 1): tbx used = planned + 0.25 (measured - planned), and the target
// is corrected by L0(used, B) - L0(planned, B), here from the oracle (Irvine's B from the readings, literal
// (31) in __float128). Which of the controller's two paths a case takes is checked with the library's own
// error estimate (a precondition, not the expected value).
class BlendCorrectionTest : public WinchEdgeTest {
 protected:
  static constexpr float kBlend = 0.25f;
  BlendCorrectionTest() {
    config_.feedback_use = FeedbackUse::kBlend;
    config_.feedback_blend = kBlend;
    config_.feedback_direct_share = 1.0f;
  }
  void Run() {
    Start();
    for (int i = 0; i < 20; ++i) {
      if (i % 4 == 0) SendSetpoint();
      Cycle();
    }
    ASSERT_EQ(controller_->state(), WinchState::kOperational);
  }
  // (correction by the controller, by the oracle, the error estimate of the derivative path)
  void Check(bool expect_derivative_path) {
    const CycleRecord& r = controller_->last_cycle();
    const testing::ExactCable cable = testing::MeasuredCable(plant_, config_);
    const testing::Quad used = setpoint_tbx_n_ + kBlend * (cable.horizontal_force_n - setpoint_tbx_n_);
    const double expected = double(testing::LiteralUnstrainedLength(used, cable, config_) -
                                   testing::LiteralUnstrainedLength(setpoint_tbx_n_, cable, config_));
    cable::LengthChange<float> change{0.0f, 0.0f};
    ASSERT_EQ(cable::UnstrainedLengthChange(
                  setpoint_tbx_n_, float(used), r.estimated_end,
                  cable::CableProperties<float>{config_.weight_per_length_n_per_m, config_.axial_stiffness_n},
                  config_.model_order, &change),
              cable::Status::kOk);
    if (expect_derivative_path) {
      ASSERT_LE(change.error_estimate_m, 1e-6f);
    } else {
      ASSERT_GT(change.error_estimate_m, 1e-6f);
    }
    // Both sides are float sums near 10 m (0.95 um steps).
    EXPECT_NEAR(double(r.target_length_m) - double(r.setpoint_length_m), expected, 3e-6);
    // The measured correction would be four times as large: the blend is not the measured tension.
    EXPECT_GT(std::fabs(expected), 3e-5);
  }
};

TEST_F(BlendCorrectionTest, CloseTensionsOnATautCableTakeTheDerivative) {
  setpoint_tbx_n_ = 935.0f;  // 20 N below the 955.3 N the sensors imply
  Run();
  Check(true);
}

TEST_F(BlendCorrectionTest, FarTensionsOnASaggingCableTakeTwoEvaluations) {
  config_.weight_per_length_n_per_m = 15.0f;  // nu about 0.75
  config_.tension_min_n = 50.0f;
  plant_.tension.Set(200.0f);
  setpoint_tbx_n_ = 120.0f;  // used 137.7 N
  Run();
  Check(false);
  EXPECT_LT(controller_->last_cycle().target_length_m - controller_->last_cycle().setpoint_length_m, -0.002f);
}

}  // namespace
}  // namespace cdpr::winch
