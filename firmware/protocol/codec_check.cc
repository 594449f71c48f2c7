// The codec's code generated for the target (-Wdouble-promotion, no exceptions or RTTI), not only parsed: a
// round trip through Encode, the decoder and Decode. (That each header compiles alone is
// cdpr_add_header_check's, cmake/cdpr_header_check.cmake.)
#include "protocol/decoder.h"
#include "protocol/frames.h"

namespace cdpr::protocol {

// Instantiates the codec so that its code is compiled, not only parsed.
hal::Status CodecCheckRoundTrip(const WinchFeedback& in, WinchFeedback& out) {
  hal::CanFrame frame;
  const hal::Status status = Encode(in, 1, frame);
  std::uint8_t node = 0;
  FrameDecoder decoder;
  AnyMessage any;
  if (decoder.Decode(frame, any) != hal::Status::kOk) return hal::Status::kDataLoss;
  (void)Decode(frame, out, node);
  return status;
}

}  // namespace cdpr::protocol
