// What only the in-process bus does: the order across senders, separate names, the receive clock, Poll
// across threads. The bus contract's cases run over it in tests/bus/conformance.
#include <gtest/gtest.h>

#include <thread>

#include "hal/host/bus.h"
#include "hal/testing/manual_clock.h"

namespace cdpr::hal::host {
namespace {

CanFrame Frame(std::uint32_t id, std::uint8_t first_byte = 0) {
  CanFrame f;
  f.id = id;
  f.size = 1;
  f.data[0] = first_byte;
  return f;
}

std::unique_ptr<HostCan> Open(const std::string& uri, const BusOptions& options = {}) {
  std::string error;
  auto bus = OpenBus(uri, error, options);
  EXPECT_NE(bus, nullptr) << error;
  return bus;
}

TEST(InprocBus, DeliversToEveryOtherEndpointInSendOrder) {
  auto a = Open("inproc:order");
  auto b = Open("inproc:order");
  auto c = Open("inproc:order");
  ASSERT_EQ(a->Send(Frame(0x10, 1)), Status::kOk);
  ASSERT_EQ(b->Send(Frame(0x20, 2)), Status::kOk);
  ASSERT_EQ(a->Send(Frame(0x30, 3)), Status::kOk);
  CanFrame f;
  ASSERT_EQ(c->Receive(f), Status::kOk);
  EXPECT_EQ(f.id, 0x10u);
  ASSERT_EQ(c->Receive(f), Status::kOk);
  EXPECT_EQ(f.id, 0x20u);
  ASSERT_EQ(c->Receive(f), Status::kOk);
  EXPECT_EQ(f.id, 0x30u);
  EXPECT_EQ(c->Receive(f), Status::kUnavailable);
  ASSERT_EQ(a->Receive(f), Status::kOk);  // a gets only b's frame
  EXPECT_EQ(f.id, 0x20u);
  EXPECT_EQ(a->Receive(f), Status::kUnavailable);
}

TEST(InprocBus, BusesWithDifferentNamesAreSeparate) {
  auto a = Open("inproc:left");
  auto b = Open("inproc:right");
  ASSERT_EQ(a->Send(Frame(1)), Status::kOk);
  CanFrame f;
  EXPECT_EQ(b->Receive(f), Status::kUnavailable);
}

TEST(InprocBus, ReceiveTimestampsOnTheConfiguredClock) {
  testing::ManualClock clock(42);
  BusOptions options;
  options.clock = &clock;
  auto rx = Open("inproc:stamps", options);
  auto tx = Open("inproc:stamps");
  ASSERT_EQ(tx->Send(Frame(0x181, 1)), Status::kOk);
  clock.SetNowNs(43);  // the stamp is the delivery's, not the read's
  CanFrame f;
  ASSERT_EQ(rx->Receive(f), Status::kOk);
  EXPECT_EQ(f.timestamp_ns, 42);
}

TEST(InprocBus, PollTimesOutAndWakesOnAFrameFromAnotherThread) {
  auto rx = Open("inproc:poll");
  auto tx = Open("inproc:poll");
  EXPECT_EQ(rx->Poll(0), Status::kDeadlineExceeded);
  EXPECT_EQ(rx->Poll(1000000), Status::kDeadlineExceeded);
  std::thread sender([&] { (void)tx->Send(Frame(0x55)); });  // the receiver's Poll below is under test
  EXPECT_EQ(rx->Poll(10'000'000'000), Status::kOk);          // returns as soon as the frame is there
  sender.join();
  CanFrame f;
  ASSERT_EQ(rx->Receive(f), Status::kOk);
  EXPECT_EQ(f.id, 0x55u);
}

}  // namespace
}  // namespace cdpr::hal::host
