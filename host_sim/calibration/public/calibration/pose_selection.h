// The poses a calibration holds at, chosen for observability before any hold is made. The candidates are a
// grid over the centre of mass's box, each level or tilted about x, y or z; those the planner cannot hold
// within the cables' tension bounds are dropped (the box may reach beyond the workspace: its feasible edge is
// where the cables' directions vary most; the bounds are narrowed by a margin for the plant's errors). From them a
// greedy design picks, one at a time, the pose whose hold most lowers the predicted cost sum over cables of var(zero) /
// Z^2 + var(exit point, per coordinate) / E^2 + var(EA0 factor) / F^2, the variances from the summed information of the
// chosen holds (CableInformation, solver.h) and the scales the targets: Z = 0.2 mm, E = 1.0 mm, F = 0.01. An A-optimal
// design weighted by the targets: D-optimality (the determinant) would favour the well-seen exit points over the weak
// zeros.
#pragma once

#include <string>
#include <vector>

#include "calibration/solver.h"
#include "robot/robot_model.h"

namespace cdpr::calibration {

struct CandidateGrid {
  robot::Vector3 lo = robot::Vector3::Zero(), hi = robot::Vector3::Zero();  // of the centre of mass
  Eigen::Vector3i points{2, 2, 2};                                          // per axis, >= 2
  double tilt_rad = 0;  // each position level and tilted by +-tilt_rad about x, y and z (6-DOF platforms)
  // A candidate must plan within the robot file's tension bounds narrowed by this on each side: the plant's
  // errors move the tensions away from the plan (CoGiRo: 10 mm of exit point or 5 mm of zero against
  // EA0 / L ~ 3e4 N/m are 150-300 N), and a cable that goes slack at a hold tells nothing.
  double tension_margin_n = 200;
};

// The candidates the planner can hold with `body`, in grid order.
std::vector<robot::Pose> FeasibleCandidates(const robot::RobotModel& nominal, const robot::MassProperties& body,
                                            const CandidateGrid& grid);

struct PoseSelection {
  std::vector<robot::Pose> poses;  // in the order chosen
  double predicted_cost = 0;       // the design's cost (above) of the chosen set
};

// The static error's share of the design's cost: at `working_poses` (where the calibrated robot will work, never
// the held-out poses themselves), the centre of mass's static error that each cable unknown's error makes when
// the coordinator plans with it, S_j = d(error at pose j) / d(unknown) by central differences (the plant the robot
// file, planned feedback, synthetic_holds.h's StaticPositionErrors). The design then adds trace(W Cov) /
// static_error_scale_m^2 to its cost, W = mean over the poses of S_j^T S_j: the predicted mean square static
// error over the working poses, against a scale (0.25 mm: half the held-out target). The sensor offsets, gains and
// the mass move no plan and get no weight.
struct StaticErrorDesign {
  std::vector<robot::Pose> working_poses;  // empty: no static-error term
  double static_error_scale_m = 0.25e-3;
};

// `count` poses out of `candidates` (each at most once), their holds predicted on the robot file (the plant =
// the file, no noise) and weighted by `noise`. false with `error` when fewer candidates than `count` can be
// evaluated, or when the static error's sensitivities cannot be computed at a working pose (naming it).
bool SelectPoses(const robot::RobotModel& nominal, const robot::MassProperties& body,
                 const std::vector<robot::Pose>& candidates, int count, const SensorNoise& noise,
                 const CalibrationOptions& options, PoseSelection* out, std::string* error,
                 const StaticErrorDesign& static_error = {});

}  // namespace cdpr::calibration
