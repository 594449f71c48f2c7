// The cable's EA0 written while the winch runs (the coordinator's calibration): where the write is taken,
// that it enters without a step in the target length, that the correction then is the one with the new
// EA0 (against the oracle of cable_oracle_test.h, which shares no code with the controller), that it is
// stored, and that a refused or bad write changes nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "cable_oracle_test.h"
#include "winch/feedback_correction.h"
#include "winch/winch_controller.h"
#include "winch_bench_test.h"

namespace cdpr::winch {
namespace {

using protocol::ParameterCommand;
using protocol::ParameterKey;
using protocol::ParameterStatus;
using protocol::StateCommandCode;
using testing::CommandFrame;
using testing::ParameterFrame;

constexpr float kDefaultStiffnessN = 287178.5f;     // WinchConfig's EA0
constexpr float kCalibratedStiffnessN = 250000.0f;  // 13 % lower: the calibration of a cable modelled too stiff
constexpr std::uint16_t kStiffnessKey = static_cast<std::uint16_t>(ParameterKey::kCableAxialStiffnessN);
// The target is a float length near 10 m (0.95 um apart): two consecutive targets that the write leaves
// equal in exact arithmetic may still differ by the rounding of each, 2 um together.
constexpr double kRoundingM = 2e-6;
// Settled: 10 s at the estimator's 0.2 Hz leave e^(-2 pi 0.2 10) = 3.5e-6 of a change of its state.
constexpr int kSettleCycles = 10000;

class WinchStiffnessWriteTest : public testing::Bench {
 protected:
  // The plan carries 155 N less tbx than the sensors say: a correction of about -5.4 mm, which EA0 scales.
  WinchStiffnessWriteTest() { setpoint_tbx_n_ = 800.0f; }

