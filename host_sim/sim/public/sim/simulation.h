// One simulation run in lockstep: the plant, the coordinator and one winch controller per cable (up to
// kMaxWinches; in this process or each in its own process), all on one bus, every node's clock driven by the
// simulation. Same scenario, seed and options -> byte-identical CSV log.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sim/damping_report.h"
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

// A gauge the coordinator named and its winch's fallback to planned tension (coordinator_node.h).
struct GaugeFallbackRecord {
  double time_s = 0;  // named
  int node = 0;
  std::string code;  // why: tension_noisy, tension_inconsistent or tension_gauge_lost
  // The noise RMS or the estimated error (N); how long the lost gauge was silent (s), NaN where it gave an
  // invalid reading or a sensor error instead.
  double detail = 0;
  bool gauge_lost = false;           // its winch reported the gauge lost (first, or after it was named)
  std::optional<double> in_force_s;  // the winch took it (empty: it never answered; the run then faulted)
  // A lost gauge's cable: the range of its tension from the statics while the run went on (empty: none).
  std::optional<double> statics_tension_min_n, statics_tension_max_n;
  std::optional<double> statics_tension_bound_n;  // the largest bound those estimates came with
};

// The rest after the last move from which the residual motion is measured.
inline constexpr double kRestAfterMoveS = 3.0;

