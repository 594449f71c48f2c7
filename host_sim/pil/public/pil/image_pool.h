// The simulator's winches as cross-compiled images under QEMU (cdpr_sim --winch-image): a sim::WinchPool
// whose nodes are one QEMU each (qemu_link.h). Each node keeps the simulator's side of a winch as the
// in-process pool has it (bus endpoint, lockstep delivery, fault injection, the sensors' fresh-sample
// gates) and hands the image, per tick, the plant's samples and the frames its CAN controller received;
// the image's frames go onto the bus through the same layers. Every tick is sent to all images before
// the first reply is awaited, so the QEMUs run in parallel.
#pragma once

#include <memory>
#include <string>

#include "pil/qemu_link.h"
#include "sim/winch_pool.h"

namespace cdpr::pil {

// A fault on the link itself, for the bad-input tests (cdpr_sim --link-fault).
struct LinkFault {
  enum class Kind { kNone, kChecksum, kLength, kSequence, kSilent };
  Kind kind = Kind::kNone;
  int node = 0;
  std::int64_t at_ns = 0;
};
bool ParseLinkFault(const std::string& text, LinkFault* fault, std::string* error);

struct ImagePoolOptions {
  QemuOptions qemu;
  LinkFault fault;
  bool print_stats = true;  // a line per run on stderr: instructions per cycle, where the wall time went
};

std::unique_ptr<sim::WinchPool> MakeImagePool(const ImagePoolOptions& options);

}  // namespace cdpr::pil
