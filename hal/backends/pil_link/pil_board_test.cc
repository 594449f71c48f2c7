// The PIL board (pil_board.h) on a host byte queue: a good tick puts its inputs into the HAL devices; each
// kind of bad tick is counted as itself, latches the link fault (CAN bus-off, sends refused, brake on) and
// is answered; the tick time check at its edge (exactly one period on: good; one nanosecond more: a gap).
#include "pil_link/pil_board.h"

#include <gtest/gtest.h>

#include <deque>
#include <memory>
#include <vector>

namespace cdpr::pil_link {
namespace {

class QueueTransport final : public LinkTransport {
 public:
  std::deque<std::uint8_t> in;
  std::vector<std::uint8_t> out;

 private:
  std::size_t DoRead(std::uint8_t* data, std::size_t size) override {
    std::size_t n = 0;
    while (n < size && !in.empty()) data[n++] = in.front(), in.pop_front();
    return n;
  }
  bool DoWrite(const std::uint8_t* data, std::size_t size) override {
    out.insert(out.end(), data, data + size);
    return true;
  }
};

class PilBoardTest : public ::testing::Test {
 protected:
  void Push(MessageType type, std::uint32_t sequence, const std::uint8_t* payload, std::size_t size) {
    std::vector<std::uint8_t> f(kMaxFrameBytes);
    f.resize(EncodeFrame(type, sequence, payload, size, f.data(), f.size()));
    transport_.in.insert(transport_.in.end(), f.begin(), f.end());
  }
  void PushTick(std::uint32_t sequence, const TickMessage& tick) {
    std::uint8_t p[kMaxPayload];
    Push(MessageType::kTick, sequence, p, Encode(tick, p, sizeof p));
  }
  void Started() {
    StartMessage s;
    s.count = 1;
    s.parameters[0] = {0, 3.0f};
    std::uint8_t p[kMaxPayload];
    Push(MessageType::kStart, 0, p, Encode(s, p, sizeof p));
    StartMessage got;
    ASSERT_TRUE(board_->WaitStart(got));
    ASSERT_EQ(got.count, 1);
    board_->set_control_period_ns(kPeriod);
  }
  static TickMessage Tick(std::int64_t time_ns) {
    TickMessage t;
    t.time_ns = time_ns;
    t.encoder_status = hal::Status::kOk;
    t.encoder = {4242, time_ns};
    t.tension_status = hal::Status::kOk;
    t.tension = {1500.0f, time_ns};
    t.slope_status = hal::Status::kUnavailable;
    t.torque_limit_nm = 80.0f;
    t.velocity_limit_rad_per_s = 30.0f;
    t.received.count = 2;
    t.received.frames[0].id = 0x080;
    t.received.frames[1].id = 0x201;
    t.received.frames[1].size = 1;
    return t;
  }
  void ExpectLatched() {
    EXPECT_TRUE(board_->link_fault());
    EXPECT_EQ(board_->can().GetBusStatus().state, hal::CanBusState::kBusOff);
    EXPECT_TRUE(board_->drum().GetStatus().brake_engaged);
    hal::CanFrame f;
    board_->BeginReply();
    EXPECT_EQ(board_->can().Send(f), hal::Status::kFailedPrecondition);
  }

