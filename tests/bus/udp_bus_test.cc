// The UDP multicast bus between two processes (this one and bus_peer). Runs only inside a private network
// namespace with nothing but lo: CTest starts it through run_in_netns.sh, and it fails by itself elsewhere.
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "hal/host/bus.h"
#include "private_netns.h"
#include "protocol/frames.h"

extern char** environ;

namespace cdpr {
namespace {

using namespace protocol;

class Peer {
 public:
  explicit Peer(std::vector<std::string> args) {
    int out[2];
    if (pipe(out) != 0) return;
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, out[1], STDOUT_FILENO);
    posix_spawn_file_actions_addclose(&actions, out[0]);
    args.insert(args.begin(), CDPR_BUS_PEER);
    std::vector<char*> argv;
    argv.reserve(args.size() + 1);
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, CDPR_BUS_PEER, &actions, nullptr, argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&actions);
    close(out[1]);
    stdout_ = fdopen(out[0], "r");
  }
  ~Peer() {
    if (pid_ > 0) Wait();
    if (stdout_) fclose(stdout_);
  }
  bool started() const { return pid_ > 0; }
  std::string ReadLine() {
    char line[512] = {};
    if (!stdout_ || !fgets(line, sizeof line, stdout_)) return "";
    return line;
  }
  int Wait() {
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }

 private:
  pid_t pid_ = -1;
  FILE* stdout_ = nullptr;
};

class UdpBusTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string others = bus_test::InterfacesBesidesLoopback();
    ASSERT_TRUE(others.empty()) << "refusing to send multicast: this namespace has " << others
                                << "; run through scripts/run_in_netns.sh";
  }
  std::unique_ptr<hal::host::HostCan> Open(const std::string& uri) {
    std::string error;
    auto bus = hal::host::OpenBus(uri, error);
    EXPECT_NE(bus, nullptr) << error;
    return bus;
  }
  // Waits up to 10 s for a frame the predicate accepts.
  template <typename Pred>
  bool WaitFor(hal::Can& bus, Pred pred) {
    for (int i = 0; i < 100; ++i) {
      if (bus.Poll(100'000'000) != hal::Status::kOk) continue;
      hal::CanFrame f;
      while (bus.Receive(f) == hal::Status::kOk) {
        if (pred(f)) return true;
      }
    }
    return false;
  }
};

TEST_F(UdpBusTest, EverySyncIsAnsweredByTheOtherProcessInOrder) {
  const std::string uri = "udp:239.74.163.2:43113";
  auto bus = Open(uri);
  ASSERT_NE(bus, nullptr);
  constexpr int kCycles = 300;
  Peer peer({uri, "winch", "4", std::to_string(kCycles)});
  ASSERT_TRUE(peer.started());
  ASSERT_TRUE(WaitFor(*bus, [](const hal::CanFrame& f) { return f.id == WinchHeartbeat::IdOf(4); }))
      << "the peer never announced itself";
  for (int k = 0; k < kCycles; ++k) {
    hal::CanFrame f;
    ASSERT_EQ(Encode(Sync{static_cast<std::uint8_t>(k)}, f), hal::Status::kOk);
    ASSERT_EQ(bus->Send(f), hal::Status::kOk);
    ASSERT_EQ(bus->Poll(5'000'000'000), hal::Status::kOk) << "no feedback to Sync " << k;
    hal::CanFrame in;
    ASSERT_EQ(bus->Receive(in), hal::Status::kOk);
    WinchFeedback fb;
    std::uint8_t node = 0;
    ASSERT_EQ(Decode(in, fb, node), hal::Status::kOk) << "got id " << in.id << " (own frames must not come back)";
    EXPECT_EQ(node, 4);
    EXPECT_EQ(fb.sequence, (k & 0xFF) & 0x0F);
    EXPECT_EQ(fb.tension_n, static_cast<float>(static_cast<std::uint8_t>(k)) / 10.0f);
    EXPECT_EQ(fb.state, WinchState::kOperational);
  }
  EXPECT_EQ(peer.Wait(), 0);
  hal::CanFrame extra;
  EXPECT_EQ(bus->Receive(extra), hal::Status::kUnavailable);
  EXPECT_EQ(bus->malformed_count(), 0u);
}

TEST_F(UdpBusTest, UnpacedBurstIsCountedBySequenceNumbers) {
  const std::string uri = "udp:239.74.163.2:43114";
  auto bus = Open(uri);
  ASSERT_NE(bus, nullptr);
  constexpr int kFrames = 20000;
  Peer peer({uri, "count", std::to_string(kFrames), "2000"});
  ASSERT_TRUE(peer.started());
  ASSERT_TRUE(WaitFor(*bus, [](const hal::CanFrame& f) { return f.id == WinchHeartbeat::IdOf(1); }));
  for (int k = 0; k < kFrames; ++k) {
    hal::CanFrame f;
    ASSERT_EQ(Encode(WinchSetpoint{1.0f, 100.0f, static_cast<std::uint8_t>(k)}, 1 + k % 8, f), hal::Status::kOk);
    hal::Status s = bus->Send(f);
    while (s == hal::Status::kResourceExhausted) s = bus->Send(f);
    ASSERT_EQ(s, hal::Status::kOk);
  }
  const std::string report = peer.ReadLine();
  EXPECT_EQ(peer.Wait(), 0);
  int received = -1, lost = -1, duplicated = -1, overflow = -1;
  std::istringstream fields(report);
  std::string w[4];
  ASSERT_TRUE(fields >> w[0] >> received >> w[1] >> lost >> w[2] >> duplicated >> w[3] >> overflow) << report;
  ASSERT_TRUE(w[0] == "received" && w[1] == "lost" && w[2] == "duplicated" && w[3] == "overflow") << report;
  std::printf("burst of %d frames: received %d, lost %d (counted by sequence numbers)\n", kFrames, received, lost);
  EXPECT_GT(received, 0);
  EXPECT_EQ(duplicated, 0);
  // Every frame is either received or counted as lost (no run of 256 losses at this rate with 4 MiB).
  EXPECT_EQ(received + lost, kFrames);
}

}  // namespace
}  // namespace cdpr
