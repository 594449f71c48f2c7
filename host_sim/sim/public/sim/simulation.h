// One simulation run in lockstep: the plant, the coordinator and one winch controller per cable (up to
// kMaxWinches; in this process or each in its own process), all on one bus, every node's clock driven by the
// simulation. Same scenario, seed and options -> byte-identical CSV log.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "sim/scenario.h"

namespace cdpr::sim {

class WinchPool;

struct RunOptions {
  std::string bus_uri = "inproc:sim";
  bool winch_processes = false;  // each winch its own process (the cdpr_sim binary in winch mode)
  std::string winch_executable;  // the binary to start for a winch process
  // Makes the winches instead of the two above (cdpr_sim --winch-image: host_sim/pil/image_pool.h).
  std::function<std::unique_ptr<WinchPool>()> make_winch_pool;
  bool realtime = false;     // pace to the wall clock
  std::string out_dir;       // CSV log there ("" : none)
  std::string can_log_path;  // every frame on the bus as a candump log (sim/can_log.h) ("" : none)
  bool progress = false;     // a progress line on stderr
};

struct FaultRecord {
  double time_s = 0;
  int node = 0;
  std::string code;        // the coordinator's conclusion
  std::string winch_code;  // what the winch reported ("" if nothing)
  double detail = 0;
};

struct Summary {
  std::string scenario, model, feedback, bus, mode, platform;
  double mass_kg = 0;
  double simulated_s = 0, wall_s = 0, realtime_factor = 0;
  bool completed = false;  // the trajectory ran to its end without a fault
  double tracking_max_mm = 0, tracking_rms_mm = 0, final_dx_mm = 0;
  bool has_orientation = false;  // a pose trajectory (trajectory_csv): orientation is tracked too
  double orientation_max_deg = 0, orientation_rms_deg = 0;  // angle of R_target^T R_plant while running
  // max |Pc(t) - Pc(end)| from 3 s after the last waypoint's motion ended to the end of the run (-1: the run
  // ended sooner): what is left of the oscillation and of the estimator's settling.
  double residual_motion_mm = -1;
  // The same window cut at the coordinator's hold (its last streaming tick), about Pc then: the platform under
  // feedback alone. Then how far it moved after the hold (the drums brake at their instantaneous lengths, the
  // sensor noise the correction passed included) and dX at the hold (-1: not completed).
  double residual_motion_under_feedback_mm = -1;
  double motion_after_hold_mm = -1;
  double dx_at_hold_mm = -1;
  double feedback_damping_ratio = -1;  // the margin check's least damping ratio (-1: not computed)
  // The EA0 calibration (scenario "stiffness_calibration"; status "" when it did not run): its status, the
  // estimate EA0_est / EA0_model with its predicted 1-sigma, the whitened residual RMS, the samples.
  std::string stiffness_status, stiffness_message;
  double stiffness_factor = 0, stiffness_factor_sigma = 0, stiffness_residual_rms = 0;
  int stiffness_samples = 0;
  int cable_count = 0;
  std::vector<double> tension_min_n, tension_max_n;  // per cable, over the run
  double tension_bound_min_n = 0, tension_bound_max_n = 0;
  double nu_max = 0, eta_max = 0;
  double bus_load_percent = 0;
  std::uint64_t bus_frames = 0, bus_dropped = 0, bus_duplicated = 0;
  std::uint64_t deadline_misses = 0;
  std::uint64_t can_log_frames = 0;  // lines written to RunOptions::can_log_path
  std::vector<FaultRecord> faults;
  double injected_at_s = -1;                             // the first injected fault (-1: none)
  double detection_latency_s = -1;                       // first fault reported - injected
  double motion_after_detection_mm = -1;                 // max |Pc(t) - Pc(detection)| afterwards
  double first_hold_latency_s = -1;                      // injected -> the first winch in hold or fault
  double all_hold_latency_s = -1;                        // injected -> every live winch in hold or fault
  double speed_at_detection_m_per_s = -1;                // |dPc/dt| of the plant when the fault was reported
  std::vector<int> final_winch_states;                   // protocol::WinchState per node at the end (-1: no process)
  std::vector<std::string> final_winch_faults;           // winch::FaultName per node at the end
  double restart_length_jump_mm = -1;                    // |reference at restart - measured| of the restarted winch
  double plant_s = 0, coordinator_s = 0, winches_s = 0;  // where the wall time went
  std::vector<std::string> warnings;                     // configurations known to go wrong (found before the run)
  std::string error;  // a run that could not go on (plant without equilibrium, bus failure)
};

// 0: completed without faults; 1: faults (the summary says which); 2: the run could not be set up or went
// wrong (error says why).
int RunSimulation(const Scenario& scenario, const RunOptions& options, Summary* summary);

std::string SummaryText(const Summary& s);
std::string SummaryJson(const Summary& s);

// The winch-process side (cdpr_sim --winch-process <fd> <board fd> <slot>): the start handshake on the
// socket `fd`, then one tick per advance of the shared tick board (tick_board.h) until told to quit.
int RunWinchProcess(int fd, int board_fd, int slot);

}  // namespace cdpr::sim
