// Sequence counters of the safety-relevant frames (Sync, setpoints, feedback, state commands, heartbeats,
// fault reports): a receiver tells loss from duplication by the counter's step. CAN and the UDP transport do
// not reorder frames, so a step of more than one is a loss, never a late frame.
#pragma once

#include <cstdint>

namespace cdpr::protocol {

template <unsigned Bits>
constexpr std::uint8_t NextSequence(std::uint8_t sequence) {
  static_assert(Bits >= 1 && Bits <= 8, "sequence counters are 1..8 bits");
  return static_cast<std::uint8_t>((sequence + 1u) & ((1u << Bits) - 1u));
}

enum class [[nodiscard]] SequenceResult : std::uint8_t{
    kFirst = 0,  // first frame since Reset: nothing to compare with
    kInOrder,    // exactly one step
    kDuplicate,  // same counter as the previous frame: drop it
    kGap,        // frames were lost (how many: `lost`)
};

template <unsigned Bits>
class SequenceTracker {
  static_assert(Bits >= 1 && Bits <= 8, "sequence counters are 1..8 bits");

 public:
  static constexpr std::uint32_t kModulus = 1u << Bits;

  // `lost` (optional) gets the number of frames missing before this one. A loss of a multiple of
  // kModulus frames looks like an in-order step: receivers bound that with a timeout.
  SequenceResult Observe(std::uint8_t sequence, std::uint32_t* lost = nullptr) {
    const std::uint32_t s = sequence & (kModulus - 1u);
    std::uint32_t missing = 0;
    SequenceResult result = SequenceResult::kFirst;
    if (has_last_) {
      const std::uint32_t step = (s + kModulus - last_) & (kModulus - 1u);
      if (step == 0) {
        result = SequenceResult::kDuplicate;
        ++duplicate_count_;
      } else if (step == 1) {
        result = SequenceResult::kInOrder;
      } else {
        result = SequenceResult::kGap;
        missing = step - 1u;
        lost_count_ += missing;
      }
    }
    has_last_ = true;
    last_ = s;
    if (lost != nullptr) *lost = missing;
    return result;
  }

  void Reset() { has_last_ = false; }
  std::uint32_t lost_count() const { return lost_count_; }
  std::uint32_t duplicate_count() const { return duplicate_count_; }

 private:
  bool has_last_ = false;
  std::uint32_t last_ = 0;
  std::uint32_t lost_count_ = 0;
  std::uint32_t duplicate_count_ = 0;
};

}  // namespace cdpr::protocol
