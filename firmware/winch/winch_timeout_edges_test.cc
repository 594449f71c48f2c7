// The controller's timeouts at their edges: a deadline reached exactly is not yet missed, one nanosecond
// later (here: the next 1 ms cycle) it is. The timeouts are chosen so that their float seconds convert to
// whole milliseconds exactly (0.02 s -> 20 000 000 ns, 0.25 s -> 250 000 000 ns).
#include <gtest/gtest.h>

#include "winch/winch_controller.h"
#include "winch_bench_test.h"

namespace cdpr::winch {
namespace {

using protocol::StateCommandCode;

class WinchTimeoutEdgesTest : public testing::Bench {
 protected:
  WinchTimeoutEdgesTest() {
    config_.setpoint_timeout_s = 0.02f;
    config_.heartbeat_timeout_s = 0.25f;
  }
};

TEST_F(WinchTimeoutEdgesTest, SetpointTimeoutIsMissedOnlyAfterItsFullLength) {
  BootToOperational();
  CyclesToASetpoint();  // the last setpoint: at t
  setpoints_running_ = false;
  Cycles(20);  // t + 20 ms: exactly at the deadline
  EXPECT_EQ(controller_->state(), WinchState::kOperational);
  Cycle();  // t + 21 ms
  EXPECT_EQ(controller_->state(), WinchState::kHold);
  EXPECT_EQ(controller_->fault(), FaultCode::kSetpointTimeout);
  EXPECT_FLOAT_EQ(sent_.last_fault_report.detail, 0.021f);  // the setpoint's age in s
}

TEST_F(WinchTimeoutEdgesTest, HeartbeatTimeoutIsMissedOnlyAfterItsFullLength) {
  BootToOperational();
  while (cycle_ % 100 != 1) Cycle();  // the cycle that took the newest heartbeat: at t
  heartbeats_running_ = false;
  Cycles(250);  // t + 250 ms
  EXPECT_EQ(controller_->state(), WinchState::kOperational);
  Cycle();
  EXPECT_EQ(controller_->state(), WinchState::kHold);
  EXPECT_EQ(controller_->fault(), FaultCode::kCoordinatorHeartbeatLost);
}

// Start needs a heartbeat no older than heartbeat_timeout_s.
TEST_F(WinchTimeoutEdgesTest, StartIsTakenWithAHeartbeatExactlyTheTimeoutOld) {
  Boot();
  Inject(testing::HeartbeatFrame(0));
  Cycle();  // the heartbeat: at t
  Cycles(249);
  Command(StateCommandCode::kEnterOperational);  // at t + 250 ms
  EXPECT_EQ(controller_->state(), WinchState::kOperational);
}

TEST_F(WinchTimeoutEdgesTest, StartIsRefusedWithAHeartbeatOlderThanTheTimeout) {
  Boot();
  Inject(testing::HeartbeatFrame(0));
  Cycle();
  Cycles(250);
  const std::uint32_t rejected = controller_->counters().commands_rejected;
  Command(StateCommandCode::kEnterOperational);  // at t + 251 ms
  EXPECT_EQ(controller_->state(), WinchState::kPreOperational);
  EXPECT_EQ(controller_->counters().commands_rejected, rejected + 1);
}

}  // namespace
}  // namespace cdpr::winch
