// Benches for the hal::Can implementations an image runs on: the QEMU board's loopback mailbox (built for the
// host too) and the processor-in-the-loop board, whose frames travel inside the link's tick messages.
#pragma once

#include <memory>

#include "can_conformance.h"

namespace cdpr::can_conformance {

std::unique_ptr<CanBench> OpenLoopbackBench();
std::unique_ptr<CanBench> OpenPilBoardBench();

}  // namespace cdpr::can_conformance
