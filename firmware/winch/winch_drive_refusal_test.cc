// Drive commands the controller must not drop: a brake that will not release at the start, a speed command
// the drive refuses while running, and the sequence counters of what the winch reports about them.
#include <gtest/gtest.h>

#include <cmath>

#include "winch/winch_controller.h"
#include "winch_bench_test.h"

namespace cdpr::winch {
namespace {

using protocol::StateCommandCode;

class WinchDriveRefusalTest : public testing::Bench {};

TEST_F(WinchDriveRefusalTest, ABrakeThatWillNotReleaseAtTheStartIsADriveFault) {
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

TEST_F(WinchDriveRefusalTest, ASpeedCommandRefusedWhileRunningIsADriveFault) {
  BootToOperational();
  // Something else engages the brake: the drive then refuses speed commands (kFailedPrecondition).
  ASSERT_EQ(plant_.drum.SetBrake(true), hal::Status::kOk);
  Cycle();
  EXPECT_EQ(controller_->state(), WinchState::kFault);
  EXPECT_EQ(controller_->fault(), FaultCode::kDriveFault);
  EXPECT_EQ(sent_.last_fault_report.fault_code, FaultCode::kDriveFault);
}

TEST_F(WinchDriveRefusalTest, HeartbeatSequenceCountsSixteenThenWraps) {
  Boot();  // the boot cycle sends heartbeat 0
  ASSERT_EQ(sent_.heartbeats, 1);
  EXPECT_EQ(sent_.last_heartbeat.sequence, 0);
  for (int i = 1; i <= 17; ++i) {
    Cycles(100);
    ASSERT_EQ(sent_.heartbeats, i + 1);
    EXPECT_EQ(sent_.last_heartbeat.sequence, i % 16) << "heartbeat " << i;
  }
}

TEST_F(WinchDriveRefusalTest, FaultReportSequenceStepsByOnePerReport) {
  BootToOperational();
  setpoints_running_ = false;
  Cycles(30);  // setpoint timeout: report 0
  ASSERT_EQ(sent_.fault_reports, 1);
  EXPECT_EQ(sent_.last_fault_report.sequence, 0);
  Command(StateCommandCode::kEnterOperational);  // the hold's cause reported cleared: report 1
  ASSERT_EQ(controller_->state(), WinchState::kOperational);
  ASSERT_EQ(sent_.fault_reports, 2);
  EXPECT_EQ(sent_.last_fault_report.sequence, 1);
  EXPECT_FALSE(sent_.last_fault_report.active);
  Cycles(30);  // report 2
  ASSERT_EQ(sent_.fault_reports, 3);
  EXPECT_EQ(sent_.last_fault_report.sequence, 2);
}

}  // namespace
}  // namespace cdpr::winch