  ParameterStatus Write(float stiffness_n) { return WriteParameter(ParameterKey::kCableAxialStiffnessN, stiffness_n); }
  ParameterStatus Commit() {
    Inject(ParameterFrame(node_, ParameterCommand::kCommit, ParameterKey::kNone, 0.0f));
    Cycle();
    return sent_.last_parameter_response.status;
  }
  void CyclesToTheNextSync() {
    while (cycle_ % 4 != 0) Cycle();
  }
  // L0(tbx used, B) - L0(tbx planned, B) for a cable of `stiffness_n`, B where that cable ends with the
  // sensors' readings and the encoder's length; settled, the tbx used is the measured one (blend: that
  // share of the difference).
  double ExpectedCorrection(float stiffness_n) {
    WinchConfig c = controller_->config();
    c.axial_stiffness_n = stiffness_n;
    const testing::ExactCable cable = testing::MeasuredCable(plant_, c);
    const cable_reference::Quad weight = c.feedback_use == FeedbackUse::kBlend ? c.feedback_blend : 1.0f;
    const cable_reference::Quad planned = setpoint_tbx_n_;
    const cable_reference::Quad used = planned + weight * (cable.horizontal_force_n - planned);
    return double(testing::LiteralUnstrainedLength(used, cable, c) -
                  testing::LiteralUnstrainedLength(planned, cable, c));
  }
  bool Stored(float& value) const { return plant_.storage.Read(kStiffnessKey, value) == hal::Status::kOk; }
  void ExpectUnchanged() {
    EXPECT_EQ(controller_->config().axial_stiffness_n, kDefaultStiffnessN);
    EXPECT_EQ(controller_->axial_stiffness_in_force_n(), kDefaultStiffnessN);
    float stored = 0.0f;
    EXPECT_FALSE(Stored(stored)) << stored;
  }
};

// --- Accepted where it is safe ---------------------------------------------------------------------------

// Measured and blend feedback: both correct the length from the estimator's state.
class WinchStiffnessWriteFeedbackTest : public WinchStiffnessWriteTest,
                                        public ::testing::WithParamInterface<FeedbackUse> {
 protected:
  WinchStiffnessWriteFeedbackTest() { config_.feedback_use = GetParam(); }
};

INSTANTIATE_TEST_SUITE_P(MeasuredAndBlend, WinchStiffnessWriteFeedbackTest,
                         ::testing::Values(FeedbackUse::kMeasuredTension, FeedbackUse::kBlend));

TEST_P(WinchStiffnessWriteFeedbackTest, WhileTrackingEntersWithoutAStepInTheTarget) {
  BootToOperational();
  Cycles(kSettleCycles);
  const double old_correction = Correction();
  ASSERT_NEAR(old_correction, ExpectedCorrection(kDefaultStiffnessN), 3e-6);
  // Taken all at once the new EA0 would step the target by this much: the test below would see it.
  const double full_change = ExpectedCorrection(kCalibratedStiffnessN) - old_correction;
  ASSERT_GT(std::abs(full_change), 3e-4);

  struct Commanded {
    double target_m;
    bool exchange;  // the cycle took a Sync: the estimator's update
  };
  std::vector<Commanded> cycles;
  const auto record = [&] {
    cycles.push_back(Commanded{controller_->last_cycle().target_length_m, (cycle_ - 1) % 4 == 0});
  };
  record();
  while (cycle_ % 4 != 2) {  // a write between two Syncs: taken in the next exchange cycle
    Cycle();
    record();
  }
  EXPECT_EQ(Write(kCalibratedStiffnessN), ParameterStatus::kOk);
  EXPECT_EQ(sent_.last_parameter_response.value, kCalibratedStiffnessN);
  EXPECT_EQ(controller_->config().axial_stiffness_n, kCalibratedStiffnessN);
  record();
  std::size_t taken_at = 0;
  for (int i = 0; i < 400; ++i) {
    if (taken_at == 0 && controller_->axial_stiffness_in_force_n() == kCalibratedStiffnessN) {
      taken_at = cycles.size() - 1;
    }
    Cycle();
    record();
  }
  const std::size_t written_at = cycles.size() - 401;
  ASSERT_GT(taken_at, written_at);
  ASSERT_LE(taken_at, written_at + 4) << "within an exchange period of the write";
  ASSERT_TRUE(cycles[taken_at].exchange);
  ASSERT_EQ(controller_->state(), WinchState::kOperational);
  // The cycle that takes the new EA0 commands what the old one would have: only rounding apart. Between
  // exchange cycles the estimator rests and the cable is at rest: the target moves by rounding alone, before
  // the write and after it (the forward model's cable end moves with EA0: taken in the cycle, not after).
  // In each exchange cycle from there the estimator moves its state towards the new correction by alpha of
  // what is left, so no step exceeds alpha |full change| (plus the rounding).
  EXPECT_LE(std::abs(cycles[taken_at].target_m - cycles[taken_at - 1].target_m), kRoundingM);
  const double alpha = EstimatorGain(config_.feedback_bandwidth_hz, 0.004f);
  double largest_step = 0.0;
  for (std::size_t i = 1; i < cycles.size(); ++i) {
    const double step = std::abs(cycles[i].target_m - cycles[i - 1].target_m);
    if (!cycles[i].exchange) {
      EXPECT_LE(step, kRoundingM) << "cycle " << i << ", taken at " << taken_at;
    }
    largest_step = std::max(largest_step, step);
  }
  EXPECT_LE(largest_step, alpha * std::abs(full_change) + kRoundingM);
  EXPECT_LT(largest_step, 0.01 * std::abs(full_change));
}

TEST_P(WinchStiffnessWriteFeedbackTest, AfterTheTransitionTheCorrectionIsTheNewStiffness) {
  BootToOperational();
  Cycles(kSettleCycles);
  CyclesToTheNextSync();
  ASSERT_EQ(Write(kCalibratedStiffnessN), ParameterStatus::kOk);  // with the Sync: taken in this cycle
  EXPECT_EQ(controller_->axial_stiffness_in_force_n(), kCalibratedStiffnessN);
  Cycles(kSettleCycles);
  ASSERT_EQ(controller_->state(), WinchState::kOperational);
  // As the existing correction tests: both sides are float sums near 10 m, the derivative's error < 1 um.
  EXPECT_NEAR(Correction(), ExpectedCorrection(kCalibratedStiffnessN), 3e-6);
  EXPECT_GT(std::abs(Correction() - ExpectedCorrection(kDefaultStiffnessN)), 3e-4);
}

TEST_F(WinchStiffnessWriteTest, InHoldIsTakenAtOnce) {
  BootToOperational();
  Command(StateCommandCode::kHold);
  ASSERT_EQ(controller_->state(), WinchState::kHold);
  EXPECT_EQ(Write(kCalibratedStiffnessN), ParameterStatus::kOk);
  EXPECT_EQ(controller_->axial_stiffness_in_force_n(), kCalibratedStiffnessN);
  EXPECT_TRUE(plant_.drum.GetStatus().brake_engaged);
  // The start resynchronises to the drum and runs with the new EA0.
  Command(StateCommandCode::kEnterOperational);
  ASSERT_EQ(controller_->state(), WinchState::kOperational);
  Cycles(kSettleCycles);
  EXPECT_NEAR(Correction(), ExpectedCorrection(kCalibratedStiffnessN), 3e-6);
}

TEST_F(WinchStiffnessWriteTest, InPreOperationalAsEveryKey) {
  Boot();
  ASSERT_EQ(controller_->state(), WinchState::kPreOperational);
  EXPECT_EQ(Write(kCalibratedStiffnessN), ParameterStatus::kOk);
  EXPECT_EQ(controller_->axial_stiffness_in_force_n(), kCalibratedStiffnessN);
}

TEST_F(WinchStiffnessWriteTest, InFaultAsEveryKeyToRepair) {
  BootToOperational();
  plant_.tension.Set(std::nanf(""));
  Cycle();
  ASSERT_EQ(controller_->state(), WinchState::kFault);
  EXPECT_EQ(Write(kCalibratedStiffnessN), ParameterStatus::kOk);
  EXPECT_EQ(controller_->axial_stiffness_in_force_n(), kCalibratedStiffnessN);
}

TEST_F(WinchStiffnessWriteTest, WithPlannedFeedbackIsTakenAtOnceAndLeavesTheTarget) {
  config_.feedback_use = FeedbackUse::kPlannedTension;
  BootToOperational();
  Cycles(20);
  EXPECT_EQ(Write(kCalibratedStiffnessN), ParameterStatus::kOk);
  EXPECT_EQ(controller_->axial_stiffness_in_force_n(), kCalibratedStiffnessN);
  const CycleRecord& r = controller_->last_cycle();
  EXPECT_EQ(r.target_length_m, r.setpoint_length_m);
}

TEST_F(WinchStiffnessWriteTest, LeftForHoldBeforeTheLoopTookItIsTakenAtOnce) {
  BootToOperational();
  Cycles(40);
  while (cycle_ % 4 != 1) Cycle();  // no Sync in this cycle: the loop would take the write at the next one
  Inject(CommandFrame(StateCommandCode::kHold));
  EXPECT_EQ(Write(kCalibratedStiffnessN), ParameterStatus::kOk);
  ASSERT_EQ(controller_->state(), WinchState::kHold);
  EXPECT_EQ(controller_->axial_stiffness_in_force_n(), kCalibratedStiffnessN);
}

// --- Stored -------------------------------------------------------------------------------------------------

TEST_F(WinchStiffnessWriteTest, IsStagedWhileOperationalCommittedInHoldAndReadBackAtBoot) {
  BootToOperational();
  Cycles(100);
  ASSERT_EQ(Write(kCalibratedStiffnessN), ParameterStatus::kOk);
  float stored = 0.0f;
  ASSERT_TRUE(Stored(stored));
  EXPECT_EQ(stored, kCalibratedStiffnessN);
  // A commit is one flash erase-write, longer than a control period: not while operational.
  EXPECT_EQ(Commit(), ParameterStatus::kWrongState);
  EXPECT_EQ(plant_.storage.commit_count(), 0u);
  Command(StateCommandCode::kHold);
  EXPECT_EQ(Commit(), ParameterStatus::kOk);
  EXPECT_EQ(plant_.storage.commit_count(), 1u);
  plant_.storage.PowerCycle();
  Boot();
  ASSERT_EQ(controller_->state(), WinchState::kPreOperational);
  EXPECT_EQ(controller_->config().axial_stiffness_n, kCalibratedStiffnessN);
  EXPECT_EQ(controller_->axial_stiffness_in_force_n(), kCalibratedStiffnessN);
}

// --- Refused where it is not safe, and bad values -------------------------------------------------------

TEST_F(WinchStiffnessWriteTest, WhileTheReferenceRunsAtItsLimitsIsTakenWithoutAStep) {
  // The whole tension error used at once: no estimator steps, the correction moves only with the cable end
  // as the drum pays in (about 1 um per cycle at 2 m/s), so it moves by the same amount in consecutive cycles.
  config_.feedback_direct_share = 1.0f;
  plant_.SetLength(10.3, config_);  // 0.3 m from the setpoints: the start approaches them at the limits
  BootToOperational();
  Cycles(190);  // accelerating at the limit: 1 m/s after 0.2 s
  CyclesToTheNextSync();
  Cycle();
  const double before_previous = controller_->last_cycle().target_length_m;
  Cycles(3);
  const double previous = controller_->last_cycle().target_length_m;
  const double full_change = ExpectedCorrection(kCalibratedStiffnessN) - ExpectedCorrection(kDefaultStiffnessN);
  ASSERT_GT(std::abs(full_change), 3e-4);
  EXPECT_EQ(Write(kCalibratedStiffnessN), ParameterStatus::kOk);  // with the Sync: taken in this cycle
  ASSERT_NE(controller_->last_cycle().warnings & warning::kMotionLimited, 0);
  ASSERT_GT(std::abs(controller_->last_cycle().reference_velocity_m_per_s), 0.5f);
  EXPECT_EQ(controller_->axial_stiffness_in_force_n(), kCalibratedStiffnessN);
  // The step into the write's cycle is the step of the cycles before (over three cycles, so /3), within
  // the rounding of the targets.
  const double step = double(controller_->last_cycle().target_length_m) - previous;
  EXPECT_NEAR(step, (previous - before_previous) / 3.0, kRoundingM);
}

// The validity limits set so low that every cycle warns: nu = w xb / tbx, eta = max tension / EA0.
class WinchStiffnessWriteModelInvalidTest : public WinchStiffnessWriteTest,
                                            public ::testing::WithParamInterface<std::uint8_t> {};

TEST_P(WinchStiffnessWriteModelInvalidTest, IsRefusedWhileTheModelWarns) {
  (GetParam() == warning::kNuAboveLimit ? config_.nu_limit : config_.eta_limit) = 1e-6f;
  BootToOperational();
  Cycles(20);
  ASSERT_NE(controller_->last_cycle().warnings & GetParam(), 0);
  EXPECT_EQ(Write(kCalibratedStiffnessN), ParameterStatus::kModelInvalid);
  EXPECT_TRUE(std::isnan(sent_.last_parameter_response.value));
  ExpectUnchanged();
}

INSTANTIATE_TEST_SUITE_P(NuAndEta, WinchStiffnessWriteModelInvalidTest,
                         ::testing::Values(warning::kNuAboveLimit, warning::kEtaAboveLimit));

TEST_F(WinchStiffnessWriteTest, EveryOtherKeyIsRefusedInHoldAsWhileOperational) {
  BootToOperational();
  Command(StateCommandCode::kHold);
  Inject(ParameterFrame(node_, ParameterCommand::kWrite, ParameterKey::kTensionMaxN, 4000.0f));
  Cycle();
  EXPECT_EQ(sent_.last_parameter_response.status, ParameterStatus::kWrongState);
  EXPECT_EQ(controller_->config().tension_max_n, WinchConfig{}.tension_max_n);
  Command(StateCommandCode::kEnterOperational);
  Inject(ParameterFrame(node_, ParameterCommand::kWrite, ParameterKey::kCableWeightPerLengthNPerM, 0.7f));
  Cycle();
  EXPECT_EQ(sent_.last_parameter_response.status, ParameterStatus::kWrongState);
  EXPECT_EQ(controller_->config().weight_per_length_n_per_m, WinchConfig{}.weight_per_length_n_per_m);
}

TEST_F(WinchStiffnessWriteTest, OutOfRangeAndNonFiniteValuesWhileOperationalChangeNothing) {
  BootToOperational();
  Cycles(kSettleCycles);
  struct Case {
    float value;
    ParameterStatus status;
  };
  const Case cases[] = {
      {0.5f, ParameterStatus::kOutOfRange},  // range 1 .. 1e10 N (config.cc)
      {2e10f, ParameterStatus::kOutOfRange},
      {-kCalibratedStiffnessN, ParameterStatus::kOutOfRange},
      {std::nanf(""), ParameterStatus::kNotFinite},
      {std::numeric_limits<float>::infinity(), ParameterStatus::kNotFinite},
  };
  for (const Case& c : cases) {
    const float target_before = controller_->last_cycle().target_length_m;
    EXPECT_EQ(Write(c.value), c.status) << c.value;
    EXPECT_EQ(sent_.last_parameter_response.value, kDefaultStiffnessN) << "the value in force";
    Cycles(4);
    ExpectUnchanged();
    EXPECT_NEAR(controller_->last_cycle().target_length_m, target_before, kRoundingM) << c.value;
  }
  EXPECT_EQ(controller_->state(), WinchState::kOperational);
}

}  // namespace
}  // namespace cdpr::winch
