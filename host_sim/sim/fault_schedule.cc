#include "sim/fault_schedule.h"

#include <algorithm>

namespace cdpr::sim {
namespace {

constexpr std::int64_t kSecondNs = 1'000'000'000;

}  // namespace

FaultSchedule::FaultSchedule(const FaultPlan& plan) : plan_(plan) {
  for (const SensorFault& f : plan_.sensors) NoteInjection(f.failure.from_ns);
  if (plan_.bus.burst_length_ns > 0) NoteInjection(plan_.bus.burst_from_ns);
  if (plan_.bus_off_node > 0) NoteInjection(plan_.bus_off_at_ns);
}

bool FaultSchedule::ArmSensors(int winch_count, Plant* plant, std::string* error) const {
  for (const SensorFault& f : plan_.sensors) {
    if (f.node < 1 || f.node > winch_count) {
      *error = "sensor fault on node " + std::to_string(f.node) + ": no such winch";
      return false;
    }
    const int i = f.node - 1;
    (f.channel == SensorFault::Channel::kTension ? plant->tension_channel(i) : plant->slope_channel(i))
        .SetFailure(f.failure);
  }
  if (plan_.bus_off_node > winch_count) {
    *error = "--bus-off on node " + std::to_string(plan_.bus_off_node) + ": no such winch";
    return false;
  }
  return true;
}

BusFaultSpec FaultSchedule::BusFaultsOf(int node) const {
  BusFaultSpec spec = (plan_.bus_node == 0 || plan_.bus_node == node) ? plan_.bus : BusFaultSpec{};
  if (node > 0 && node == plan_.bus_off_node) {
    spec.bus_off_from_ns = plan_.bus_off_at_ns;
    spec.bus_off_length_ns = plan_.bus_off_length_ns;
  }
  return spec;
}

bool FaultSchedule::Apply(std::int64_t t_ns, WinchPool& pool, coordinator::CoordinatorNode& coordinator, Plant& plant,
                          const Restart& restart, std::string* error) {
  if (plan_.kill_node > 0 && t_ns == plan_.kill_at_ns) {
    pool.Kill(plan_.kill_node);
    NoteInjection(t_ns);
  }
  if (plan_.kill_node > 0 && plan_.restart_after_ns >= 0 && t_ns == plan_.kill_at_ns + plan_.restart_after_ns) {
    if (!restart(plan_.kill_node, error)) return false;
    restart_ns_ = t_ns;
  }
  if (plan_.bus_off_node > 0 && t_ns == plan_.bus_off_at_ns + plan_.bus_off_length_ns) restart_ns_ = t_ns;
  if (t_ns == plan_.coordinator_stop_ns) {
    coordinator.GoSilent();
    NoteInjection(t_ns);
  }
  if (plan_.slack_node > 0 && t_ns == plan_.slack_at_ns) {
    plant.StartSlip(plan_.slack_node - 1, plan_.slip_length_m, 0.5);
    NoteInjection(t_ns);
  }
  if (t_ns == plan_.overload_at_ns) {
    plant.SetMass(plant.config().body.mass_kg + plan_.overload_kg);
    NoteInjection(t_ns);
  }
  return true;
}

bool FaultSchedule::RunOver(std::int64_t t_ns, const Stops& stops) const {
  if (stops.resumed_ns >= 0) return stops.last_fault_ns > stops.resumed_ns && t_ns >= stops.last_fault_ns + kSecondNs;
  const std::int64_t first_fault_ns = stops.first_fault_ns;
  const std::int64_t rejoined_ns = stops.rejoined_ns;
  if (first_fault_ns < 0) return coordinator_stops() && t_ns >= plan_.coordinator_stop_ns + kSecondNs;
  std::int64_t settle = first_fault_ns + kSecondNs;
  std::int64_t back_ns = -1;  // the winch is back on the bus then
  if (plan_.kill_node > 0 && plan_.restart_after_ns >= 0) back_ns = plan_.kill_at_ns + plan_.restart_after_ns;
  if (plan_.bus_off_node > 0) back_ns = std::max(back_ns, plan_.bus_off_at_ns + plan_.bus_off_length_ns);
  if (back_ns >= 0) {
    settle = std::max(settle, rejoined_ns >= 0 ? rejoined_ns + 2 * kSecondNs : back_ns + 10 * kSecondNs);
  }
  if (coordinator_stops()) settle = std::max(settle, plan_.coordinator_stop_ns + kSecondNs);
  return t_ns >= settle;
}

std::int64_t FaultSchedule::recovery_allowance_ns(double resume_ramp_s) const {
  if (!recover_after_fault()) return 0;
  const std::int64_t down_ns = plan_.kill_node > 0 ? plan_.restart_after_ns : plan_.bus_off_length_ns;
  return down_ns + 10 * kSecondNs + static_cast<std::int64_t>(resume_ramp_s / 2.0 * 1e9);
}

void FaultSchedule::NoteInjection(std::int64_t t_ns) {
  if (injected_ns_ < 0 || t_ns < injected_ns_) injected_ns_ = t_ns;
}

}  // namespace cdpr::sim
