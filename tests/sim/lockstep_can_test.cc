// LockstepCan, the simulator's deterministic delivery on an asynchronous bus (host_sim/sim/lockstep_can.h),
// over the HAL's FakeCan: a node sees exactly the frames counted for it, in id order (stable within an id),
// filtered by its acceptance filters, and SyncTo says whether the expected count arrived.
#include "sim/lockstep_can.h"

#include <gtest/gtest.h>

#include "hal/testing/fake_can.h"
#include "protocol/frames.h"

namespace cdpr::sim {
namespace {

hal::CanFrame Frame(std::uint32_t id, std::uint8_t tag) {
  hal::CanFrame f;
  f.id = id;
  f.size = 1;
  f.data[0] = tag;
  return f;
}

bool WantsBelow0x300(std::uint32_t id) { return id < 0x300; }

// What the node then receives, as (id, tag) pairs in order.
std::vector<std::pair<std::uint32_t, int>> Drain(hal::Can& can) {
  std::vector<std::pair<std::uint32_t, int>> out;
  hal::CanFrame f;
  while (can.Receive(f) == hal::Status::kOk) out.emplace_back(f.id, f.data[0]);
  return out;
}

TEST(LockstepCan, DeliversEachBatchInIdOrderStableWithinAnIdAndDropsUnwantedUncounted) {
  hal::testing::FakeCan bus;
  LockstepCan node(bus, &WantsBelow0x300);
  for (const auto& [id, tag] : {std::pair{0x210u, 1}, {0x700u, 2}, {0x080u, 3}, {0x210u, 4}, {0x000u, 5}}) {
    ASSERT_TRUE(bus.InjectReceive(Frame(id, static_cast<std::uint8_t>(tag))));
  }
  EXPECT_TRUE(node.SyncTo(4, 1'000'000));
  EXPECT_EQ(node.received_total(), 4u);  // 0x700 not wanted: dropped, not counted
  using P = std::pair<std::uint32_t, int>;
  EXPECT_EQ(Drain(node), (std::vector<P>{{0x000, 5}, {0x080, 3}, {0x210, 1}, {0x210, 4}}));
  EXPECT_EQ(node.Poll(0), hal::Status::kDeadlineExceeded);
}

TEST(LockstepCan, SyncToIsTrueExactlyWhenTheExpectedCountHasArrived) {
  hal::testing::FakeCan bus;
  LockstepCan node(bus, &WantsBelow0x300);
  ASSERT_TRUE(bus.InjectReceive(Frame(0x201, 1)));
  ASSERT_TRUE(bus.InjectReceive(Frame(0x202, 2)));
  EXPECT_FALSE(node.SyncTo(3, 1'000'000));  // one short: the poll times out
  EXPECT_EQ(node.received_total(), 2u);
  EXPECT_EQ(Drain(node).size(), 2u);  // what did arrive is delivered
  ASSERT_TRUE(bus.InjectReceive(Frame(0x203, 3)));
  EXPECT_TRUE(node.SyncTo(3, 1'000'000));  // exactly the expected total
  EXPECT_EQ(Drain(node).size(), 1u);
  // Everything expected is in: a later frame waits in the endpoint for the next tick's sync...
  ASSERT_TRUE(bus.InjectReceive(Frame(0x204, 4)));
  EXPECT_TRUE(node.SyncTo(3, 1'000'000));
  EXPECT_TRUE(Drain(node).empty());
  EXPECT_EQ(node.received_total(), 3u);
  // ... and a zero timeout drains whatever is there.
  EXPECT_TRUE(node.SyncTo(3, 0));
  EXPECT_EQ(node.received_total(), 4u);
  EXPECT_EQ(Drain(node).size(), 1u);
}

TEST(LockstepCan, AcceptanceFiltersApplyAfterCounting) {
  hal::testing::FakeCan bus;
  LockstepCan node(bus, nullptr);  // every frame wanted
  const hal::CanFilter only_0x205{0x205, 0x7FF, false};
  ASSERT_EQ(node.SetFilters(&only_0x205, 1), hal::Status::kOk);
  ASSERT_TRUE(bus.InjectReceive(Frame(0x204, 1)));
  ASSERT_TRUE(bus.InjectReceive(Frame(0x205, 2)));
  EXPECT_TRUE(node.SyncTo(2, 1'000'000));
  EXPECT_EQ(node.received_total(), 2u);  // the count is of frames sent to the node, filtered or not
  using P = std::pair<std::uint32_t, int>;
  EXPECT_EQ(Drain(node), (std::vector<P>{{0x205, 2}}));
}

TEST(LockstepCan, CoordinatorFramesAreExactlyThoseAWinchNeeds) {
  using namespace protocol;
  // The winch nodes' edges, and one node beyond them on each side.
  const auto beyond_last = static_cast<std::uint8_t>(kLastWinchNode + 1);
  for (const std::uint32_t id : {StateCommand::kId, Sync::kId, CoordinatorHeartbeat::kId,
                                 WinchSetpoint::IdOf(kFirstWinchNode), WinchSetpoint::IdOf(kLastWinchNode),
                                 ParameterRequest::IdOf(kFirstWinchNode), ParameterRequest::IdOf(kLastWinchNode)}) {
    EXPECT_TRUE(IsCoordinatorFrame(id)) << std::hex << id;
    EXPECT_FALSE(IsWinchFrame(id)) << std::hex << id;
  }
  for (const std::uint32_t id : {WinchSetpoint::IdOf(0), WinchSetpoint::IdOf(beyond_last), ParameterRequest::IdOf(0),
                                 ParameterRequest::IdOf(beyond_last), WinchFeedback::IdOf(1), FaultReport::IdOf(1),
                                 ParameterResponse::IdOf(1), WinchHeartbeat::IdOf(1)}) {
    EXPECT_FALSE(IsCoordinatorFrame(id)) << std::hex << id;
    EXPECT_TRUE(IsWinchFrame(id)) << std::hex << id;
  }
}

}  // namespace
}  // namespace cdpr::sim
