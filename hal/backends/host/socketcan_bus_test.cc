// The SocketCAN backend against the kernel's vcan: vcan0 classic (mtu 16), vcan1 CAN FD (mtu 72), as
// scripts/vm/run_in_vm.sh sets them up (on a desktop: sudo ip link add dev vcan0 type vcan && sudo ip link set
// vcan0 mtu 16 up, and vcan1 with mtu 72). Skips with the reason where they do not exist, fails in the VM.
// What is SocketCAN's own (counters, remote frames, bursts, the FD interface's classic frames); the bus
// contract's cases run over it in tests/bus/conformance.
#include <gtest/gtest.h>

#include "hal/host/bus.h"
#include "hal/host/system_clock.h"
#include "hal/testing/manual_clock.h"
#include "socketcan_test_support.h"

namespace cdpr::hal::host {
namespace {

constexpr std::int64_t kOneSecondNs = 1'000'000'000;
constexpr std::int64_t kQuietNs = 100'000'000;  // long enough for vcan's loopback under TCG

CanFrame Classic(std::uint32_t id, std::uint8_t size, std::uint8_t seed) {
  CanFrame f;
  f.id = id;
  f.size = size;
  for (int i = 0; i < size; ++i) f.data[i] = static_cast<std::uint8_t>(seed + i * 17);
  return f;
}

Status ReceiveWithin(HostCan& bus, CanFrame& frame, std::int64_t timeout_ns = kOneSecondNs) {
  if (bus.Poll(timeout_ns) != Status::kOk) return Status::kDeadlineExceeded;
  return bus.Receive(frame);
}

class SocketCanBusTest : public ::testing::Test {
 protected:
  void SetUp() override {
    CDPR_OPEN_VCAN_OR_SKIP(a_, "socketcan:vcan0");
    CDPR_OPEN_VCAN_OR_SKIP(b_, "socketcan:vcan0");
  }
  std::unique_ptr<HostCan> a_;
  std::unique_ptr<HostCan> b_;
};

TEST_F(SocketCanBusTest, ClassicFrameBetweenTwoSocketsAndNoEchoToTheSender) {
  const CanFrame f = Classic(0x181, 8, 3);
  ASSERT_EQ(a_->Send(f), Status::kOk);
  CanFrame got;
  ASSERT_EQ(ReceiveWithin(*b_, got), Status::kOk);
  EXPECT_EQ(got.id, 0x181u);
  EXPECT_FALSE(got.extended);
  EXPECT_FALSE(got.fd);
  EXPECT_FALSE(got.remote);
  EXPECT_EQ(got.size, 8);
  EXPECT_EQ(got.data, f.data);
  EXPECT_EQ(a_->Poll(kQuietNs), Status::kDeadlineExceeded);  // SocketCAN does not echo by default
  EXPECT_EQ(a_->Receive(got), Status::kUnavailable);
  EXPECT_EQ(a_->GetBusStatus().tx_frame_count, 1u);
  EXPECT_EQ(b_->GetBusStatus().rx_frame_count, 1u);
  EXPECT_EQ(b_->GetBusStatus().state, CanBusState::kErrorActive);
  EXPECT_FALSE(a_->SupportsFd());
}

TEST_F(SocketCanBusTest, BurstArrivesCompleteAndInSendOrder) {
  constexpr int kFrames = 200;
  for (int i = 0; i < kFrames; ++i) {
    ASSERT_EQ(a_->Send(Classic(0x100 + i, 2, static_cast<std::uint8_t>(i))), Status::kOk) << "frame " << i;
  }
  for (int i = 0; i < kFrames; ++i) {
    CanFrame got;
    ASSERT_EQ(ReceiveWithin(*b_, got), Status::kOk) << "frame " << i;
    EXPECT_EQ(got.id, 0x100u + i);
    EXPECT_EQ(got.data[0], static_cast<std::uint8_t>(i));
  }
  EXPECT_EQ(b_->Poll(kQuietNs), Status::kDeadlineExceeded);
  EXPECT_EQ(b_->GetBusStatus().rx_frame_count, static_cast<std::uint32_t>(kFrames));
  EXPECT_EQ(b_->GetBusStatus().rx_overflow_count, 0u);
}

TEST_F(SocketCanBusTest, FiltersPassMatchingIdsOfTheirKindOnly) {
  const CanFilter group{0x120, 0x7F0, false};  // standard ids 0x120..0x12F
  ASSERT_EQ(b_->SetFilters(&group, 1), Status::kOk);
  CanFrame extended_same_bits = Classic(0x125, 1, 2);
  extended_same_bits.extended = true;
  CanFrame remote = Classic(0x12F, 4, 0);
  remote.remote = true;
  ASSERT_EQ(a_->Send(Classic(0x11F, 1, 1)), Status::kOk);  // just below the group
  ASSERT_EQ(a_->Send(extended_same_bits), Status::kOk);    // right bits, wrong kind
  ASSERT_EQ(a_->Send(Classic(0x120, 1, 3)), Status::kOk);  // first of the group
  ASSERT_EQ(a_->Send(Classic(0x130, 1, 4)), Status::kOk);  // just above
  ASSERT_EQ(a_->Send(remote), Status::kOk);                // last of the group, a remote request
  CanFrame got;
  ASSERT_EQ(ReceiveWithin(*b_, got), Status::kOk);
  EXPECT_EQ(got.id, 0x120u);
  EXPECT_EQ(got.data[0], 3);
  ASSERT_EQ(ReceiveWithin(*b_, got), Status::kOk);
  EXPECT_EQ(got.id, 0x12Fu);
  EXPECT_TRUE(got.remote);
  EXPECT_EQ(got.size, 4);  // a remote frame's DLC
  EXPECT_EQ(b_->Poll(kQuietNs), Status::kDeadlineExceeded);

  ASSERT_EQ(b_->SetFilters(nullptr, 0), Status::kOk);  // empty list: everything again
  ASSERT_EQ(a_->Send(Classic(0x130, 1, 5)), Status::kOk);
  ASSERT_EQ(ReceiveWithin(*b_, got), Status::kOk);
  EXPECT_EQ(got.id, 0x130u);
}

TEST_F(SocketCanBusTest, ExtendedFilterDoesNotPassStandardFrames) {
  const CanFilter node{0x100, 0x1FFFFF00, true};  // extended ids 0x100..0x1FF
  ASSERT_EQ(b_->SetFilters(&node, 1), Status::kOk);
  ASSERT_EQ(a_->Send(Classic(0x142, 1, 0)), Status::kOk);  // the filter's bits, but a standard id
  CanFrame inside = Classic(0x1FF, 1, 7);
  inside.extended = true;
  ASSERT_EQ(a_->Send(inside), Status::kOk);
  CanFrame got;
  ASSERT_EQ(ReceiveWithin(*b_, got), Status::kOk);
  EXPECT_EQ(got.id, 0x1FFu);
  EXPECT_TRUE(got.extended);
  EXPECT_EQ(b_->Poll(kQuietNs), Status::kDeadlineExceeded);
}

TEST_F(SocketCanBusTest, ClassicInterfaceRefusesFramesTooLongForIt) {
  CanFrame fd = Classic(0x200, 12, 1);
  fd.fd = true;
  EXPECT_EQ(a_->Send(fd), Status::kUnimplemented);
  CanFrame nine = Classic(0x200, 8, 1);
  nine.size = 9;
  EXPECT_EQ(a_->Send(nine), Status::kInvalidArgument);
  EXPECT_EQ(b_->Poll(kQuietNs), Status::kDeadlineExceeded);  // nothing reached the bus
  EXPECT_EQ(a_->GetBusStatus().tx_frame_count, 0u);
}

TEST_F(SocketCanBusTest, ReceiveTimestampsOnTheConfiguredClock) {
  ::cdpr::hal::testing::ManualClock clock(123'456'789);
  BusOptions on_clock;
  on_clock.clock = &clock;
  std::unique_ptr<HostCan> c;
  CDPR_OPEN_VCAN_OR_SKIP(c, "socketcan:vcan0", on_clock);
  const SteadyClock steady;
  const std::int64_t before = steady.NowNs();
  ASSERT_EQ(a_->Send(Classic(0x55, 1, 0)), Status::kOk);
  CanFrame on_b;
  CanFrame on_c;
  ASSERT_EQ(ReceiveWithin(*b_, on_b), Status::kOk);
  const std::int64_t after = steady.NowNs();
  ASSERT_EQ(ReceiveWithin(*c, on_c), Status::kOk);
  EXPECT_EQ(on_c.timestamp_ns, 123'456'789);  // the simulator's clock, for byte-identical logs
  EXPECT_GE(on_b.timestamp_ns, before);       // CLOCK_MONOTONIC by default
  EXPECT_LE(on_b.timestamp_ns, after);
}

TEST(SocketCanFdBus, FdFramesOnTheFdInterface) {
  std::unique_ptr<HostCan> a;
  std::unique_ptr<HostCan> b;
  CDPR_OPEN_VCAN_OR_SKIP(a, "socketcan:vcan1");
  CDPR_OPEN_VCAN_OR_SKIP(b, "socketcan:vcan1");
  ASSERT_TRUE(a->SupportsFd()) << "vcan1 must have mtu 72 (ip link set vcan1 mtu 72)";
  CanFrame big = Classic(0x1ABCDE42, 64, 5);
  big.extended = true;
  big.fd = true;
  big.bitrate_switch = true;
  CanFrame passive = Classic(0x300, 12, 6);
  passive.fd = true;
  passive.error_state_indicator = true;
  const CanFrame classic = Classic(0x301, 8, 7);
  ASSERT_EQ(a->Send(big), Status::kOk);
  ASSERT_EQ(a->Send(passive), Status::kOk);
  ASSERT_EQ(a->Send(classic), Status::kOk);
  CanFrame got;
  ASSERT_EQ(ReceiveWithin(*b, got), Status::kOk);
  EXPECT_TRUE(got.fd);
  EXPECT_TRUE(got.extended);
  EXPECT_TRUE(got.bitrate_switch);
  EXPECT_FALSE(got.error_state_indicator);
  EXPECT_EQ(got.id, 0x1ABCDE42u);
  EXPECT_EQ(got.size, 64);
  EXPECT_EQ(got.data, big.data);
  ASSERT_EQ(ReceiveWithin(*b, got), Status::kOk);
  EXPECT_TRUE(got.fd);
  EXPECT_FALSE(got.bitrate_switch);
  EXPECT_TRUE(got.error_state_indicator);
  EXPECT_EQ(got.size, 12);
  EXPECT_EQ(got.data, passive.data);
  ASSERT_EQ(ReceiveWithin(*b, got), Status::kOk);
  EXPECT_FALSE(got.fd);  // a classic frame stays classic on an FD interface
  EXPECT_EQ(got.id, 0x301u);
  EXPECT_EQ(got.data, classic.data);
}

}  // namespace
}  // namespace cdpr::hal::host
