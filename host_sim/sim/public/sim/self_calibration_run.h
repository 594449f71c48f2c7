// The self-calibration run inside the simulation (scenario key "self_calibration", docs/calibration.md), over
// the CAN bus. The first coordinator moves the platform through the poses chosen for observability
// (calibration/pose_selection.h, on the robot file only), holds at each and averages every winch's feedback
// frames (encoder length, tension, slope) over the hold without its settling part; then it visits the held-out
// poses (the static error before calibration). Once it has held: the solve (elastic catenary, and straight
// cables on the same data), the winches told to go pre-operational, where they take their encoder zero
// (length_at_zero_count_m) and EA0 (axial_stiffness_n) by ParameterRequest, the corrected robot file written.
// A second coordinator, planning with the calibrated robot file, brings the winches back to operation and
// visits the held-out poses again (the static error after). Every figure is against the plant's truth, in the
// frame the calibration fixes (calibration/gauge.h): the coordinator and the solve never see the truth.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "calibration/solver.h"
#include "calibration/synthetic_holds.h"
#include "coordinator/coordinator_node.h"
#include "coordinator/pose_csv.h"
#include "coordinator/setpoint_planner.h"
#include "coordinator/setpoint_stream.h"
#include "coordinator/trajectory.h"
#include "hal/can.h"
#include "protocol/frames.h"
#include "robot/robot_model.h"
#include "sim/plant.h"
#include "sim/scenario.h"
#include "winch/config.h"

namespace cdpr::sim {

// One hold: where, its averaging window in its coordinator's trajectory time, and the sums over it.
struct CalibrationHold {
  robot::Pose commanded;
  double average_from_s = 0, average_to_s = 0;
  int feedback_samples = 0;  // exchanges at which every winch had fed back anew, operational
  std::array<double, robot::kMaxCables> length_sum_m{}, tension_sum_n{}, slope_sum_rad{};
  int plant_samples = 0;                                         // ticks
  robot::Vector3 center_of_mass_sum_m = robot::Vector3::Zero();  // the plant's truth, for the verification
};

// The path of a coordinator through `holds` from the pose `start` (held first for start_hold_s): quintic moves
// at the mean speed and within the acceleration of `limits`, each pose held for hold_s, as pose rows the
// trajectory's splines follow (coordinator/pose_csv.h); each hold's averaging window is set. A move that
// `planner` cannot hold at every tenth of its way goes by way of `via` when both halves can be held.
std::vector<coordinator::PoseSample> PathThrough(const robot::Pose& start, double start_hold_s,
                                                 std::vector<CalibrationHold>* holds, const SelfCalibrationConfig& c,
                                                 const coordinator::ProfileLimits& limits,
                                                 const coordinator::SetpointPlanner& planner, const robot::Pose& via);

// `poses` reordered as a nearest-neighbour tour from the first one (the moves between holds are the run's
// dead time).
std::vector<robot::Pose> NearestNeighbourTour(const std::vector<robot::Pose>& poses);

class SelfCalibrationRun {
 public:
  // Chooses the poses on `file` (what the coordinator knows), draws the plant's gauge offsets into
  // `scenario`'s per-winch sensors and makes its path: the calibration holds, then the held-out ones.
  // `robot_path`: the robot file the corrected one is made from. false with `error` naming what failed.
  bool Prepare(Scenario* scenario, const robot::RobotModel& file, const std::string& robot_path,
               const winch::WinchConfig& shared, const std::string& out_dir, std::string* error);
  // The plant's truth, for the figures only: its robot, its encoder zeros' errors and its drums' zero lengths
  // (each winch's length_at_zero_count_m at the start).
  void SetTruth(const robot::RobotModel& plant_robot, const Scenario& scenario, const double* length_at_zero_m);
  // The simulated time after the first coordinator's trajectory: the writes and the second coordinator's.
  double second_phase_s() const;
  // What Prepare chose from: the candidates within the narrowed bounds (at the heaviest mass too), and the holds.
  std::size_t feasible_candidates() const { return feasible_candidates_; }
  const std::vector<CalibrationHold>& holds() const { return holds_; }