struct Summary {
  std::string scenario, model, feedback, bus, mode, platform;
  std::string model_robot;  // the coordinator's and the winches' robot file when it is not the plant's ("": it is)
  double mass_kg = 0;
  DampingUsed damping;  // the plant's cables and what damped the platform
  double simulated_s = 0, wall_s = 0, realtime_factor = 0;
  bool completed = false;  // the trajectory ran to its end without a fault
  double tracking_max_mm = 0, tracking_rms_mm = 0, final_dx_mm = 0;
  bool has_orientation = false;  // a pose trajectory (trajectory_csv): orientation is tracked too
  double orientation_max_deg = 0, orientation_rms_deg = 0;  // angle of R_target^T R_plant while running
  // Figures that a run may not reach are empty (JSON null) then, never a sentinel number.
  // max |Pc(t) - Pc(end)| from kRestAfterMoveS after the last waypoint's motion ended to the end of the run
  // (empty: the trajectory did not complete, or the run ended sooner): what is left of the oscillation and of
  // the estimator's settling.
  std::optional<double> residual_motion_mm;
  // The same window cut at the coordinator's hold (its last streaming tick), about Pc then: the platform under
  // feedback alone. Then how far it moved after the hold (the drums settle on their low-passed targets and
  // brake: settle_and_hold) and dX at the hold (empty: not completed; the first also when the coordinator held
  // before kRestAfterMoveS of rest), and how long after the hold every drum had braked (empty: never).
  std::optional<double> residual_motion_under_feedback_mm;
  std::optional<double> motion_after_hold_mm;
  std::optional<double> dx_at_hold_mm;
  std::optional<double> hold_settle_s;
  std::optional<double> feedback_damping_ratio;  // the margin check's least damping ratio (empty: not computed)
  // The same over the robot's tolerance envelope (sim/robust_margin.h; empty: no envelope) and its worst corner.
  std::optional<double> robust_feedback_damping_ratio;
  std::string robust_feedback_corner;
  // The EA0 calibration (scenario "stiffness_calibration"; status "" when it did not run): its status, the
  // estimate EA0_est / EA0_model with its predicted 1-sigma, the whitened residual RMS, the samples.
  std::string stiffness_status, stiffness_message;
  double stiffness_factor = 0, stiffness_factor_sigma = 0, stiffness_residual_rms = 0;
  int stiffness_samples = 0;
  // The calibration ran but its estimate was not used (status not ok, or no fit before the run ended): the
  // run went on with the configured EA0, a degraded run (RunSimulation's 3). The reason, "" when not refused.
  std::string calibration_refused;
  // The accepted estimate written to the winches' cable_axial_stiffness_n during the run: how many took it
  // (empty: not written), and why each other did not (the run is then degraded: RunSimulation's 3).
  std::optional<int> stiffness_written;
  std::vector<std::string> stiffness_write_refusals;
  int cable_count = 0;
  std::vector<double> tension_min_n, tension_max_n;  // per cable, over the run
  double tension_bound_min_n = 0, tension_bound_max_n = 0;
  double nu_max = 0, eta_max = 0;
  double bus_load_percent = 0;
  std::uint64_t bus_frames = 0, bus_dropped = 0, bus_duplicated = 0;
  std::uint64_t deadline_misses = 0;
  std::uint64_t can_log_frames = 0;  // lines written to RunOptions::can_log_path
  std::vector<FaultRecord> faults;
  std::vector<GaugeFallbackRecord> gauge_fallbacks;  // a run with any is degraded (RunSimulation's 3)
  // After a fallback, the carried mass from the other gauges' statics that the plan faded to (empty: none).
  std::optional<double> fallback_mass_kg;
  std::optional<double> injected_at_s;               // the first injected fault (empty: none)
  std::optional<double> detection_latency_s;         // first fault or gauge fallback - injected (empty: not detected)
  std::optional<double> motion_after_detection_mm;   // max |Pc(t) - Pc(detection)| afterwards (empty: no fault)
  std::optional<double> first_hold_latency_s;        // injected -> the first winch in hold or fault
  std::optional<double> all_hold_latency_s;          // injected -> every live winch in hold or fault
  std::optional<double> speed_at_detection_m_per_s;  // |dPc/dt| of the plant when the fault was reported
  std::vector<int> final_winch_states;               // protocol::WinchState per node at the end (-1: no process)
  std::vector<std::string> final_winch_faults;       // winch::FaultName per node at the end
  std::vector<int> bus_off_counts;                   // per node, as its last heartbeat told the coordinator
  std::optional<double> restart_length_jump_mm;      // |reference at restart - measured| of the restarted winch
  std::optional<double> motion_after_restart_mm;     // max |Pc(t) - Pc(restart or bus back)| afterwards
  std::optional<double> motion_after_rejoin_mm;      // max |Pc(t) - Pc(coordinator's rejoin)| afterwards
  // The motions after the detection, the restart and the rejoin are taken until the trajectory resumes:
  std::optional<double> resumed_at_s;                    // when it did (the coordinator's recovery; none: never)
  std::optional<double> tracking_after_resume_max_mm;    // max |Pc - target| from then on, while running
  int bus_off_node = 0;                                  // --bus-off's winch (0: none) ...
  double bus_off_at_s = 0, bus_off_length_s = 0;         // ... from, for
  double plant_s = 0, coordinator_s = 0, winches_s = 0;  // where the wall time went
  std::vector<std::string> warnings;                     // configurations known to go wrong (found before the run)
  // The self-calibration run (scenario "self_calibration", sim/self_calibration_run.h): the summary's
  // "calibration" object as JSON text and its text lines ("" when the scenario has none).
  std::string self_calibration_json, self_calibration_text;
  std::string tolerance_sample_json;  // the plant's drawn truth (sim/tolerance_envelope.h), "" : the nominal plant
  std::string error;                  // a run that could not go on (plant without equilibrium, bus failure)
};

// 0: completed without faults; 1: faults (the summary says which); 2: the run could not be set up or went
// wrong (error says why); 3: completed without faults but degraded (calibration_refused,
// stiffness_write_refusals or gauge_fallbacks say why).
int RunSimulation(const Scenario& scenario, const RunOptions& options, Summary* summary);

std::string SummaryText(const Summary& s);
std::string SummaryJson(const Summary& s);

// The winch-process side (cdpr_sim --winch-process <fd> <board fd> <slot>): the start handshake on the
// socket `fd`, then one tick per advance of the shared tick board (tick_board.h) until told to quit.
int RunWinchProcess(int fd, int board_fd, int slot);

}  // namespace cdpr::sim
