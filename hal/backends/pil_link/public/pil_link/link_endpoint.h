// One end of the processor-in-the-loop link on a byte transport: frames out with this end's sequence
// numbers, frames in through the decoder with the peer's sequence checked. The image and the simulator
// each have one per link.
#pragma once

#include <cstddef>
#include <cstdint>

#include "pil_link/link_frame.h"

namespace cdpr::pil_link {

// The FIFOs' names in the image's working directory (the image's transport opens them, the simulator makes them).
inline constexpr const char* kToImageFifo = "to_image";
inline constexpr const char* kFromImageFifo = "from_image";

// A blocking byte stream (the image: semihosting on two host FIFOs; the simulator: the FIFOs' other ends).
class LinkTransport {
 public:
  // Reads 1..size bytes (blocks until at least one). 0: the stream ended or failed.
  std::size_t Read(std::uint8_t* data, std::size_t size) { return DoRead(data, size); }
  // Writes all bytes. false: the stream failed.
  bool Write(const std::uint8_t* data, std::size_t size) { return DoWrite(data, size); }

 protected:
  ~LinkTransport() = default;

 private:
  virtual std::size_t DoRead(std::uint8_t* data, std::size_t size) = 0;
  virtual bool DoWrite(const std::uint8_t* data, std::size_t size) = 0;
};

class LinkEndpoint {
 public:
  explicit LinkEndpoint(LinkTransport& transport) : transport_(transport) {}

  // Blocks until a frame or a bad piece of the stream. kFrame: frame() holds it and in_sequence() says
  // whether its sequence number was the one expected (the first frame 0, then +1; a frame out of sequence
  // does not move the expectation). kNeedMore: the transport ended.
  DecodeResult Receive();
  const FrameView& frame() const { return decoder_.frame(); }
  bool in_sequence() const { return in_sequence_; }

  // Frames the payload with the next sequence number and writes it. false: too long, or the transport failed.
  [[nodiscard]] bool Send(MessageType type, const std::uint8_t* payload, std::size_t size);
  std::uint32_t next_send_sequence() const { return send_sequence_; }

 private:
  LinkTransport& transport_;
  FrameDecoder decoder_;
  std::uint8_t in_[kMaxFrameBytes] = {};
  std::uint8_t out_[kMaxFrameBytes] = {};
  std::uint32_t send_sequence_ = 0;
  std::uint32_t expected_sequence_ = 0;
  bool in_sequence_ = false;
};

}  // namespace cdpr::pil_link
