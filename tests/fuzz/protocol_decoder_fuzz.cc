// Fuzzes the CAN frame decoder (protocol::FrameDecoder / DecodeAny) with arbitrary frames: any 32-bit id,
// any size byte, any flags, any data. Properties:
//  - no crash, no UB (ASan + UBSan), the decoder never reads past the frame's 64 data bytes;
//  - the status follows from the header alone, as the DBC's layout table (frame_catalog.h) says: an id of
//    no message -> kNotFound; a known id with an extended/FD/remote flag or the wrong size -> kDataLoss;
//    else kOk, with the message kind and node of that id;
//  - the output is untouched unless kOk, and exactly one of the decoder's counters counts each frame;
//  - every decoded scaled signal is finite and inside its DBC range;
//  - re-encoding the decoded message gives the same id and size and the same bits in every signal (the
//    unused bits come back zero); scaled signals above 2^22 raw steps may move by one step (float rounding
//    of raw / scale * scale), never more, and only there may the re-encoding report kOutOfRange.
#include <cmath>
#include <cstdint>
#include <cstring>

#include "fuzz_input.h"
#include "protocol/decoder.h"
#include "protocol/frame_catalog.h"

namespace {

using cdpr::hal::CanFrame;
using cdpr::hal::Status;
using namespace cdpr::protocol;

const catalog::MessageInfo* MessageOfId(std::uint32_t id) {
  for (const catalog::MessageInfo& m : catalog::kMessages) {
    if (id >= m.base_id + m.first_node && id <= m.base_id + m.last_node) return &m;
  }
  return nullptr;
}

std::uint64_t Word(const CanFrame& frame, std::size_t size) {
  std::uint64_t word = 0;
  for (std::size_t i = 0; i < size; ++i) word |= std::uint64_t{frame.data[i]} << (8 * i);
  return word;
}

std::uint64_t Field(std::uint64_t word, unsigned start, unsigned length) {
  return (word >> start) & (length >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << length) - 1);
}

std::int64_t RawSteps(std::uint64_t field, const catalog::SignalInfo& s) {
  if (!s.is_signed) return static_cast<std::int64_t>(field);
  const std::uint64_t sign = std::uint64_t{1} << (s.length - 1);
  return static_cast<std::int64_t>(field ^ sign) - static_cast<std::int64_t>(sign);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  cdpr::fuzz::FuzzInput in(data, size);
  CanFrame frame;
  frame.id = in.Take<std::uint32_t>();
  frame.size = in.Take<std::uint8_t>();
  const std::uint8_t flags = in.Take<std::uint8_t>();
  frame.extended = flags & 1;
  frame.fd = flags & 2;
  frame.remote = flags & 4;
  frame.bitrate_switch = flags & 8;
  frame.error_state_indicator = flags & 16;
  const std::size_t n = in.remaining() < frame.data.size() ? in.remaining() : frame.data.size();
  std::memcpy(frame.data.data(), in.data(), n);

  static FrameDecoder decoder;  // counters accumulate over the run: each frame must add exactly one
  const DecodeCounters before = decoder.counters();
  AnyMessage message;
  std::memset(static_cast<void*>(&message), 0x5A, sizeof message);
  AnyMessage untouched;
  std::memcpy(static_cast<void*>(&untouched), &message, sizeof message);

  const Status status = decoder.Decode(frame, message);

  const catalog::MessageInfo* info = MessageOfId(frame.id);
  const bool bad_header = frame.extended || frame.fd || frame.remote || info == nullptr || frame.size != info->size;
  const Status expected = info == nullptr ? Status::kNotFound : (bad_header ? Status::kDataLoss : Status::kOk);
  CDPR_FUZZ_REQUIRE(status == expected);
  const DecodeCounters& after = decoder.counters();
  CDPR_FUZZ_REQUIRE(after.decoded - before.decoded == (status == Status::kOk ? 1u : 0u));
  CDPR_FUZZ_REQUIRE(after.unknown_id - before.unknown_id == (status == Status::kNotFound ? 1u : 0u));
  CDPR_FUZZ_REQUIRE(after.bad_format - before.bad_format == (status == Status::kDataLoss ? 1u : 0u));
  if (status != Status::kOk) {
    CDPR_FUZZ_REQUIRE(std::memcmp(&message, &untouched, sizeof message) == 0);
    return 0;
  }

  CDPR_FUZZ_REQUIRE(message.kind == info->kind);
  CDPR_FUZZ_REQUIRE(message.node == (info->last_node == 0 ? 0u : frame.id - info->base_id));

  double values[8] = {};
  catalog::GetSignals(message, values);
  for (std::size_t i = 0; i < info->signal_count; ++i) {
    const catalog::SignalInfo& s = info->signals[i];
    if (s.is_float) continue;  // binary32 signals carry any bits, NaN included
    CDPR_FUZZ_REQUIRE(std::isfinite(values[i]));
    // The range check allows the float rounding of raw * scale (relative 2^-23).
    const double slack = 1e-6 * (std::fabs(s.minimum) + std::fabs(s.maximum));
    CDPR_FUZZ_REQUIRE(values[i] >= s.minimum - slack && values[i] <= s.maximum + slack);
  }

  CanFrame again;
  const Status encoded = catalog::EncodeAny(message, again);
  CDPR_FUZZ_REQUIRE(encoded == Status::kOk || encoded == Status::kOutOfRange);
  CDPR_FUZZ_REQUIRE(again.id == frame.id && again.size == frame.size && !again.extended && !again.fd && !again.remote);
  for (std::size_t i = again.size; i < again.data.size(); ++i) CDPR_FUZZ_REQUIRE(again.data[i] == 0);
  const std::uint64_t original = Word(frame, frame.size);
  const std::uint64_t reencoded = Word(again, again.size);
  std::uint64_t used = 0;
  bool float_rounding_possible = false;  // a scaled signal at or above 2^22 raw steps
  for (std::size_t i = 0; i < info->signal_count; ++i) {
    const catalog::SignalInfo& s = info->signals[i];
    used |= Field(~std::uint64_t{0}, 0, s.length) << s.start_bit;
    const std::int64_t raw = RawSteps(Field(original, s.start_bit, s.length), s);
    const std::int64_t raw_again = RawSteps(Field(reencoded, s.start_bit, s.length), s);
    const bool scaled = !s.is_float && s.scale != 1.0;
    const std::int64_t magnitude = raw < 0 ? -raw : raw;
    if (scaled && magnitude >= (std::int64_t{1} << 22)) {
      float_rounding_possible = true;
      CDPR_FUZZ_REQUIRE(raw_again - raw <= 1 && raw - raw_again <= 1);
    } else {
      CDPR_FUZZ_REQUIRE(raw_again == raw);
    }
  }
  CDPR_FUZZ_REQUIRE((reencoded & ~used) == 0);
  // Found by this target: the largest raw values decode to a float that the encoder rounds one step past the
  // range, so it reports kOutOfRange (and clamps back to the same raw value). Allowed only there.
  if (encoded == Status::kOutOfRange) CDPR_FUZZ_REQUIRE(float_rounding_possible);
  return 0;
}
