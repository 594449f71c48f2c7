// Worst-case frame lengths against the numbers Linux's include/linux/can/length.h gives (platform-facts).
#include "protocol/bus_load.h"

#include <gtest/gtest.h>

namespace cdpr::protocol {
namespace {

TEST(WorstCaseBits, ClassicStandardIdMatchesLinux) {
  EXPECT_EQ(WorstCaseBits(0, false, false, false).nominal_bits, 55u);
  EXPECT_EQ(WorstCaseBits(4, false, false, false).nominal_bits, 95u);
  EXPECT_EQ(WorstCaseBits(6, false, false, false).nominal_bits, 115u);
  EXPECT_EQ(WorstCaseBits(8, false, false, false).nominal_bits, 135u);
  EXPECT_EQ(WorstCaseBits(8, false, false, false).data_bits, 0u);
}

TEST(WorstCaseBits, ClassicExtendedIdMatchesLinux) {
  EXPECT_EQ(WorstCaseBits(8, true, false, false).nominal_bits, 160u);
}

TEST(WorstCaseBits, PlatformFactsCycleBudget) {
  // 8 nodes x (8-byte setpoint + 8-byte feedback) = 2160 bits per cycle.
  EXPECT_EQ(16 * WorstCaseBits(8, false, false, false).nominal_bits, 2160u);
  // SYNC (0 bytes) + 2 broadcast 8-byte setpoints + 8 x 4-byte feedback = 1085 bits.
  EXPECT_EQ(WorstCaseBits(0, false, false, false).nominal_bits +
                2 * WorstCaseBits(8, false, false, false).nominal_bits +
                8 * WorstCaseBits(4, false, false, false).nominal_bits,
            1085u);
}

TEST(WorstCaseBits, FdFrameIsLongerWithoutBitRateSwitchAndSplitWithIt) {
  const FrameBits plain = WorstCaseBits(64, false, true, false);
  const FrameBits brs = WorstCaseBits(64, false, true, true);
  EXPECT_EQ(plain.data_bits, 0u);
  EXPECT_EQ(brs.nominal_bits + brs.data_bits, plain.nominal_bits);
  // 64 data bytes alone are 512 bits before stuffing; the arbitration phase stays ~30 bits.
  EXPECT_GT(brs.data_bits, 512u + 512u / 5);
  EXPECT_LT(brs.nominal_bits, 40u);
  // An FD frame of 8 bytes carries the longer CRC-17 and the stuff count: longer than the classic one.
  EXPECT_GT(WorstCaseBits(8, false, true, false).nominal_bits, 135u);
}

TEST(WorstCaseBits, FdSizesArePaddedToTheirDlc) {
  hal::CanFrame f;
  f.fd = true;
  f.size = 9;  // goes out as 12 bytes
  EXPECT_EQ(WorstCaseBits(f).nominal_bits, WorstCaseBits(12, false, true, false).nominal_bits);
}

TEST(WorstCaseDuration, OneBitPerMicrosecondAtOneMegabit) {
  EXPECT_EQ(WorstCaseDurationNs(WorstCaseBits(8, false, false, false), 1000000, 1000000), 135000);
  const FrameBits brs = WorstCaseBits(64, false, true, true);
  EXPECT_EQ(WorstCaseDurationNs(brs, 1000000, 5000000), brs.nominal_bits * 1000 + (brs.data_bits * 1000 + 4) / 5);
}

}  // namespace
}  // namespace cdpr::protocol
