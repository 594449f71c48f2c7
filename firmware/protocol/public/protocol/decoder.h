// A receiver's front end: decodes any frame of the protocol and counts what it had to reject.
#pragma once

#include <cstdint>

#include "hal/can_frame.h"
#include "hal/status.h"
#include "protocol/frames.h"

namespace cdpr::protocol {

struct DecodeCounters {
  std::uint32_t decoded = 0;
  std::uint32_t unknown_id = 0;  // ids the protocol does not define (kNotFound)
  std::uint32_t bad_format = 0;  // known id, wrong size, extended id, FD or remote frame (kDataLoss)
};

class FrameDecoder {
 public:
  hal::Status Decode(const hal::CanFrame& frame, AnyMessage& message) {
    const hal::Status status = DecodeAny(frame, message);
    if (status == hal::Status::kOk) {
      ++counters_.decoded;
    } else if (status == hal::Status::kNotFound) {
      ++counters_.unknown_id;
    } else {
      ++counters_.bad_format;
    }
    return status;
  }
  const DecodeCounters& counters() const { return counters_; }

 private:
  DecodeCounters counters_;
};

}  // namespace cdpr::protocol
