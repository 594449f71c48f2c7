// Lockstep delivery on a real (asynchronous) bus: the node's endpoint is drained into a local queue until
// every frame the simulation knows was sent to this node has arrived (SyncTo), and each tick's batch is put
// in a fixed order (by id; frames of one id come from one sender, whose order the bus keeps). So a node sees
// exactly the same frames in the same order on every run, over UDP multicast as in-process.
// Frames the node never needs (`wanted` false: e.g. a winch's view of the other winches' feedback) are
// dropped uncounted, so their arrival time cannot matter. Acceptance filters are applied here.
#pragma once

#include <algorithm>
#include <cstdint>
#include <deque>
#include <vector>

#include "hal/can.h"

namespace cdpr::sim {

class LockstepCan final : public hal::Can {
 public:
  using Wanted = bool (*)(std::uint32_t id);
  LockstepCan(hal::Can& inner, Wanted wanted) : inner_(inner), wanted_(wanted) {}

  // Drains the endpoint until `expected_total` wanted frames have arrived since the start (or, with
  // timeout_ns 0, whatever is there). false on timeout.
  bool SyncTo(std::uint64_t expected_total, std::int64_t timeout_ns) {
    // Every wanted frame sent so far has been counted in: nothing new can be there for this node, and what
    // else waits in the endpoint (frames it does not want) can wait for the next drain. Most ticks (3 of
    // 4 at 1 kHz control, 250 Hz exchange) then cost no system call.
    if (timeout_ns != 0 && received_total_ >= expected_total) return true;
    std::vector<hal::CanFrame> batch;
    bool ok = true;
    for (;;) {
      hal::CanFrame f;
      while (inner_.Receive(f) == hal::Status::kOk) {
        if (wanted_ != nullptr && !wanted_(f.id)) continue;
        ++received_total_;
        batch.push_back(f);
      }
      if (received_total_ >= expected_total || timeout_ns == 0) break;
      if (inner_.Poll(timeout_ns) != hal::Status::kOk) {
        ok = false;
        break;
      }
    }
    std::stable_sort(batch.begin(), batch.end(),
                     [](const hal::CanFrame& a, const hal::CanFrame& b) { return a.id < b.id; });
    for (const hal::CanFrame& f : batch) {
      if (hal::FilterAccepts(filters_.data(), filters_.size(), f)) queue_.push_back(f);
    }
    return ok;
  }
  std::uint64_t received_total() const { return received_total_; }

 private:
  hal::Status DoSend(const hal::CanFrame& frame) override { return inner_.Send(frame); }
  hal::Status DoReceive(hal::CanFrame& frame) override {
    if (queue_.empty()) return hal::Status::kUnavailable;
    frame = queue_.front();
    queue_.pop_front();
    return hal::Status::kOk;
  }
  hal::Status DoPoll(std::int64_t) override {
    return queue_.empty() ? hal::Status::kDeadlineExceeded : hal::Status::kOk;
  }
  hal::Status DoSetFilters(const hal::CanFilter* filters, std::size_t count) override {
    filters_.assign(filters, filters + count);
    return hal::Status::kOk;
  }
  hal::CanBusStatus DoGetBusStatus() const override { return inner_.GetBusStatus(); }
  bool DoSupportsFd() const override { return inner_.SupportsFd(); }

  hal::Can& inner_;
  Wanted wanted_;
  std::deque<hal::CanFrame> queue_;
  std::vector<hal::CanFilter> filters_;
  std::uint64_t received_total_ = 0;
};

// Frames a winch needs: everything the coordinator sends (state commands, Sync, setpoints, parameter
// requests, its heartbeat).
bool IsCoordinatorFrame(std::uint32_t id);
// Frames the coordinator needs: everything a winch sends.
inline bool IsWinchFrame(std::uint32_t id) { return !IsCoordinatorFrame(id); }

}  // namespace cdpr::sim
