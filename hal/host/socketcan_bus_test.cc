// Runs against vcan0 where it exists (`sudo ip link add dev vcan0 type vcan && sudo ip link set up vcan0`);
// skips with the reason where it does not (e.g. a kernel without AF_CAN).
#include <gtest/gtest.h>

#include "hal/host/bus.h"

namespace cdpr::hal::host {
namespace {

class SocketCanBusTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string error;
    a_ = OpenBus("socketcan:vcan0", error);
    if (!a_) GTEST_SKIP() << "no vcan0 here: " << error;
    b_ = OpenBus("socketcan:vcan0", error);
    ASSERT_NE(b_, nullptr) << error;
  }
  std::unique_ptr<HostCan> a_;
  std::unique_ptr<HostCan> b_;
};

TEST_F(SocketCanBusTest, ClassicFrameBetweenTwoSockets) {
  CanFrame f;
  f.id = 0x181;
  f.size = 8;
  for (int i = 0; i < 8; ++i) f.data[i] = static_cast<std::uint8_t>(i * 17);
  ASSERT_EQ(a_->Send(f), Status::kOk);
  ASSERT_EQ(b_->Poll(1'000'000'000), Status::kOk);
  CanFrame got;
  ASSERT_EQ(b_->Receive(got), Status::kOk);
  EXPECT_EQ(got.id, 0x181u);
  EXPECT_EQ(got.size, 8);
  EXPECT_EQ(got.data, f.data);
  EXPECT_EQ(a_->Receive(got), Status::kUnavailable);  // no echo of its own frame
}

TEST_F(SocketCanBusTest, ExtendedFdFrameAndFilters) {
  if (!a_->SupportsFd()) GTEST_SKIP() << "vcan0 has the classic MTU (ip link set vcan0 mtu 72 for FD)";
  const CanFilter only{0x1ABCDE00, 0x1FFFFF00, true};
  ASSERT_EQ(b_->SetFilters(&only, 1), Status::kOk);
  CanFrame other;
  other.id = 0x100;
  other.size = 1;
  ASSERT_EQ(a_->Send(other), Status::kOk);
  CanFrame f;
  f.id = 0x1ABCDE42;
  f.extended = true;
  f.fd = true;
  f.bitrate_switch = true;
  f.size = 64;
  f.data[63] = 0xEE;
  ASSERT_EQ(a_->Send(f), Status::kOk);
  ASSERT_EQ(b_->Poll(1'000'000'000), Status::kOk);
  CanFrame got;
  ASSERT_EQ(b_->Receive(got), Status::kOk);
  EXPECT_EQ(got.id, 0x1ABCDE42u);
  EXPECT_TRUE(got.fd);
  EXPECT_TRUE(got.bitrate_switch);
  EXPECT_EQ(got.data[63], 0xEE);
}

}  // namespace
}  // namespace cdpr::hal::host
