#include "sim/winch_node.h"

#include "protocol/frames.h"

namespace cdpr::sim {

bool IsCoordinatorFrame(std::uint32_t id) {
  return id == protocol::StateCommand::kId || id == protocol::Sync::kId || id == protocol::CoordinatorHeartbeat::kId ||
         (id >= protocol::WinchSetpoint::IdOf(protocol::kFirstWinchNode) &&
          id <= protocol::WinchSetpoint::IdOf(protocol::kLastWinchNode)) ||
         (id >= protocol::ParameterRequest::IdOf(protocol::kFirstWinchNode) &&
          id <= protocol::ParameterRequest::IdOf(protocol::kLastWinchNode));
}

bool WinchNode::Open(const std::string& bus_uri, const winch::WinchConfig& config, const BusFaultSpec& faults,
                     std::uint64_t seed, std::string* error) {
  hal::host::BusOptions options;
  options.clock = &clock_;
  options.receive_own = false;
  std::string message;
  endpoint_ = hal::host::OpenBus(bus_uri, message, options);
  if (!endpoint_) {
    if (error != nullptr) *error = message;
    return false;
  }
  lockstep_ = std::make_unique<LockstepCan>(*endpoint_, &IsCoordinatorFrame);
  faulty_ = std::make_unique<FaultyCan>(*lockstep_, clock_, faults, seed);
  watchdog_ = std::make_unique<hal::sim::ClockWatchdog>(clock_);
  const winch::WinchHal hal{clock_, *faulty_, drum_, encoder_, tension_, slope_, storage_, watchdog_.get()};
  controller_ = std::make_unique<winch::WinchController>(hal, config);
  return true;
}

bool WinchNode::Step(const PlantToWinch& in, std::uint64_t coordinator_frames_total, WinchToPlant* out,
                     WinchReport* report) {
  clock_.SetNowNs(in.time_ns);
  io_.in = in;
  faulty_->Flush();
  const bool synced = lockstep_->SyncTo(coordinator_frames_total, 2'000'000'000);
  RunController(out, report);
  return synced;
}

void WinchNode::StepNow(const PlantToWinch& in, WinchToPlant* out, WinchReport* report) {
  clock_.SetNowNs(in.time_ns);
  io_.in = in;
  faulty_->Flush();
  (void)lockstep_->SyncTo(0, 0);  // timeout 0: what is there, never a wait
  RunController(out, report);
}

void WinchNode::RunController(WinchToPlant* out, WinchReport* report) {
  controller_->Step();
  *out = io_.out;
  const winch::CycleRecord& r = controller_->last_cycle();
  report->state = static_cast<std::uint8_t>(controller_->state());
  report->fault = static_cast<std::uint8_t>(controller_->fault());
  report->target_length_m = r.target_length_m;
  report->reference_length_m = r.reference_length_m;
  report->drum_velocity_command_rad_per_s = r.drum_velocity_rad_per_s;
  report->nu = r.nu;
  report->eta = r.eta;
  report->deadline_misses = controller_->counters().deadline_misses;
  report->wire_frames = faulty_->meter().frames;
  report->wire_bits = faulty_->meter().nominal_bits;
}

}  // namespace cdpr::sim
