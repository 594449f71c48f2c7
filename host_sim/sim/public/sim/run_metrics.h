// The figures of a run's Summary (simulation.h) that are measured tick by tick on the plant: tracking and
// orientation error while the trajectory runs, each cable's tension range, the residual motion after the last
// move (to the end, and to the coordinator's hold, with the motion after that hold), and what a fault did (time
// to the first and to every winch holding, platform speed and motion after the detection, the restarted winch's
// length jump).
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "coordinator/trajectory.h"
#include "robot/types.h"
#include "sim/plant.h"
#include "sim/simulation.h"
#include "sim/winch_node.h"
#include "sim/winch_pool.h"

namespace cdpr::sim {

// One tick as the metrics see it, after the plant stepped.
struct TickView {
  std::int64_t t_ns = 0;
  bool running = false;             // the coordinator streams the trajectory
  bool trajectory_started = false;  // it has started streaming (and may have stopped since)
  double trajectory_time_s = 0;
  const coordinator::TrajectorySample* target = nullptr;
  const Plant* plant = nullptr;
  const WinchPool* pool = nullptr;
  const WinchReport* reports = nullptr;  // per winch
  std::int64_t injected_ns = -1;         // the first injected fault (-1: none)
  std::int64_t first_fault_ns = -1;      // the first fault the coordinator reported (-1: none)
  std::int64_t restart_ns = -1;          // the scheduled restart (or the bus-off's end) happened then (-1: not yet)
  int restarted_node = 0;
  std::int64_t rejoined_ns = -1;  // the coordinator restarted every winch to hold in place (-1: not yet)
  std::int64_t resumed_ns = -1;   // ... and resumed the trajectory (-1: not yet)
};

class RunMetrics {
 public:
  // Writes into `summary` (which must outlive it). The residual motion is taken from `settle_from_s` of
  // trajectory time on; `dt_s` is the tick; `start_com_m` the plant's centre of mass before the first tick.
  RunMetrics(Summary* summary, int cable_count, double tension_min_n, double tension_max_n, double settle_from_s,
             double dt_s, const robot::Vector3& start_com_m);

  void Observe(const TickView& tick);
  // The figures over the whole run, at the plant's final state. `completed`: the trajectory ran to its end;
  // `final_target_m` its last waypoint.
  void Finish(const Plant& plant, bool completed, std::int64_t injected_ns, const robot::Vector3& final_target_m);

 private:
  void ObserveStop(const TickView& tick, const robot::Vector3& reached);
  // max |Pc - Pc at the first tick with `since_ns` >= 0| into `motion_mm` (empty until then).
  static void MotionSince(std::int64_t since_ns, const robot::Vector3& reached, robot::Vector3* origin,
                          std::optional<double>* motion_mm);

  Summary& sum_;
  int cable_count_;
  double settle_from_s_;
  double dt_s_;
  double error_sq_sum_ = 0, angle_sq_sum_ = 0;
  std::int64_t error_count_ = 0;
  std::vector<robot::Vector3> settling_;
  std::size_t settling_while_running_ = 0;  // how many of settling_'s first samples the coordinator streamed
  bool ran_ = false;
  robot::Vector3 last_running_com_ = robot::Vector3::Zero();  // Pc at the coordinator's last streaming tick
  robot::Vector3 detection_com_ = robot::Vector3::Zero();
  robot::Vector3 restart_com_ = robot::Vector3::Zero();  // Pc when the restart (or the bus back) happened
  robot::Vector3 rejoin_com_ = robot::Vector3::Zero();   // Pc when the coordinator restarted every winch
  robot::Vector3 previous_com_;
};

}  // namespace cdpr::sim
