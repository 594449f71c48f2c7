#include "pil_link/link_endpoint.h"

namespace cdpr::pil_link {

DecodeResult LinkEndpoint::Receive() {
  for (;;) {
    const std::size_t want = decoder_.wanted();
    std::size_t got = 0;
    if (want > 0) {
      got = transport_.Read(in_, want < sizeof in_ ? want : sizeof in_);
      if (got == 0) return DecodeResult::kNeedMore;
    }
    std::size_t used = 0;
    const DecodeResult r = decoder_.Feed(in_, got, used);
    // The transport was asked for at most wanted() bytes: the decoder takes them all.
    if (r == DecodeResult::kNeedMore) continue;
    if (r == DecodeResult::kFrame) {
      in_sequence_ = decoder_.frame().sequence == expected_sequence_;
      if (in_sequence_) ++expected_sequence_;
    }
    return r;
  }
}

bool LinkEndpoint::Send(MessageType type, const std::uint8_t* payload, std::size_t size) {
  const std::size_t n = EncodeFrame(type, send_sequence_, payload, size, out_, sizeof out_);
  if (n == 0) return false;
  ++send_sequence_;
  return transport_.Write(out_, n);
}

}  // namespace cdpr::pil_link
