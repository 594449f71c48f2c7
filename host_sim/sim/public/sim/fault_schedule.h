// The scenario's fault plan (scenario.h) in a run: the sensor failures armed on the plant, each node's bus
// faults, the timed faults (winch kill and restart, silent coordinator, slipping drum, overload) applied on
// their tick, the time of the first injection (what the latencies of the summary count from), and when a
// faulted run has shown enough to end.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "coordinator/coordinator_node.h"
#include "sim/fault_bus.h"
#include "sim/plant.h"
#include "sim/scenario.h"
#include "sim/winch_pool.h"

namespace cdpr::sim {

class FaultSchedule {
 public:
  explicit FaultSchedule(const FaultPlan& plan);

  // The sensor failures on the plant's channels; false with `error` for a node outside 1..winch_count (a
  // sensor's or the bus-off winch's).
  bool ArmSensors(int winch_count, Plant* plant, std::string* error) const;
  // The faults on the sends of `node` (0: the coordinator, 1..kMaxWinches: a winch).
  BusFaultSpec BusFaultsOf(int node) const;
  // The coordinator is to bring the winches back after the scheduled kill and restart, or the bus-off.
  bool recover_after_fault() const {
    return (plan_.kill_node > 0 && plan_.restart_after_ns >= 0) || plan_.bus_off_node > 0;
  }
  bool coordinator_stops() const { return plan_.coordinator_stop_ns != kNever; }
  int kill_node() const { return plan_.kill_node; }
  // The winch whose restart the metrics measure: the killed one, or the one that was bus off.
  int restarted_node() const { return plan_.kill_node > 0 ? plan_.kill_node : plan_.bus_off_node; }

  // Restarts winch `node` (its bookkeeping and its controller); false with `error`.
  using Restart = std::function<bool(int node, std::string* error)>;
  // The timed faults due at `t_ns`, once per tick before anything steps. false with `error` when the
  // restart fails.
  bool Apply(std::int64_t t_ns, WinchPool& pool, coordinator::CoordinatorNode& coordinator, Plant& plant,
             const Restart& restart, std::string* error);

  std::int64_t injected_ns() const { return injected_ns_; }  // the first injected fault (-1: none yet)
  std::int64_t restart_ns() const { return restart_ns_; }    // the restart, or the bus back (-1: none yet)

  // The coordinator's stops as RunOver reads them (-1: none yet).
  struct Stops {
    std::int64_t first_fault_ns = -1;
    std::int64_t last_fault_ns = -1;
    std::int64_t rejoined_ns = -1;  // the recovery restarted every winch in place
    std::int64_t resumed_ns = -1;   // ... and the trajectory resumed
  };
  // A faulted run ends 1 s after the first fault the coordinator reported, or later to see a silent
  // coordinator's winches settle (1 s) or a scheduled restart recover: 2 s after the coordinator restarted
  // every winch, which waits for the platform to come to rest, or 10 s after the restart when it never did.
  // Once the trajectory resumed, its own end ends the run, or 1 s after a fault after the resume.
  bool RunOver(std::int64_t t_ns, const Stops& stops) const;
  // What a recovery may add to the run's length: the time the winch is down, 10 s to come to rest and
  // rejoin, and the resumed clock's lag (half its ramp). 0 without a scheduled recovery.
  std::int64_t recovery_allowance_ns(double resume_ramp_s) const;

 private:
  void NoteInjection(std::int64_t t_ns);

  FaultPlan plan_;
  std::int64_t injected_ns_ = -1;
  std::int64_t restart_ns_ = -1;
};

}  // namespace cdpr::sim
