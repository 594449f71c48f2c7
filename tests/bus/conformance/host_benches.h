// Benches for the host's buses (hal/host/bus.h, opened by URI as the simulator opens them) and for the
// simulator's layers on them (lockstep delivery, fault injection).
#pragma once

#include <memory>
#include <string>

#include "can_conformance.h"
#include "hal/host/bus.h"

namespace cdpr::can_conformance {

// The node and the peer are two endpoints of one URI; OpenAnother opens a third.
std::unique_ptr<CanBench> OpenHostBench(const std::string& uri, const hal::host::BusOptions& node_options = {});

// The conformance of the simulator's per-node stacks on inproc:<name>: LockstepCan over the endpoint,
// FaultyCan (no fault asked) over it, and both as a winch node stacks them.
std::unique_ptr<CanBench> OpenLockstepBench(const std::string& name);
std::unique_ptr<CanBench> OpenFaultLayerBench(const std::string& name);
std::unique_ptr<CanBench> OpenWinchStackBench(const std::string& name);

}  // namespace cdpr::can_conformance
