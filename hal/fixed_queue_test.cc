#include "hal/fixed_queue.h"

#include <gtest/gtest.h>

namespace cdpr::hal {
namespace {

TEST(FixedQueue, KeepsOrderAndRefusesOnlyWhenFull) {
  FixedQueue<int, 3> q;
  EXPECT_TRUE(q.empty());
  EXPECT_EQ(q.capacity(), 3u);
  ASSERT_TRUE(q.Push(1));
  ASSERT_TRUE(q.Push(2));
  ASSERT_TRUE(q.Push(3));
  EXPECT_TRUE(q.full());
  EXPECT_FALSE(q.Push(4));  // the third was the last that fits
  EXPECT_EQ(q.size(), 3u);
  EXPECT_EQ(q[0], 1);
  EXPECT_EQ(q[2], 3);
  int v = 0;
  ASSERT_TRUE(q.Pop(v));
  EXPECT_EQ(v, 1);
  ASSERT_TRUE(q.Push(4));  // wraps around the storage
  EXPECT_EQ(q[2], 4);
  for (int expected : {2, 3, 4}) {
    ASSERT_TRUE(q.Pop(v));
    EXPECT_EQ(v, expected);
  }
  EXPECT_FALSE(q.Pop(v));
  EXPECT_EQ(v, 4);  // a refused Pop leaves the output alone
}

TEST(FixedQueue, ClearEmpties) {
  FixedQueue<int, 2> q;
  ASSERT_TRUE(q.Push(7));
  q.Clear();
  EXPECT_TRUE(q.empty());
  int v = 0;
  EXPECT_FALSE(q.Pop(v));
}

// A policy that copies only the low byte and keeps the destination's others: an assignment in Push or Pop
// would show as the high bytes of the source.
struct LowByteCopy {
  static void Copy(const int& from, int& to) { to = (from & 0xFF) + (to & ~0xFF); }
};

TEST(FixedQueue, ValuesGoInAndOutThroughTheCopyPolicy) {
  FixedQueue<int, 2, LowByteCopy> q;
  ASSERT_TRUE(q.Push(0x1234));
  EXPECT_EQ(q[0], 0x34);  // Push copied into a zeroed slot
  int v = 0x5600;
  ASSERT_TRUE(q.Pop(v));
  EXPECT_EQ(v, 0x5634);  // Pop copied 0x34 into an output that keeps its high bytes
}

}  // namespace
}  // namespace cdpr::hal
