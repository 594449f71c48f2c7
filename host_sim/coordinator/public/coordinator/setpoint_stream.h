// What a coordinator streams to the winches at each exchange (the SetpointSource of coordinator_node.h): the
// pose of the trajectory at that time planned into per-winch (L0, tbx) by the setpoint planner for the
// payload known then, and, when the winches correct with measured tensions, the null-space length correction
// (setpoint_planner.h) from the tensions the winches last fed back, and, with an EA0 calibration attached,
// its samples over the start hold and the fade to the corrected model's lengths (stiffness_calibration.h).
// Keeps the planners per payload mass and the largest nu and eta planned (papers/000 (21), (36)).
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "coordinator/coordinator_node.h"
#include "coordinator/gauge_residual_monitor.h"
#include "coordinator/setpoint_planner.h"
#include "coordinator/stiffness_calibration.h"
#include "coordinator/trajectory.h"
#include "robot/robot_model.h"

namespace cdpr::coordinator {

static_assert(kMaxWinches <= robot::kMaxCables, "a pose plan holds one cable per winch");

// The coordinator's knowledge of the load: a fixed mass, or a sweep through `sweep_kg`, one step of `step_s`
// each from `start_s` on (clamped to the first and last step outside).
struct MassSchedule {
  double base_kg = 0;
  std::vector<double> sweep_kg;
  double start_s = 0, step_s = 1;
  double At(double t_s) const;
};

struct SetpointStreamConfig {
  LengthModel model = LengthModel::kOrder3;
  // Plan the wrench with the target's linear and angular accelerations (a dynamic platform).
  bool plan_inertial_force = false;
  // Add the null-space correction from the fed-back tensions (measured-tension or blended feedback).
  bool regulate_internal_forces = false;
  double internal_force_gain = 0;  // of NullSpaceLengthCorrection, already scaled by the winches' blend share
  // The fed-back tension errors (measured - planned tbx) are low-passed at this bandwidth before the
  // null-space correction, so that the sensors' noise does not reach every winch's length target through it
  // at the exchange rate; well above the winches' estimator bandwidth (0.2 Hz), whose drift it regulates.
  double internal_force_filter_hz = 2.0;
  // Once one gauge is distrusted (fallen back to planned tension), its cable carries the plan's tension, and
  // the plan's carried mass may be off by the payload's tolerance, which then shows as that cable's stretch.
  // The first settled estimate of the carried mass from the other gauges' statics (the cross-check's fit for
  // that gauge) that they over-determine and that differs from the plan's by more than the gauges' tolerated
  // errors could make it replaces the plan's, faded in over `fallback_mass_fade_s` (smoothstep) from that
  // exchange on.
  // 0: the plan's mass stays. Not where the trajectory ends before the fade and `fallback_mass_settle_s` more
  // have passed (the winches' estimators settling on the new tbx: 3 time constants at their 0.2 Hz), which
  // would leave the hold on a platform still moving to it.
  double fallback_mass_fade_s = 2.0;
  double fallback_mass_settle_s = 2.4;
};

class SetpointStream {
 public:
  // `robot` is the coordinator's model; `trajectory` must outlive the stream.
  SetpointStream(const robot::RobotModel& robot, const Trajectory& trajectory, MassSchedule masses,
                 const SetpointStreamConfig& config);

  // The planner for the mass known at trajectory time `t_s` (one per distinct mass, made on first use).
  const SetpointPlanner& PlannerAt(double t_s);

  // The node whose winch feedback the null-space correction reads (nullptr: no correction). It is read
  // only while the node streams.
  void AttachFeedback(const CoordinatorNode* node) { node_ = node; }
  // An EA0 calibration (enabled, initialised, outliving the stream) fed from the attached node's feedback
  // while the platform is held at `held_pose`; nullptr: none.
  void AttachCalibration(StiffnessCalibration* calibration, const robot::Pose& held_pose) {
    calibration_ = calibration;
    held_pose_ = held_pose;
  }

  // The gauges' cross-check through the statics at the target of each exchange (outliving the stream;
  // nullptr: none), as the CoordinatorNode's GaugeCheck. A gap in the checks (a winch not operational, a
  // stop) starts the monitor's filter over.
  void AttachGaugeResidual(GaugeResidualMonitor* monitor) { residual_ = monitor; }
  GaugeCheck AsGaugeCheck();

  // The setpoints of `winch_count` winches at trajectory time `t_s`; false when the pose cannot be planned
  // (plan_error() then says why).
  bool Setpoints(double t_s, int winch_count, float* unstrained_length_m, float* horizontal_tension_n);
  // Setpoints() as the CoordinatorNode's source; the stream must outlive the node.
  SetpointSource AsSource();

  // The carried mass the plan has faded to after a fallback (config_.fallback_mass_fade_s; NaN: none).
  double fallback_mass_kg() const { return fallback_mass_from_s_ < 0 ? NAN : fallback_mass_kg_; }

  double nu_max() const { return nu_max_; }
  double eta_max() const { return eta_max_; }
  const std::string& plan_error() const { return plan_error_; }

 private:
  using PlannerCache = std::map<double, std::unique_ptr<SetpointPlanner>>;
  const SetpointPlanner& PlannerIn(PlannerCache& cache, const robot::RobotModel& model, double t_s);
  const SetpointPlanner& PlannerFor(PlannerCache& cache, const robot::RobotModel& model, double mass_kg);
  // The target's pose planned by `planner`, with the planned motion's inertia where the stream plans it.
  bool PlanPose(const SetpointPlanner& planner, const TrajectorySample& target, PosePlan* plan);
  void TakeFallbackMass(double t_s, const GaugeResidualVerdict& v, int cable, double planned_kg);
  void SampleCalibration(double t_s, int winch_count);
  GaugeCheckResult CheckGauges(double t_s, const WinchView* winches, int count, int distrusted_node);
  // `plan` faded towards the plan for the carried mass the statics gave after a fallback.
  bool FadeToFallbackMass(double t_s, const TrajectorySample& target, const robot::RobotModel& model, int winch_count,
                          PosePlan* plan);
  // `plan` planned by the configured model, or by the calibration's corrected one as it fades in.
  bool Plan(double t_s, int winch_count, const TrajectorySample& target, PosePlan* plan,
            const robot::RobotModel** model);

  robot::RobotModel robot_;
  const Trajectory& trajectory_;
  MassSchedule masses_;
  SetpointStreamConfig config_;
  PlannerCache planners_, corrected_planners_;
  const CoordinatorNode* node_ = nullptr;
  StiffnessCalibration* calibration_ = nullptr;
  GaugeResidualMonitor* residual_ = nullptr;
  double residual_checked_at_s_ = -1;  // < 0: never
  // The carried mass from the statics after a fallback (config_.fallback_mass_fade_s), from when it fades in
  // (< 0: not yet), and its planners.
  double fallback_mass_kg_ = 0;
  double fallback_mass_from_s_ = -1;
  PlannerCache fallback_mass_planners_;
  robot::Pose held_pose_;
  std::array<std::uint32_t, kMaxWinches> calibration_seen_{};
  std::array<double, kMaxWinches> filtered_error_n_{};  // the null-space term's low-passed tbx errors
  double filtered_at_s_ = -1;                           // their time (< 0: not started)
  double nu_max_ = 0, eta_max_ = 0;
  std::string plan_error_;
};

}  // namespace cdpr::coordinator
