#include "protocol/sequence.h"

#include <gtest/gtest.h>

namespace cdpr::protocol {
namespace {

TEST(NextSequence, WrapsAtTheCounterWidth) {
  EXPECT_EQ(NextSequence<4>(14), 15);
  EXPECT_EQ(NextSequence<4>(15), 0);
  EXPECT_EQ(NextSequence<8>(255), 0);
}

TEST(SequenceTracker, TellsLossFromDuplication) {
  SequenceTracker<4> t;
  std::uint32_t lost = 99;
  EXPECT_EQ(t.Observe(14, &lost), SequenceResult::kFirst);
  EXPECT_EQ(lost, 0u);
  EXPECT_EQ(t.Observe(15), SequenceResult::kInOrder);
  EXPECT_EQ(t.Observe(0), SequenceResult::kInOrder);  // across the wrap
  EXPECT_EQ(t.Observe(0), SequenceResult::kDuplicate);
  EXPECT_EQ(t.Observe(3, &lost), SequenceResult::kGap);  // 1 and 2 lost
  EXPECT_EQ(lost, 2u);
  EXPECT_EQ(t.Observe(1, &lost), SequenceResult::kGap);  // 4..15, 0: 13 lost across the wrap
  EXPECT_EQ(lost, 13u);
  EXPECT_EQ(t.lost_count(), 15u);
  EXPECT_EQ(t.duplicate_count(), 1u);
  t.Reset();
  EXPECT_EQ(t.Observe(7), SequenceResult::kFirst);
}

}  // namespace
}  // namespace cdpr::protocol