  // One tick at `t_ns` in place of the coordinator's Step: steps the coordinator that has the bus (`first`
  // until the writes are answered, then the second), collects what the holds need, and advances the run.
  // false with `error` when the run cannot go on.
  bool Step(std::int64_t t_ns, coordinator::CoordinatorNode& first, hal::Can& can, const Plant& plant,
            std::string* error);

  bool done() const { return phase_ == Phase::kDone || phase_ == Phase::kRefused; }
  // Calibrated, written and verified: done without a refusal.
  bool ok() const { return phase_ == Phase::kDone && refusal_.empty(); }
  const std::string& refusal() const { return refusal_; }  // "" when ok
  const coordinator::CoordinatorNode* second() const { return second_.get(); }
  const coordinator::Trajectory& second_trajectory() const { return second_trajectory_; }

  // The summary's "calibration" object (JSON text) and its lines of text.
  std::string ReportJson() const;
  std::string ReportText() const;

 private:
  enum class Phase {
    kCollecting,
    kAwaitHold,
    kPreOperational,
    kWriting,  // one key to every winch at a time (writes_), then the next
    kVerifying,
    kDone,
    kRefused
  };
  void Collect(std::int64_t t_ns, const coordinator::CoordinatorNode& node, const Plant& plant,
               std::vector<CalibrationHold>* holds, std::size_t* cursor);
  void Solve();
  bool StartSecondCoordinator(hal::Can& can, std::string* error);
  void Refuse(const std::string& why);
  bool AllAnswered(const coordinator::CoordinatorNode& node, int key_index, const char* what);
  // Write writes_[key_index] to every winch.
  void RequestWrites(coordinator::CoordinatorNode& node, int key_index);
  std::vector<double> StaticErrors(const std::vector<CalibrationHold>& holds) const;

  SelfCalibrationConfig config_;
  Scenario scenario_;  // for the second coordinator's stream and node
  winch::WinchConfig shared_;
  std::string robot_path_, out_dir_, robot_file_written_;
  robot::RobotModel file_;
  robot::MassProperties body_;
  int m_ = 0;
  calibration::SensorNoise design_noise_;
  std::vector<CalibrationHold> holds_, held_out_before_, held_out_after_;
  std::size_t hold_cursor_ = 0, before_cursor_ = 0, after_cursor_ = 0;
  std::vector<coordinator::PoseSample> second_rows_;
  std::array<std::uint32_t, robot::kMaxCables> seen_{};
  std::size_t feasible_candidates_ = 0;
  calibration::PlantTruth truth_;   // in the plant's frame
  calibration::PlantTruth framed_;  // in the calibration's
  calibration::GaugeTransform to_frame_;
  std::array<double, robot::kMaxCables> length_at_zero_m_{};

  Phase phase_ = Phase::kCollecting;
  std::int64_t phase_since_ns_ = 0;
  int commands_sent_ = 0;  // StateCommands to pre-operational
  std::string refusal_;
  std::vector<std::string> skipped_holds_, write_refusals_;
  int samples_per_hold_min_ = 0;
  calibration::SensorNoise noise_;
  calibration::CalibrationResult catenary_, straight_;
  calibration::ParameterErrors errors_, straight_errors_;
  std::vector<double> before_m_, after_m_, straight_after_m_;
  std::vector<double> after_statics_m_;  // the catenary fit's verification by the forward statics, beside the run's
  int writes_ok_ = 0;
  // What the calibration writes, in order: each winch's length at zero count and EA0, and its gauges'
  // calibration where the fit solved it (the offsets, the gains). Per winch and key: what was asked and what
  // the winch answered is in force (NaN: no answer).
  static constexpr int kMaxWrites = 5;
  std::array<protocol::ParameterKey, kMaxWrites> writes_{};
  int write_count_ = 0, write_index_ = 0;
  std::array<std::array<double, kMaxWrites>, robot::kMaxCables> asked_{}, in_force_{};

  coordinator::Trajectory second_trajectory_;
  std::unique_ptr<coordinator::SetpointStream> second_stream_;
  std::unique_ptr<coordinator::CoordinatorNode> second_;
};

}  // namespace cdpr::sim
