// The per-tick exchange between the simulation and its winch processes, in shared memory: one slot per
// winch (sensor samples in, drive commands and report out), a tick counter the simulation advances and
// wakes every process on with one futex call, and a done counter whose last increment wakes the
// simulation. Per tick: 2 system calls on the simulation's side and 1-2 per process, no socket buffers;
// the start handshake and its error text stay on the Unix socket pair (winch_pool.cc).
#pragma once

#include <atomic>
#include <cstdint>

#include "hal/sim/winch_io.h"
#include "protocol/frames.h"
#include "sim/winch_node.h"

namespace cdpr::sim {

struct TickSlot {
  PlantToWinch in;
  std::uint64_t coordinator_frames = 0;
  WinchToPlant out;
  WinchReport report;
  std::uint32_t synced = 0;
};

struct TickBoard {
  std::atomic<std::uint32_t> tick{0};      // advanced once per tick (and once to quit)
  std::atomic<std::uint32_t> done{0};      // processes that finished the current tick
  std::atomic<std::uint32_t> expected{0};  // processes taking part in the current tick
  std::atomic<std::uint32_t> quit{0};
  TickSlot slot[protocol::kWinchCount];
};
static_assert(std::atomic<std::uint32_t>::is_always_lock_free, "futex words must be plain 32-bit words");

// Waits while *word == value, at most timeout_ns (spurious returns allowed: callers re-check).
void FutexWait(std::atomic<std::uint32_t>* word, std::uint32_t value, std::int64_t timeout_ns);
void FutexWakeAll(std::atomic<std::uint32_t>* word);
void FutexWakeOne(std::atomic<std::uint32_t>* word);

// A TickBoard in a memfd (inherited by exec'd processes as `fd`), mapped shared. nullptr on failure.
TickBoard* CreateTickBoard(int* fd);
TickBoard* MapTickBoard(int fd);

}  // namespace cdpr::sim
