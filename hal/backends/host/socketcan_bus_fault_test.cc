// The SocketCAN backend's errors: each a named status or a counted, reported fault, never silent. The cases
// that create, take down or delete an interface run only in the test VM (scripts/vm/run_in_vm.sh), on an
// interface of their own, so that they never touch a developer's vcan0.
#include <gtest/gtest.h>

#include <string>

#include "hal/host/bus.h"
#include "socketcan_test_support.h"

namespace cdpr::hal::host {
namespace {

using ::cdpr::hal::host::testing::InTestVm;
using ::cdpr::hal::host::testing::KernelHasCan;
using ::cdpr::hal::host::testing::Shell;

constexpr std::int64_t kOneSecondNs = 1'000'000'000;
constexpr const char* kOwnInterface = "cdprfault0";

CanFrame Frame(std::uint32_t id) {
  CanFrame f;
  f.id = id;
  f.size = 2;
  f.data[0] = 0xA5;
  return f;
}

std::string OpenError(const std::string& uri) {
  std::string error;
  const auto bus = OpenBus(uri, error);
  EXPECT_EQ(bus, nullptr);
  return error;
}

class SocketCanOpenErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!KernelHasCan()) {
      if (InTestVm()) FAIL() << "the test VM's kernel has no AF_CAN";
      GTEST_SKIP() << "this kernel has no SocketCAN (socket(AF_CAN) fails)";
    }
  }
};

TEST_F(SocketCanOpenErrors, InterfaceThatDoesNotExist) {
  EXPECT_EQ(OpenError("socketcan:cdprnone0"),
            "bus 'socketcan:cdprnone0': no such CAN interface 'cdprnone0' (No such device)");
}

TEST_F(SocketCanOpenErrors, InterfaceThatIsNotCan) {
  EXPECT_EQ(OpenError("socketcan:lo"), "bus 'socketcan:lo': 'lo' is not a CAN interface");
}

TEST_F(SocketCanOpenErrors, NameLongerThanTheKernelAllows) {
  EXPECT_EQ(OpenError("socketcan:vcan0123456789abc"),
            "bus 'socketcan:vcan0123456789abc': bad interface name "
            "'vcan0123456789abc'");
}

// Each case gets a fresh vcan interface of its own, created and deleted around it.
class SocketCanLinkFaults : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!InTestVm()) GTEST_SKIP() << "changes interfaces: runs only in the test VM (scripts/vm/run_in_vm.sh)";
    Shell(std::string("ip link del ") + kOwnInterface);
    ASSERT_EQ(Shell(std::string("ip link add dev ") + kOwnInterface + " type vcan"), 0);
    ASSERT_EQ(Shell(std::string("ip link set ") + kOwnInterface + " mtu 16"), 0);
  }
  void TearDown() override {
    if (InTestVm()) Shell(std::string("ip link del ") + kOwnInterface);
  }
  static int Ip(const std::string& args) { return Shell("ip link " + args); }
  static std::unique_ptr<HostCan> Open(std::string& error) {
    return OpenBus(std::string("socketcan:") + kOwnInterface, error);
  }
  // Opens a_ and b_ on the interface (which the case has brought up).
  void OpenTwo() {
    std::string error;
    a_ = Open(error);
    ASSERT_NE(a_, nullptr) << error;
    b_ = Open(error);
    ASSERT_NE(b_, nullptr) << error;
  }
  std::unique_ptr<HostCan> a_;
  std::unique_ptr<HostCan> b_;
};

TEST_F(SocketCanLinkFaults, InterfaceThatIsDownIsRefusedAtOpen) {
  std::string error;
  EXPECT_EQ(Open(error), nullptr);
  EXPECT_EQ(error, "bus 'socketcan:cdprfault0': CAN interface 'cdprfault0' is down (sudo ip link set up cdprfault0)");
}

