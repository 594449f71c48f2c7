// The link framing (link_frame.h) and messages (link_messages.h): the CRC against its check value, frames
// through the decoder in every chunking, each kind of bad frame reported as itself and the decoder finding
// the next good frame after it, and messages that round-trip exactly or are refused.
#include "pil_link/link_frame.h"

#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "pil_link/link_messages.h"

namespace cdpr::pil_link {
namespace {

std::vector<std::uint8_t> Frame(MessageType type, std::uint32_t sequence, const std::vector<std::uint8_t>& payload) {
  std::vector<std::uint8_t> out(kMaxFrameBytes);
  const std::size_t n = EncodeFrame(type, sequence, payload.data(), payload.size(), out.data(), out.size());
  out.resize(n);
  return out;
}

// Feeds a stream to a decoder in chunks of at most `chunk` bytes and collects every result but kNeedMore.
struct Outcome {
  std::vector<DecodeResult> results;
  std::vector<std::vector<std::uint8_t>> payloads;
  std::vector<std::uint32_t> sequences;
};
Outcome DecodeStream(const std::vector<std::uint8_t>& stream, std::size_t chunk) {
  FrameDecoder d;
  Outcome o;
  std::size_t at = 0;
  for (;;) {
    std::size_t n = d.wanted();
    if (n > chunk) n = chunk;
    if (n > stream.size() - at) n = stream.size() - at;
    if (n == 0 && d.wanted() > 0) break;
    std::size_t used = 0;
    const DecodeResult r = d.Feed(stream.data() + at, n, used);
    EXPECT_EQ(used, n);
    at += used;
    if (r == DecodeResult::kNeedMore) continue;
    o.results.push_back(r);
    if (r == DecodeResult::kFrame) {
      o.payloads.emplace_back(d.frame().payload, d.frame().payload + d.frame().payload_size);
      o.sequences.push_back(d.frame().sequence);
    }
  }
  return o;
}

TEST(LinkFrame, Crc32CheckValue) {
  const char* text = "123456789";
  EXPECT_EQ(Crc32(reinterpret_cast<const std::uint8_t*>(text), 9), 0xCBF43926u);
  EXPECT_EQ(Crc32(nullptr, 0), 0u);
}

TEST(LinkFrame, LayoutIsTheDocumentedOne) {
  const std::vector<std::uint8_t> f = Frame(MessageType::kTick, 0x01020304u, {0xAA, 0xBB});
  ASSERT_EQ(f.size(), kHeaderBytes + 2 + kCrcBytes);
  const std::vector<std::uint8_t> header = {'P', 'L', 0x02, kLinkVersion, 0x04, 0x03, 0x02, 0x01, 0x02, 0x00};
  EXPECT_EQ(std::vector<std::uint8_t>(f.begin(), f.begin() + kHeaderBytes), header);
  const std::uint32_t crc = Crc32(f.data(), kHeaderBytes + 2);
  EXPECT_EQ(f[12], crc & 0xFF);
  EXPECT_EQ(f[15], crc >> 24);
}

TEST(LinkFrame, EncodeRefusesTooLongPayloadAndSmallBuffer) {
  std::vector<std::uint8_t> payload(kMaxPayload + 1);
  std::vector<std::uint8_t> out(kMaxFrameBytes + 1);
  EXPECT_EQ(EncodeFrame(MessageType::kTick, 0, payload.data(), kMaxPayload + 1, out.data(), out.size()), 0u);
  EXPECT_EQ(EncodeFrame(MessageType::kTick, 0, payload.data(), kMaxPayload, out.data(), out.size()), kMaxFrameBytes);
  EXPECT_EQ(EncodeFrame(MessageType::kTick, 0, payload.data(), 4, out.data(), kHeaderBytes + 4 + kCrcBytes - 1), 0u);
}

TEST(LinkFrame, FramesDecodeInAnyChunking) {
  std::vector<std::uint8_t> stream;
  for (std::uint32_t s = 0; s < 3; ++s) {
    const std::vector<std::uint8_t> f =
        Frame(MessageType::kTick, s, std::vector<std::uint8_t>(std::size_t{s} * 7, 'P'));
    stream.insert(stream.end(), f.begin(), f.end());
  }
  for (std::size_t chunk : {std::size_t{1}, std::size_t{3}, std::size_t{10}, kMaxFrameBytes}) {
    const Outcome o = DecodeStream(stream, chunk);
    ASSERT_EQ(o.results, std::vector<DecodeResult>(3, DecodeResult::kFrame)) << "chunk " << chunk;
    EXPECT_EQ(o.sequences, (std::vector<std::uint32_t>{0, 1, 2}));
    EXPECT_EQ(o.payloads[2], std::vector<std::uint8_t>(14, 'P'));
  }
}

TEST(LinkFrame, EachBadFrameIsReportedAndTheNextGoodOneFound) {
  const std::vector<std::uint8_t> good = Frame(MessageType::kTick, 7, {1, 2, 3, 4});
  std::vector<std::uint8_t> bad_crc = good;
  bad_crc[kHeaderBytes + 1] ^= 0x01;
  std::vector<std::uint8_t> bad_version = good;
  bad_version[3] = kLinkVersion + 1;
  std::vector<std::uint8_t> bad_length(good.begin(), good.begin() + kHeaderBytes);
  bad_length[8] = static_cast<std::uint8_t>((kMaxPayload + 1) & 0xFF);
  bad_length[9] = static_cast<std::uint8_t>((kMaxPayload + 1) >> 8);
  const std::vector<std::uint8_t> garbage = {'x', 'P', 'y', 'Q', 'P', 'L', 0x02};  // a false magic inside
  struct Case {
    std::vector<std::uint8_t> bad;
    DecodeResult expected;
  };
  for (const Case& c : {Case{bad_crc, DecodeResult::kBadChecksum}, Case{bad_version, DecodeResult::kBadVersion},
                        Case{bad_length, DecodeResult::kBadLength}}) {
    std::vector<std::uint8_t> stream = c.bad;
    stream.insert(stream.end(), good.begin(), good.end());
    for (std::size_t chunk : {std::size_t{1}, kMaxFrameBytes}) {
      const Outcome o = DecodeStream(stream, chunk);
      ASSERT_FALSE(o.results.empty());
      EXPECT_EQ(o.results.front(), c.expected) << Name(o.results.front());
      EXPECT_EQ(o.results.back(), DecodeResult::kFrame) << "chunk " << chunk;
      EXPECT_EQ(o.payloads.back(), (std::vector<std::uint8_t>{1, 2, 3, 4}));
    }
  }
  std::vector<std::uint8_t> stream = garbage;
  stream.insert(stream.end(), good.begin(), good.end());
  const Outcome o = DecodeStream(stream, kMaxFrameBytes);
  ASSERT_FALSE(o.results.empty());
  EXPECT_EQ(o.results.front(), DecodeResult::kBadMagic);
  EXPECT_EQ(o.results.back(), DecodeResult::kFrame);
}

TEST(LinkFrame, LengthAtTheLimitIsAcceptedAboveIsNot) {
  const std::vector<std::uint8_t> at_limit = Frame(MessageType::kTick, 0, std::vector<std::uint8_t>(kMaxPayload, 9));
  ASSERT_FALSE(at_limit.empty());
  EXPECT_EQ(DecodeStream(at_limit, kMaxFrameBytes).results, std::vector<DecodeResult>{DecodeResult::kFrame});
  std::vector<std::uint8_t> above(at_limit.begin(), at_limit.begin() + kHeaderBytes);
  above[8] = static_cast<std::uint8_t>((kMaxPayload + 1) & 0xFF);
  above[9] = static_cast<std::uint8_t>((kMaxPayload + 1) >> 8);
  EXPECT_EQ(DecodeStream(above, kMaxFrameBytes).results, std::vector<DecodeResult>{DecodeResult::kBadLength});
}

TickMessage SampleTick() {
  TickMessage t;
  t.time_ns = 123'456'789'012;
  t.encoder_status = hal::Status::kOk;
  t.encoder = {-987'654'321'000, 5};
  t.tension_status = hal::Status::kOk;
  t.tension = {1234.5f, 6};
  t.slope_status = hal::Status::kDataLoss;
  t.slope = {-0.25f, 7};
  t.drive_fault = true;
  t.torque_limit_nm = 80.0f;
  t.velocity_limit_rad_per_s = 30.0f;
  t.bus_state = hal::CanBusState::kErrorPassive;
  t.received.count = 2;
  t.received.frames[0].id = 0x123;
  t.received.frames[0].size = 8;
  t.received.frames[0].timestamp_ns = 99;
  for (int i = 0; i < 8; ++i)
    t.received.frames[0].data[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(i * 17);
  t.received.frames[1].id = 0x1ABCDEF;
  t.received.frames[1].extended = true;
  t.received.frames[1].size = 0;
  return t;
}

TEST(LinkMessages, TickRoundTripsExactly) {
  const TickMessage t = SampleTick();
  std::uint8_t buf[kMaxPayload];
  const std::size_t n = Encode(t, buf, sizeof buf);
  ASSERT_GT(n, 0u);
  TickMessage back;
  ASSERT_TRUE(Decode(buf, n, back));
  EXPECT_EQ(back.time_ns, t.time_ns);
  EXPECT_EQ(back.encoder.counts, t.encoder.counts);
  EXPECT_EQ(back.tension.tension_n, t.tension.tension_n);
  EXPECT_EQ(back.slope_status, hal::Status::kDataLoss);
  EXPECT_EQ(back.slope.slope_rad, t.slope.slope_rad);
  EXPECT_TRUE(back.drive_fault);
  EXPECT_EQ(back.bus_state, hal::CanBusState::kErrorPassive);
  ASSERT_EQ(back.received.count, 2);
  EXPECT_EQ(back.received.frames[0].id, 0x123u);
  EXPECT_EQ(back.received.frames[0].data[7], 7 * 17);
  EXPECT_EQ(back.received.frames[0].timestamp_ns, 99);
  EXPECT_TRUE(back.received.frames[1].extended);
  // One byte short, one byte more: refused.
  EXPECT_FALSE(Decode(buf, n - 1, back));
  buf[n] = 0;
  EXPECT_FALSE(Decode(buf, n + 1, back));
}

TEST(LinkMessages, OutOfRangeFieldsAreRefused) {
  const TickMessage t = SampleTick();
  std::uint8_t buf[kMaxPayload];
  const std::size_t n = Encode(t, buf, sizeof buf);
  TickMessage back;
  std::uint8_t bad[kMaxPayload];
  std::memcpy(bad, buf, n);
  bad[8] = static_cast<std::uint8_t>(hal::Status::kInternal) + 1;  // the encoder status byte
  EXPECT_FALSE(Decode(bad, n, back));
  std::memcpy(bad, buf, n);
  bad[8] = static_cast<std::uint8_t>(hal::Status::kInternal);
  EXPECT_TRUE(Decode(bad, n, back));
  // A frame count above the per-tick maximum.
  std::memcpy(bad, buf, n);
  const std::size_t count_at = 8 + 1 + 16 + 1 + 12 + 1 + 12 + 1 + 8 + 1;
  ASSERT_EQ(bad[count_at], 2);
  bad[count_at] = kMaxFramesPerTick + 1;
  EXPECT_FALSE(Decode(bad, n, back));
  // A standard id above 11 bits (not a well-formed frame).
  std::memcpy(bad, buf, n);
  bad[count_at + 2] = 0x08;  // id 0x823
  EXPECT_FALSE(Decode(bad, n, back));
}

TEST(LinkMessages, StartAndReplyRoundTrip) {
  StartMessage s;
  s.count = 2;
  s.parameters[0] = {3, 1.5f};
  s.parameters[1] = {99, -2.0f};
  std::uint8_t buf[kMaxPayload];
  std::size_t n = Encode(s, buf, sizeof buf);
  StartMessage sb;
  ASSERT_TRUE(Decode(buf, n, sb));
  EXPECT_EQ(sb.count, 2);
  EXPECT_EQ(sb.parameters[1].key, 99);
  EXPECT_EQ(sb.parameters[1].value, -2.0f);

  TickReplyMessage r;
  r.answers_sequence = 41;
  r.stepped = true;
  r.enabled = true;
  r.brake_engaged = false;
  r.command = -3.25f;
  r.state = 2;
  r.target_length_m = 12.345678f;
  r.step_instructions = 1234;
  r.link.bad_checksum = 3;
  r.sent.count = 1;
  r.sent.frames[0].id = 0x701;
  r.sent.frames[0].size = 1;
  r.sent.frames[0].data[0] = 5;
  n = Encode(r, buf, sizeof buf);
  TickReplyMessage rb;
  ASSERT_TRUE(Decode(buf, n, rb));
  EXPECT_EQ(rb.answers_sequence, 41u);
  EXPECT_FALSE(rb.brake_engaged);
  EXPECT_EQ(rb.command, -3.25f);
  EXPECT_EQ(rb.target_length_m, 12.345678f);
  EXPECT_EQ(rb.link.bad_checksum, 3u);
  EXPECT_EQ(rb.link.Total(), 3u);
  ASSERT_EQ(rb.sent.count, 1);
  EXPECT_EQ(rb.sent.frames[0].data[0], 5);
}

}  // namespace
}  // namespace cdpr::pil_link
