// A drive that refuses a stop command on the way into hold, fault or pre-operational: the refusal is not
// dropped but latches a drive fault, reported on the bus at once and in every heartbeat, that only a
// restart of the node clears.
#include <gtest/gtest.h>

#include <cmath>

#include "winch/winch_controller.h"
#include "winch_bench_test.h"

namespace cdpr::winch {
namespace {

using protocol::StateCommandCode;

float DetailOf(StopCommand c) { return static_cast<float>(static_cast<int>(c)); }

class WinchStopLatchTest : public testing::Bench {
 protected:
  // The latched drive fault as the bus sees it: the report with the refused command, then the heartbeat.
  void ExpectLatched(StopCommand refused) {
    EXPECT_EQ(controller_->state(), WinchState::kFault);
    EXPECT_EQ(controller_->fault(), FaultCode::kDriveFault);
    EXPECT_TRUE(controller_->drive_fault_latched());
    EXPECT_EQ(sent_.last_fault_report.fault_code, FaultCode::kDriveFault);
    EXPECT_TRUE(sent_.last_fault_report.active);
    EXPECT_EQ(sent_.last_fault_report.state, WinchState::kFault);
    EXPECT_EQ(sent_.last_fault_report.detail, DetailOf(refused));
    const int heartbeats = sent_.heartbeats;
    Cycles(100);  // one heartbeat period
    ASSERT_GT(sent_.heartbeats, heartbeats);
    EXPECT_EQ(sent_.last_heartbeat.state, WinchState::kFault);
    EXPECT_EQ(sent_.last_heartbeat.fault_code, FaultCode::kDriveFault);
  }
};

TEST_F(WinchStopLatchTest, HoldWithABrakeThatRefusesLatchesADriveFaultAndSwitchesTheDriveOff) {
  BootToOperational();
  plant_.drum.RefuseBrake(hal::Status::kInternal);
  Command(StateCommandCode::kHold);
  EXPECT_FALSE(plant_.drum.GetStatus().enabled);  // fault: the power stage off, since the brake is not on
  EXPECT_EQ(controller_->fault_counters().count(FaultCode::kDriveFault), 1);
  ExpectLatched(StopCommand::kBrake);
}

TEST_F(WinchStopLatchTest, HoldFaultWithABrakeThatRefusesReportsTheCauseThenTheDriveFault) {
  BootToOperational();
  plant_.drum.RefuseBrake(hal::Status::kFailedPrecondition);
  setpoints_running_ = false;  // setpoint timeout, a hold fault
  const int reports = sent_.fault_reports;
  Cycles(30);
  EXPECT_EQ(controller_->fault_counters().count(FaultCode::kSetpointTimeout), 1);
  EXPECT_EQ(sent_.fault_reports, reports + 2);  // setpoint_timeout, then drive_fault
  ExpectLatched(StopCommand::kBrake);
}

TEST_F(WinchStopLatchTest, FaultWithADriveThatWillNotSwitchOffLatches) {
  BootToOperational();
  plant_.drum.RefuseDisable(hal::Status::kInternal);
  plant_.tension.Set(std::nanf(""));  // tension_not_finite: a fault
  Cycle();
  EXPECT_EQ(controller_->fault_counters().count(FaultCode::kTensionNotFinite), 1);
  EXPECT_TRUE(plant_.drum.GetStatus().brake_engaged);  // the brake still took
  ExpectLatched(StopCommand::kDisable);
}

TEST_F(WinchStopLatchTest, AWorkingDriveDoesNotLatch) {
  BootToOperational();
  Command(StateCommandCode::kHold);
  EXPECT_EQ(controller_->state(), WinchState::kHold);
  EXPECT_FALSE(controller_->drive_fault_latched());
  EXPECT_EQ(controller_->fault_counters().count(FaultCode::kDriveFault), 0);
}

TEST_F(WinchStopLatchTest, ResetFaultIsRefusedWhileLatched) {
  BootToOperational();
  plant_.drum.RefuseBrake(hal::Status::kInternal);
  Command(StateCommandCode::kHold);
  ASSERT_TRUE(controller_->drive_fault_latched());
  plant_.drum.RefuseBrake(hal::Status::kOk);  // even when the drive answers again: only a restart clears it
  const std::uint32_t rejected = controller_->counters().commands_rejected;
  Command(StateCommandCode::kResetFault);
  EXPECT_EQ(controller_->counters().commands_rejected, rejected + 1);
  EXPECT_EQ(controller_->state(), WinchState::kFault);
  EXPECT_TRUE(controller_->drive_fault_latched());
}

TEST_F(WinchStopLatchTest, ResetNodeClearsTheLatchOnlyWhenTheDriveNowBrakes) {
  BootToOperational();
  plant_.drum.RefuseBrake(hal::Status::kInternal);
  Command(StateCommandCode::kHold);
  ASSERT_TRUE(controller_->drive_fault_latched());
  Command(StateCommandCode::kResetNode);  // the brake still refuses: the boot's stop latches again
  EXPECT_EQ(controller_->state(), WinchState::kFault);
  EXPECT_TRUE(controller_->drive_fault_latched());
  EXPECT_EQ(controller_->fault_counters().count(FaultCode::kDriveFault), 2);

  plant_.drum.RefuseBrake(hal::Status::kOk);
  Command(StateCommandCode::kResetNode);
  EXPECT_EQ(controller_->state(), WinchState::kBoot);
  EXPECT_FALSE(controller_->drive_fault_latched());
  Cycle();
  EXPECT_EQ(controller_->state(), WinchState::kPreOperational);
  EXPECT_TRUE(plant_.drum.GetStatus().brake_engaged);
}

TEST_F(WinchStopLatchTest, BootWithABrakeThatRefusesLatches) {
  plant_.drum.RefuseBrake(hal::Status::kUnavailable);
  controller_.emplace(plant_.Hal(), config_);
  Cycle();
  ExpectLatched(StopCommand::kBrake);
}

}  // namespace
}  // namespace cdpr::winch
