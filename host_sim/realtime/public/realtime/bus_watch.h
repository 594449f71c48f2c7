// The coordinator's view of its own bus traffic, between its CAN node and the endpoint: frames and nominal bits
// both ways (the log's bus load), and the late frames: a winch's feedback that arrives after the next Sync
// went out (it carries the sequence of an older Sync); and when each of the last 16 Syncs went out, so a
// feedback's sequence tells the instant it was sampled at.
#pragma once

#include <array>
#include <cstdint>

#include "hal/can.h"
#include "protocol/bus_load.h"
#include "protocol/frames.h"

namespace cdpr::realtime {

class BusWatch final : public hal::Can {
 public:
  explicit BusWatch(hal::Can& inner) : inner_(inner) {}

  std::uint64_t frames() const { return frames_; }
  std::uint64_t nominal_bits() const { return bits_; }
  std::uint64_t late_frames() const { return late_; }

  // The time the caller is at (the stamp of the Syncs sent from now on).
  void SetNowNs(std::int64_t now_ns) { now_ns_ = now_ns; }
  // When the Sync whose low 4 bits are `sequence` went out last (-1: none yet).
  std::int64_t SyncSentNs(std::uint8_t sequence) const { return sync_sent_ns_[sequence & 0x0F]; }

 private:
  hal::Status DoSend(const hal::CanFrame& frame) override {
    const hal::Status s = inner_.Send(frame);
    if (s == hal::Status::kOk) {
      Count(frame);
      protocol::Sync sync;
      if (protocol::Decode(frame, sync) == hal::Status::kOk) {
        sync_sequence_ = static_cast<std::uint8_t>(sync.counter & 0x0F);
        sync_sent_ns_[sync_sequence_] = now_ns_;
        synced_ = true;
      }
    }
    return s;
  }
  hal::Status DoReceive(hal::CanFrame& frame) override {
    const hal::Status s = inner_.Receive(frame);
    if (s != hal::Status::kOk) return s;
    Count(frame);
    protocol::WinchFeedback feedback;
    std::uint8_t node = 0;
    if (synced_ && protocol::Decode(frame, feedback, node) == hal::Status::kOk && feedback.sequence != sync_sequence_) {
      ++late_;
    }
    return s;
  }
  hal::Status DoPoll(std::int64_t timeout_ns) override { return inner_.Poll(timeout_ns); }
  hal::Status DoSetFilters(const hal::CanFilter* filters, std::size_t count) override {
    return inner_.SetFilters(filters, count);
  }
  hal::CanBusStatus DoGetBusStatus() const override { return inner_.GetBusStatus(); }
  bool DoSupportsFd() const override { return inner_.SupportsFd(); }

  void Count(const hal::CanFrame& frame) {
    ++frames_;
    bits_ += protocol::WorstCaseBits(frame).nominal_bits;
  }

  hal::Can& inner_;
  std::uint64_t frames_ = 0, bits_ = 0, late_ = 0;
  std::int64_t now_ns_ = 0;
  std::array<std::int64_t, 16> sync_sent_ns_{-1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1};
  std::uint8_t sync_sequence_ = 0;
  bool synced_ = false;
};

}  // namespace cdpr::realtime