  static constexpr std::int64_t kPeriod = 1'000'000;
  QueueTransport transport_;
  std::unique_ptr<PilBoard> board_ = std::make_unique<PilBoard>(transport_);
};

TEST_F(PilBoardTest, GoodTickFeedsTheDevicesAndTheReplyCarriesTheFramesSent) {
  Started();
  PushTick(1, Tick(5 * kPeriod));
  ASSERT_EQ(board_->WaitTick(), PilBoard::Tick::kStep);
  EXPECT_EQ(board_->clock().NowNs(), 5 * kPeriod);
  hal::EncoderReading e;
  EXPECT_EQ(board_->encoder().Read(e), hal::Status::kOk);
  EXPECT_EQ(e.counts, 4242);
  hal::TensionReading t;
  EXPECT_EQ(board_->tension().Read(t), hal::Status::kOk);
  EXPECT_EQ(t.tension_n, 1500.0f);
  hal::SlopeReading s;
  EXPECT_EQ(board_->slope().Read(s), hal::Status::kUnavailable);
  const hal::CanFilter only_0x201{0x201, 0x7FF, false};
  ASSERT_EQ(board_->can().SetFilters(&only_0x201, 1), hal::Status::kOk);
  hal::CanFrame f;
  ASSERT_EQ(board_->can().Receive(f), hal::Status::kOk);
  EXPECT_EQ(f.id, 0x201u);
  EXPECT_EQ(board_->can().Receive(f), hal::Status::kUnavailable);

  // The drive: a command at the limit is taken, above it is clamped and said so.
  ASSERT_EQ(board_->drum().Enable(true), hal::Status::kOk);
  ASSERT_EQ(board_->drum().SetBrake(false), hal::Status::kOk);
  EXPECT_EQ(board_->drum().CommandVelocity(30.0f), hal::Status::kOk);
  EXPECT_EQ(board_->drum().CommandVelocity(-30.5f), hal::Status::kOutOfRange);

  TickReplyMessage& r = board_->BeginReply();
  hal::CanFrame out;
  out.id = 0x181;
  out.size = 2;
  EXPECT_EQ(board_->can().Send(out), hal::Status::kOk);
  ASSERT_TRUE(board_->SendReply());
  EXPECT_EQ(r.answers_sequence, 1u);
  EXPECT_EQ(r.command, -30.0f);
  EXPECT_FALSE(r.brake_engaged);
  ASSERT_EQ(r.sent.count, 1);
  EXPECT_EQ(r.sent.frames[0].id, 0x181u);
  EXPECT_EQ(r.link.Total(), 0u);
  EXPECT_FALSE(board_->link_fault());
}

TEST_F(PilBoardTest, TickTimeExactlyOnePeriodOnIsGoodOneNanosecondMoreIsAGap) {
  Started();
  PushTick(1, Tick(kPeriod));
  PushTick(2, Tick(2 * kPeriod));
  PushTick(3, Tick(3 * kPeriod + 1));
  EXPECT_EQ(board_->WaitTick(), PilBoard::Tick::kStep);
  EXPECT_EQ(board_->WaitTick(), PilBoard::Tick::kStep);
  EXPECT_FALSE(board_->link_fault());
  EXPECT_EQ(board_->WaitTick(), PilBoard::Tick::kBad);
  EXPECT_EQ(board_->counters().time_gaps, 1u);
  EXPECT_EQ(board_->counters().Total(), 1u);
  EXPECT_EQ(board_->clock().NowNs(), 2 * kPeriod);  // the bad tick's inputs are not taken
  ExpectLatched();
  // Latched: a good tick afterwards steps (the controller then holds for bus-off), the fault stays.
  PushTick(4, Tick(3 * kPeriod));
  EXPECT_EQ(board_->WaitTick(), PilBoard::Tick::kStep);
  ExpectLatched();
}

TEST_F(PilBoardTest, EachBadFrameIsCountedAsItself) {
  Started();
  PushTick(2, Tick(kPeriod));  // sequence 1 expected
  EXPECT_EQ(board_->WaitTick(), PilBoard::Tick::kBad);
  EXPECT_EQ(board_->counters().out_of_sequence, 1u);
  ExpectLatched();

  std::uint8_t p[kMaxPayload];
  const std::size_t n = Encode(Tick(kPeriod), p, sizeof p);
  std::vector<std::uint8_t> f(kMaxFrameBytes);
  f.resize(EncodeFrame(MessageType::kTick, 1, p, n, f.data(), f.size()));
  f[kHeaderBytes + 3] ^= 0x80;
  transport_.in.insert(transport_.in.end(), f.begin(), f.end());
  EXPECT_EQ(board_->WaitTick(), PilBoard::Tick::kBad);
  EXPECT_EQ(board_->counters().bad_checksum, 1u);

  Push(MessageType::kTick, 1, p, n - 1);  // a good frame whose payload is one byte short
  EXPECT_EQ(board_->WaitTick(), PilBoard::Tick::kBad);
  EXPECT_EQ(board_->counters().malformed, 1u);

  const std::uint8_t long_header[kHeaderBytes] = {'P', 'L', 0x02, kLinkVersion, 2, 0, 0, 0, 0xFF, 0xFF};
  transport_.in.insert(transport_.in.end(), long_header, long_header + kHeaderBytes);
  EXPECT_EQ(board_->WaitTick(), PilBoard::Tick::kBad);
  EXPECT_EQ(board_->counters().bad_length, 1u);
  EXPECT_EQ(board_->counters().Total(), 4u);

  Push(MessageType::kStop, 2, nullptr, 0);  // sequence 1 was the malformed tick's
  EXPECT_EQ(board_->WaitTick(), PilBoard::Tick::kStop);
  EXPECT_EQ(board_->WaitTick(), PilBoard::Tick::kEnded);
}

TEST_F(PilBoardTest, StartMustBeTheFirstFrameWithSequenceZero) {
  StartMessage s;
  std::uint8_t p[kMaxPayload];
  Push(MessageType::kStart, 1, p, Encode(s, p, sizeof p));
  StartMessage got;
  EXPECT_FALSE(board_->WaitStart(got));
  PilBoard second(transport_);
  PushTick(0, Tick(0));
  EXPECT_FALSE(second.WaitStart(got));
}

}  // namespace
}  // namespace cdpr::pil_link
