#include "sim/winch_pool.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "sim/simulation.h"

namespace cdpr::sim {
namespace {

struct TickMessage {
  PlantToWinch in;
  std::uint64_t coordinator_frames = 0;
  std::uint8_t quit = 0;
};

struct ReplyMessage {
  WinchToPlant out;
  WinchReport report;
  std::uint8_t synced = 0;
  char error[200] = {};
};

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
  std::array<std::unique_ptr<WinchNode>, 8> nodes_;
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
  explicit ProcessPool(std::string executable) : executable_(std::move(executable)) {}
  ~ProcessPool() override { StopAll(); }

  bool Start(int node, const WinchStart& start, std::string* error) override {
    Kill(node);
    int fds[2];
    if (::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, fds) != 0) {
      *error = std::string("winch process: socketpair: ") + std::strerror(errno);
      return false;
    }
    const pid_t pid = ::fork();
    if (pid < 0) {
      *error = std::string("winch process: fork: ") + std::strerror(errno);
      return false;
    }
    if (pid == 0) {
      ::close(fds[0]);
      ::fcntl(fds[1], F_SETFD, 0);
      const std::string fd_text = std::to_string(fds[1]);
      ::execl(executable_.c_str(), executable_.c_str(), "--winch-process", fd_text.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    ::close(fds[1]);
    Proc& p = procs_[static_cast<std::size_t>(node - 1)];
    p.pid = pid;
    p.fd = fds[0];
    ReplyMessage ready;
    if (!WriteAll(p.fd, &start, sizeof start) || !ReadMessage(p.fd, &ready, sizeof ready) || !ready.synced) {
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
    for (std::size_t i = 0; i < procs_.size(); ++i) {
      Proc& p = procs_[i];
      if (p.pid <= 0) continue;
      TickMessage quit;
      quit.quit = 1;
      WriteAll(p.fd, &quit, sizeof quit);
      ::close(p.fd);
      ::waitpid(p.pid, nullptr, 0);
      p = Proc{};
    }
  }

  bool StepAll(int count, WinchIo* io, const std::uint64_t* coordinator_frames, WinchReport* reports,
               std::string* error) override {
    for (int i = 0; i < count; ++i) {
      Proc& p = procs_[static_cast<std::size_t>(i)];
      if (p.pid <= 0) continue;
      TickMessage t;
      t.in = io[i].in;
      t.coordinator_frames = coordinator_frames[i];
      if (!WriteAll(p.fd, &t, sizeof t)) {
        *error = "winch process " + std::to_string(i + 1) + " is gone";
        return false;
      }
    }
    for (int i = 0; i < count; ++i) {
      Proc& p = procs_[static_cast<std::size_t>(i)];
      if (p.pid <= 0) {
        HoldDrive(io[i]);
        continue;
      }
      ReplyMessage r;
      if (!ReadMessage(p.fd, &r, sizeof r)) {
        *error = "winch process " + std::to_string(i + 1) + " did not answer its tick";
        return false;
      }
      if (!r.synced) {
        *error = "winch process " + std::to_string(i + 1) + ": the coordinator's frames did not arrive";
        return false;
      }
      io[i].out = r.out;
      reports[i] = r.report;
    }
    return true;
  }

 private:
  struct Proc {
    pid_t pid = -1;
    int fd = -1;
  };
  std::string executable_;
  std::array<Proc, 8> procs_{};
};

}  // namespace

std::unique_ptr<WinchPool> MakeInProcessPool() { return std::make_unique<InProcessPool>(); }
std::unique_ptr<WinchPool> MakeProcessPool(const std::string& executable) {
  return std::make_unique<ProcessPool>(executable);
}

int RunWinchProcess(int fd) {
  WinchStart start;
  ReplyMessage ready;
  if (!ReadMessage(fd, &start, sizeof start)) return 2;
  start.bus_uri[sizeof start.bus_uri - 1] = 0;
  WinchNode node;
  std::string error;
  if (!node.Open(start.bus_uri, start.config, start.faults, start.seed, &error)) {
    std::snprintf(ready.error, sizeof ready.error, "%s", error.c_str());
    WriteAll(fd, &ready, sizeof ready);
    return 2;
  }
  ready.synced = 1;
  if (!WriteAll(fd, &ready, sizeof ready)) return 2;
  for (;;) {
    TickMessage t;
    if (!ReadMessage(fd, &t, sizeof t) || t.quit) return 0;
    ReplyMessage r;
    r.synced = node.Step(t.in, t.coordinator_frames, &r.out, &r.report) ? 1 : 0;
    if (!WriteAll(fd, &r, sizeof r)) return 2;
  }
}

}  // namespace cdpr::sim
