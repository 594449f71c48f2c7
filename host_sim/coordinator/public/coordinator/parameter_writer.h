// The coordinator's parameter writes to its winches (docs/protocol.md's ParameterRequest / ParameterResponse):
// one outstanding write per winch, sent at once, sent again while unanswered (a frame lost on the bus), and its
// answer kept: the status and the value now in force. Used to hand the winches what the coordinator learned
// during a run (the calibrated EA0, which the firmware takes while operational without a step in the length).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include "hal/can.h"
#include "protocol/frames.h"

namespace cdpr::coordinator {

struct ParameterWrite {
  protocol::ParameterKey key = protocol::ParameterKey::kNone;
  float value = 0.0f;
  std::uint8_t sequence = 0;  // of the request (mod 16)
  bool pending = false;       // asked, not answered yet
  int sends = 0;
  std::int64_t sent_ns = -1;
  bool answered = false;
  bool gave_up = false;  // unanswered after kMaxSends
  protocol::ParameterStatus status = protocol::ParameterStatus::kOk;
  float value_in_force = NAN;  // the response's value
};

template <std::size_t kNodes>
class ParameterWriter {
 public:
  static constexpr int kMaxSends = 3;
  static constexpr std::int64_t kResendAfterNs = 50'000'000;  // 12 exchange periods: the winch answers in one

  // A write of `value` to `key` on `node` (1..kNodes), replacing one still pending there.
  void Request(int node, protocol::ParameterKey key, float value) {
    ParameterWrite& w = writes_[static_cast<std::size_t>(node - 1)];
    const std::uint8_t sequence = static_cast<std::uint8_t>((w.sequence + 1) & 0x0F);
    w = ParameterWrite{};
    w.key = key;
    w.value = value;
    w.sequence = sequence;
    w.pending = true;
  }

  // Sends every write that is due at `now_ns` through `can`.
  void Send(std::int64_t now_ns, hal::Can& can) {
    for (std::size_t i = 0; i < kNodes; ++i) {
      ParameterWrite& w = writes_[i];
      if (!w.pending || (w.sends > 0 && now_ns - w.sent_ns < kResendAfterNs)) continue;
      if (w.sends >= kMaxSends) {
        w.pending = false;
        w.gave_up = true;
        continue;
      }
      protocol::ParameterRequest request;
      request.command = protocol::ParameterCommand::kWrite;
      request.sequence = w.sequence;
      request.key = w.key;
      request.value = w.value;
      hal::CanFrame frame;
      if (protocol::Encode(request, static_cast<std::uint8_t>(i + 1), frame) != hal::Status::kOk) continue;
      (void)can.Send(frame);  // a refused send is retried like a lost frame
      ++w.sends;
      w.sent_ns = now_ns;
    }
  }

  // A response from `node`: it answers the pending write when its sequence, command and key are the write's.
  void OnResponse(int node, const protocol::ParameterResponse& r) {
    if (node < 1 || node > static_cast<int>(kNodes)) return;
    ParameterWrite& w = writes_[static_cast<std::size_t>(node - 1)];
    if (!w.pending || r.sequence != w.sequence || r.command != protocol::ParameterCommand::kWrite || r.key != w.key) {
      return;
    }
    w.pending = false;
    w.answered = true;
    w.status = r.status;
    w.value_in_force = r.value;
  }

  const ParameterWrite& write(int node) const { return writes_[static_cast<std::size_t>(node - 1)]; }

 private:
  std::array<ParameterWrite, kNodes> writes_{};
};

}  // namespace cdpr::coordinator
