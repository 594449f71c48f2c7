#include "sim/winch_pool.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "sim/plant.h"
#include "sim/simulation.h"
#include "sim/tick_board.h"

namespace cdpr::sim {
namespace {

// The start handshake over the socket pair: the process's answer to its WinchStart.
struct ReadyMessage {
  std::uint8_t ok = 0;
  char error[200] = {};
};

constexpr std::int64_t kTickTimeoutNs = 2'000'000'000;  // a winch process silent this long is gone
constexpr std::int64_t kWaitSliceNs = 50'000'000;       // re-check the processes' liveness this often

void HoldDrive(WinchIo& io) {
  io.out.enabled = false;
  io.out.brake_engaged = true;
  io.out.command = 0;
}

class InProcessPool final : public WinchPool {
 public:
  bool Start(int node, const WinchStart& start, std::string* error) override {
    auto n = std::make_unique<WinchNode>();
    if (!n->Open(start.bus_uri, start.config, start.faults, start.seed, error)) return false;
    nodes_[static_cast<std::size_t>(node - 1)] = std::move(n);
    return true;
  }
  void Kill(int node) override { nodes_[static_cast<std::size_t>(node - 1)].reset(); }
  bool alive(int node) const override { return nodes_[static_cast<std::size_t>(node - 1)] != nullptr; }
  void StopAll() override {
    for (auto& n : nodes_) n.reset();
  }
  bool StepAll(int count, WinchIo* io, const std::uint64_t* coordinator_frames, WinchReport* reports,
               std::string* error) override {
    for (int i = 0; i < count; ++i) {
      WinchNode* n = nodes_[static_cast<std::size_t>(i)].get();
      if (n == nullptr) {
        HoldDrive(io[i]);
        continue;
      }
      if (!n->Step(io[i].in, coordinator_frames[i], &io[i].out, &reports[i])) {
        *error = "winch " + std::to_string(i + 1) + ": the coordinator's frames did not arrive";
        return false;
      }
    }
    return true;
  }

