#include "sim/can_log.h"

#include <gtest/gtest.h>

#include <string>

#include "hal/testing/manual_clock.h"

namespace cdpr::sim {
namespace {

std::string Line(const hal::CanFrame& f, std::int64_t t_ns, const char* iface = "can0") {
  char buf[kCandumpLineCapacity];
  const std::size_t n = FormatCandumpLine(f, t_ns, iface, buf, sizeof buf);
  return std::string(buf, n);
}

hal::CanFrame Classic(std::uint32_t id, std::initializer_list<std::uint8_t> bytes) {
  hal::CanFrame f;
  f.id = id;
  for (std::uint8_t b : bytes) f.data[f.size++] = b;
  return f;
}

// One frame deep: what is sent is received once.
struct Loopback final : hal::Can {
  hal::CanFrame held;
  bool full = false;
  hal::Status DoSend(const hal::CanFrame& f) override {
    held = f;
    full = true;
    return hal::Status::kOk;
  }
  hal::Status DoReceive(hal::CanFrame& f) override {
    if (!full) return hal::Status::kUnavailable;
    f = held;
    full = false;
    return hal::Status::kOk;
  }
  hal::Status DoPoll(std::int64_t) override { return hal::Status::kOk; }
  hal::Status DoSetFilters(const hal::CanFilter*, std::size_t) override { return hal::Status::kOk; }
  hal::CanBusStatus DoGetBusStatus() const override { return {}; }
  bool DoSupportsFd() const override { return false; }
};

// The expected lines are written by hand in the format of can-utils' candump -l (lib.c sprint_canframe).
TEST(CandumpLine, ClassicStandardFrame) {
  EXPECT_EQ(Line(Classic(0x183, {0xDE, 0xAD, 0x00, 0x0F}), 4'441'000'123), "(0000000004.441000) can0 183#DEAD000F\n");
  EXPECT_EQ(Line(Classic(0x080, {}), 0), "(0000000000.000000) can0 080#\n");
  EXPECT_EQ(Line(Classic(0x7FF, {1}), 999'999), "(0000000000.000999) can0 7FF#01\n");
}

TEST(CandumpLine, ExtendedIdHasEightDigits) {
  hal::CanFrame f = Classic(0x1ABCDEF, {0xAB});
  f.extended = true;
  EXPECT_EQ(Line(f, 12'000'000'000, "vcan1"), "(0000000012.000000) vcan1 01ABCDEF#AB\n");
}

TEST(CandumpLine, FdFrameCarriesItsFlags) {
  hal::CanFrame f = Classic(0x123, {});
  f.fd = true;
  f.size = 12;
  for (int i = 0; i < 12; ++i) f.data[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(i);
  f.bitrate_switch = true;
  EXPECT_EQ(Line(f, 1'000), "(0000000000.000001) can0 123##1000102030405060708090A0B\n");
  f.error_state_indicator = true;
  f.bitrate_switch = false;
  f.size = 0;
  EXPECT_EQ(Line(f, 0), "(0000000000.000000) can0 123##2\n");
}

TEST(CandumpLine, RemoteRequestHasNoData) {
  hal::CanFrame f = Classic(0x701, {9, 9});
  f.remote = true;
  EXPECT_EQ(Line(f, 0), "(0000000000.000000) can0 701#R\n");
}

TEST(CandumpLine, RefusesNegativeTimeAndShortBuffers) {
  char buf[kCandumpLineCapacity];
  EXPECT_EQ(FormatCandumpLine(Classic(0x100, {1}), -1, "can0", buf, sizeof buf), 0u);
  const std::string full = "(0000000000.000000) can0 100#01\n";
  EXPECT_EQ(FormatCandumpLine(Classic(0x100, {1}), 0, "can0", buf, full.size()), 0u);  // no room for the nul
  EXPECT_EQ(FormatCandumpLine(Classic(0x100, {1}), 0, "can0", buf, full.size() + 1), full.size());
}

TEST(CanLogTap, LogsWhatPassesBothWaysAtTheClocksTime) {
  hal::testing::ManualClock clock;
  Loopback loop;
  CanLogTap tap(loop, clock);
  const std::string path = ::testing::TempDir() + "/can_log_tap_test.log";
  std::string error;
  ASSERT_TRUE(tap.Open(path, "can0", &error)) << error;
  clock.SetNowNs(2'500'000);
  ASSERT_EQ(tap.Send(Classic(0x201, {0x12})), hal::Status::kOk);
  clock.SetNowNs(3'000'000);
  hal::CanFrame got;
  ASSERT_EQ(tap.Receive(got), hal::Status::kOk);
  EXPECT_EQ(tap.Receive(got), hal::Status::kUnavailable);  // nothing: nothing logged
  ASSERT_TRUE(tap.Close(&error)) << error;
  EXPECT_EQ(tap.frames_logged(), 2u);
  std::FILE* f = std::fopen(path.c_str(), "r");
  ASSERT_NE(f, nullptr);
  char text[256] = {};
  const std::size_t n = std::fread(text, 1, sizeof text - 1, f);
  std::fclose(f);
  EXPECT_EQ(std::string(text, n), "(0000000000.002500) can0 201#12\n(0000000000.003000) can0 201#12\n");
}

TEST(CanLogTap, NamesAFileItCannotWriteAndABadInterface) {
  hal::testing::ManualClock clock;
  Loopback null;
  CanLogTap tap(null, clock);
  std::string error;
  EXPECT_FALSE(tap.Open("/nonexistent-dir/x.log", "can0", &error));
  EXPECT_NE(error.find("/nonexistent-dir/x.log"), std::string::npos) << error;
  EXPECT_FALSE(tap.Open(::testing::TempDir() + "/y.log", "can 0", &error));
  EXPECT_NE(error.find("'can 0'"), std::string::npos) << error;
}

}  // namespace
}  // namespace cdpr::sim
