// What a self-calibration run does (scenario key "self_calibration", docs/calibration.md): the poses it
// holds at, chosen for observability from a candidate grid (calibration/pose_selection.h), how long it holds
// and how much of each hold it discards as settling, the held-out poses it verifies at, and the solver's
// options. Also the plant's gauge offsets the run is to find (a plant truth like "plant_errors").
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "robot/types.h"

namespace cdpr::sim {

struct SelfCalibrationConfig {
  bool enabled = false;
  int poses = 60;  // holds chosen by the greedy design from the candidates below
  // The candidates: a grid of the centre of mass over a box reaching beyond the workspace, each level and
  // tilted by +-candidate_tilt_deg about x, y and z, within the tension bounds narrowed by the margin.
  robot::Vector3 candidate_box_lo{-6.0, -4.5, 0.5}, candidate_box_hi{6.0, 4.5, 4.5};
  Eigen::Vector3i candidate_grid{9, 7, 6};
  double candidate_tilt_deg = 5;
  double tension_margin_n = 200;
  // The heaviest the carried mass may be against mass_kg (a payload known to +-20 %: 1.2): every candidate and
  // every move between holds must keep within the narrowed bounds with it too, since the plan's tensions
  // scale with a mass the run does not know yet. 1: the planned mass only.
  double candidate_mass_factor_max = 1;
  double hold_s = 4;           // at each pose, the settling part included
  double settle_s = 0.5;       // discarded at the start of each hold
  double speed_m_per_s = 0.5;  // the mean speed of a move between two poses (its peak: 1.875 times it)
  int held_out = 20;           // verification poses, uniform in the box below, visited before and after
  robot::Vector3 held_out_box_lo{-3.5, -2.5, 0.8}, held_out_box_hi{3.5, 2.5, 3.0};
  double held_out_tilt_deg = 3;
  std::uint64_t held_out_seed = 1001;
  bool solve_sensor_offsets = true;
  // The gauges' gains as unknowns, with the platform's statics at every hold (calibration/solver.h).
  bool solve_gauge_gains = false;
  // The pose design also weighs the static error it predicts over a level 3 x 3 x 2 grid of the held-out box
  // (calibration/pose_selection.h, StaticErrorDesign).
  bool design_for_static_error = false;
  int max_iterations = 100;
  // The plant's gauges: each tension gauge's offset uniform in +-tension_offset_max_n, each slope sensor's in
  // +-slope_offset_max_rad, each tension gauge's gain error in +-tension_gain_max, drawn from offset_seed
  // (the robustness envelope's: 30 N, 2 mrad, 0.01).
  double tension_offset_max_n = 0, slope_offset_max_rad = 0, tension_gain_max = 0;
  std::uint64_t offset_seed = 1;
};

}  // namespace cdpr::sim