 private:
  std::array<std::unique_ptr<WinchNode>, kMaxWinches> nodes_;
};

bool WriteAll(int fd, const void* data, std::size_t size) {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::send(fd, p, size, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

bool ReadMessage(int fd, void* data, std::size_t size) {
  for (;;) {
    const ssize_t n = ::recv(fd, data, size, 0);
    if (n < 0 && errno == EINTR) continue;
    return n == static_cast<ssize_t>(size);
  }
}

class ProcessPool final : public WinchPool {
 public:
  explicit ProcessPool(std::string executable) : executable_(std::move(executable)) {
    board_ = CreateTickBoard(&board_fd_);
  }
  ~ProcessPool() override {
    StopAll();
    if (board_ != nullptr) ::munmap(board_, sizeof(TickBoard));
    if (board_fd_ >= 0) ::close(board_fd_);
  }

  bool Start(int node, const WinchStart& start, std::string* error) override {
    Kill(node);
    if (board_ == nullptr) {
      *error = std::string("winch process: shared tick board: ") + std::strerror(errno);
      return false;
    }
    int fds[2];
    if (::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, fds) != 0) {
      *error = std::string("winch process: socketpair: ") + std::strerror(errno);
      return false;
    }
    const pid_t parent = ::getpid();
    const pid_t pid = ::fork();
    if (pid < 0) {
      *error = std::string("winch process: fork: ") + std::strerror(errno);
      return false;
    }
    if (pid == 0) {
      // A winch process waits on the board between ticks: it must not outlive the simulation.
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (::getppid() != parent) _exit(127);
      ::close(fds[0]);
      ::fcntl(fds[1], F_SETFD, 0);
      ::fcntl(board_fd_, F_SETFD, 0);
      const std::string fd_text = std::to_string(fds[1]);
      const std::string board_text = std::to_string(board_fd_);
      const std::string slot_text = std::to_string(node - 1);
      ::execl(executable_.c_str(), executable_.c_str(), "--winch-process", fd_text.c_str(), board_text.c_str(),
              slot_text.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    ::close(fds[1]);
    Proc& p = procs_[static_cast<std::size_t>(node - 1)];
    p.pid = pid;
    p.fd = fds[0];
    ReadyMessage ready;
    if (!WriteAll(p.fd, &start, sizeof start) || !ReadMessage(p.fd, &ready, sizeof ready) || !ready.ok) {
      *error = "winch process " + std::to_string(node) + " did not start" +
               (ready.error[0] != 0 ? std::string(": ") + ready.error : std::string(" (") + executable_ + ")");
      Kill(node);
      return false;
    }
    return true;
  }

  void Kill(int node) override {
    Proc& p = procs_[static_cast<std::size_t>(node - 1)];
    if (p.pid > 0) {
      ::kill(p.pid, SIGKILL);
      ::waitpid(p.pid, nullptr, 0);
    }
    if (p.fd >= 0) ::close(p.fd);
    p = Proc{};
  }
  bool alive(int node) const override { return procs_[static_cast<std::size_t>(node - 1)].pid > 0; }

  void StopAll() override {
    if (board_ != nullptr) {
      board_->quit.store(1, std::memory_order_relaxed);
      board_->tick.fetch_add(1, std::memory_order_release);
      FutexWakeAll(&board_->tick);
    }
    for (Proc& p : procs_) {
      if (p.pid <= 0) continue;
      ::close(p.fd);
      ::waitpid(p.pid, nullptr, 0);
      p = Proc{};
    }
    if (board_ != nullptr) board_->quit.store(0, std::memory_order_relaxed);
  }

  bool StepAll(int count, WinchIo* io, const std::uint64_t* coordinator_frames, WinchReport* reports,
               std::string* error) override {
    std::uint32_t live = 0;
    for (int i = 0; i < count; ++i) {
      if (procs_[static_cast<std::size_t>(i)].pid <= 0) continue;
      TickSlot& slot = board_->slot[i];
      slot.in = io[i].in;
      slot.coordinator_frames = coordinator_frames[i];
      ++live;
    }
    board_->done.store(0, std::memory_order_relaxed);
    board_->expected.store(live, std::memory_order_relaxed);
    board_->tick.fetch_add(1, std::memory_order_release);  // publishes the slots and the counts
    FutexWakeAll(&board_->tick);
    std::int64_t waited_ns = 0;
    for (;;) {
      const std::uint32_t done = board_->done.load(std::memory_order_acquire);
      if (done >= live) break;
      FutexWait(&board_->done, done, kWaitSliceNs);
      if (board_->done.load(std::memory_order_acquire) > done) continue;
      waited_ns += kWaitSliceNs;  // an upper bound: spurious wake-ups only make the limit later
      for (int i = 0; i < count; ++i) {
        const Proc& p = procs_[static_cast<std::size_t>(i)];
        if (p.pid > 0 && ::waitpid(p.pid, nullptr, WNOHANG) == p.pid) {
          procs_[static_cast<std::size_t>(i)].pid = -1;
          *error = "winch process " + std::to_string(i + 1) + " is gone";
          return false;
        }
      }
      if (waited_ns >= kTickTimeoutNs) {
        *error = "a winch process did not answer its tick";
        return false;
      }
    }
    for (int i = 0; i < count; ++i) {
      if (procs_[static_cast<std::size_t>(i)].pid <= 0) {
        HoldDrive(io[i]);
        continue;
      }
      const TickSlot& slot = board_->slot[i];
      if (!slot.synced) {
        *error = "winch process " + std::to_string(i + 1) + ": the coordinator's frames did not arrive";
        return false;
      }
      io[i].out = slot.out;
      reports[i] = slot.report;
    }
    return true;
  }

 private:
  struct Proc {
    pid_t pid = -1;
    int fd = -1;
  };
  std::string executable_;
  std::array<Proc, kMaxWinches> procs_{};
  TickBoard* board_ = nullptr;
  int board_fd_ = -1;
};

}  // namespace

std::unique_ptr<WinchPool> MakeInProcessPool() { return std::make_unique<InProcessPool>(); }
std::unique_ptr<WinchPool> MakeProcessPool(const std::string& executable) {
  return std::make_unique<ProcessPool>(executable);
}

int RunWinchProcess(int fd, int board_fd, int slot) {
  WinchStart start;
  ReadyMessage ready;
  TickBoard* board = slot >= 0 && slot < kMaxWinches ? MapTickBoard(board_fd) : nullptr;
  if (board == nullptr) return 2;
  if (!ReadMessage(fd, &start, sizeof start)) return 2;
  start.bus_uri[sizeof start.bus_uri - 1] = 0;
  WinchNode node;
  std::string error;
  if (!node.Open(start.bus_uri, start.config, start.faults, start.seed, &error)) {
    std::snprintf(ready.error, sizeof ready.error, "%s", error.c_str());
    WriteAll(fd, &ready, sizeof ready);
    return 2;
  }
  // Started between two ticks: the next advance of the counter is this process's first tick.
  std::uint32_t seen = board->tick.load(std::memory_order_acquire);
  ready.ok = 1;
  if (!WriteAll(fd, &ready, sizeof ready)) return 2;
  TickSlot& mine = board->slot[slot];
  for (;;) {
    const std::uint32_t tick = board->tick.load(std::memory_order_acquire);
    if (tick == seen) {
      FutexWait(&board->tick, seen, kWaitSliceNs);
      continue;
    }
    seen = tick;
    if (board->quit.load(std::memory_order_relaxed)) return 0;
    mine.synced = node.Step(mine.in, mine.coordinator_frames, &mine.out, &mine.report) ? 1 : 0;
    const std::uint32_t done = board->done.fetch_add(1, std::memory_order_acq_rel) + 1;
    if (done == board->expected.load(std::memory_order_relaxed)) FutexWakeOne(&board->done);
  }
}

}  // namespace cdpr::sim
