#include "sim/tick_board.h"

#include <linux/futex.h>
#include <sys/mman.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <climits>
#include <ctime>
#include <new>

namespace cdpr::sim {
namespace {

long Futex(std::atomic<std::uint32_t>* word, int op, std::uint32_t value, const timespec* timeout) {
  return ::syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(word), op, value, timeout, nullptr, 0);
}

}  // namespace

void FutexWait(std::atomic<std::uint32_t>* word, std::uint32_t value, std::int64_t timeout_ns) {
  const timespec t{static_cast<time_t>(timeout_ns / 1'000'000'000), static_cast<long>(timeout_ns % 1'000'000'000)};
  Futex(word, FUTEX_WAIT, value, &t);  // shared mapping: not FUTEX_PRIVATE_FLAG
}

void FutexWakeAll(std::atomic<std::uint32_t>* word) { Futex(word, FUTEX_WAKE, INT_MAX, nullptr); }
void FutexWakeOne(std::atomic<std::uint32_t>* word) { Futex(word, FUTEX_WAKE, 1, nullptr); }

TickBoard* MapTickBoard(int fd) {
  void* p = ::mmap(nullptr, sizeof(TickBoard), PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  return p == MAP_FAILED ? nullptr : static_cast<TickBoard*>(p);
}

TickBoard* CreateTickBoard(int* fd) {
  *fd = ::memfd_create("cdpr-sim-ticks", MFD_CLOEXEC);
  if (*fd < 0) return nullptr;
  if (::ftruncate(*fd, sizeof(TickBoard)) != 0) {
    ::close(*fd);
    return nullptr;
  }
  void* p = MapTickBoard(*fd);
  if (p == nullptr) {
    ::close(*fd);
    return nullptr;
  }
  return new (p) TickBoard();
}

}  // namespace cdpr::sim