TEST_F(SocketCanLinkFaults, GoingDownMidRunIsReportedAndRecovers) {
  ASSERT_EQ(Ip(std::string("set up ") + kOwnInterface), 0);
  ASSERT_NO_FATAL_FAILURE(OpenTwo());
  HostCan& a = *a_;
  HostCan& b = *b_;
  ASSERT_EQ(a.Send(Frame(0x10)), Status::kOk);
  CanFrame got;
  ASSERT_EQ(b.Poll(kOneSecondNs), Status::kOk);
  ASSERT_EQ(b.Receive(got), Status::kOk);

  ASSERT_EQ(Ip(std::string("set down ") + kOwnInterface), 0);
  EXPECT_EQ(a.Send(Frame(0x11)), Status::kFailedPrecondition);
  EXPECT_EQ(a.GetBusStatus().tx_dropped_count, 1u);
  EXPECT_EQ(a.GetBusStatus().state, CanBusState::kStopped);
  EXPECT_EQ(b.Poll(kOneSecondNs), Status::kOk);            // the socket's pending error wakes the poller...
  EXPECT_EQ(b.Receive(got), Status::kFailedPrecondition);  // ...and Receive names it
  EXPECT_EQ(b.Receive(got), Status::kUnavailable);         // reported once; the state stays
  EXPECT_EQ(b.GetBusStatus().state, CanBusState::kStopped);

  ASSERT_EQ(Ip(std::string("set up ") + kOwnInterface), 0);
  EXPECT_EQ(a.GetBusStatus().state, CanBusState::kErrorActive);
  ASSERT_EQ(a.Send(Frame(0x12)), Status::kOk);
  ASSERT_EQ(b.Poll(kOneSecondNs), Status::kOk);
  ASSERT_EQ(b.Receive(got), Status::kOk);
  EXPECT_EQ(got.id, 0x12u);
}

TEST_F(SocketCanLinkFaults, DeletedMidRunIsNotFound) {
  ASSERT_EQ(Ip(std::string("set up ") + kOwnInterface), 0);
  ASSERT_NO_FATAL_FAILURE(OpenTwo());
  HostCan& a = *a_;
  HostCan& b = *b_;
  ASSERT_EQ(Ip(std::string("del ") + kOwnInterface), 0);
  EXPECT_EQ(a.Send(Frame(0x10)), Status::kNotFound);
  EXPECT_EQ(a.GetBusStatus().tx_dropped_count, 1u);
  EXPECT_EQ(a.GetBusStatus().state, CanBusState::kStopped);
  CanFrame got;
  EXPECT_EQ(b.Poll(kOneSecondNs), Status::kOk);
  EXPECT_EQ(b.Receive(got), Status::kNotFound);
}

// vcan never stops its queue, so `txqueuelen 1` alone never fills: a netem qdisc that holds one frame for a
// second (limit 1) plays a controller whose transmit queue is full. The kernel answers ENOBUFS.
TEST_F(SocketCanLinkFaults, FullTransmitQueueIsCountedNotSilent) {
  ASSERT_EQ(Ip(std::string("set ") + kOwnInterface + " txqueuelen 1 up"), 0);
  ASSERT_EQ(Shell(std::string("tc qdisc add dev ") + kOwnInterface + " root netem delay 1s limit 1"), 0);
  ASSERT_NO_FATAL_FAILURE(OpenTwo());
  HostCan& a = *a_;
  HostCan& b = *b_;
  constexpr int kBurst = 20;
  int sent = 0;
  int exhausted = 0;
  for (int i = 0; i < kBurst; ++i) {
    const Status s = a.Send(Frame(0x100 + i));
    if (s == Status::kOk) ++sent;
    if (s == Status::kResourceExhausted) ++exhausted;
  }
  EXPECT_EQ(sent, 1);  // the one frame the queue holds
  EXPECT_EQ(exhausted, kBurst - 1);
  EXPECT_EQ(a.GetBusStatus().tx_frame_count, 1u);
  EXPECT_EQ(a.GetBusStatus().tx_dropped_count, static_cast<std::uint32_t>(kBurst - 1));
  CanFrame got;
  ASSERT_EQ(b.Poll(3 * kOneSecondNs), Status::kOk);  // the held frame still arrives
  ASSERT_EQ(b.Receive(got), Status::kOk);
  EXPECT_EQ(got.id, 0x100u);
  EXPECT_EQ(b.Poll(kOneSecondNs / 2), Status::kDeadlineExceeded);
}

}  // namespace
}  // namespace cdpr::hal::host
