// The framing of the processor-in-the-loop link between the simulator and one winch image (docs/
// image_in_the_loop.md): a byte stream (two FIFOs through QEMU's semihosting) cut into frames
//
//   offset 0  magic 'P' 'L'            2 bytes
//          2  type                     1 byte  (MessageType)
//          3  version                  1 byte  (kLinkVersion)
//          4  sequence                 u32 LE  (per direction, +1 per frame, from 0)
//          8  payload length           u16 LE  (<= kMaxPayload)
//         10  payload                  length bytes
//  10+length  CRC-32 (IEEE 802.3)      u32 LE  over bytes 0 .. 10+length-1
//
// The decoder takes the stream in the chunks a transport delivers (header, then payload and CRC) and says
// what was wrong with a bad frame: a bad magic or version, a length above kMaxPayload, a bad CRC. After a
// bad frame it hunts byte by byte for the next magic. It keeps no sequence state: the link session does.
// Fixed buffers, no heap: the same code runs in the image, in the simulator and in the fuzz target.
#pragma once

#include <cstddef>
#include <cstdint>

namespace cdpr::pil_link {

inline constexpr std::uint8_t kMagic0 = 'P';
inline constexpr std::uint8_t kMagic1 = 'L';
inline constexpr std::uint8_t kLinkVersion = 1;
inline constexpr std::size_t kHeaderBytes = 10;
inline constexpr std::size_t kCrcBytes = 4;
inline constexpr std::size_t kMaxPayload = 2048;
inline constexpr std::size_t kMaxFrameBytes = kHeaderBytes + kMaxPayload + kCrcBytes;

enum class MessageType : std::uint8_t {
  kStart = 0x01,      // simulator -> image: the configuration (parameter key/value pairs)
  kTick = 0x02,       // simulator -> image: one control tick's time, sensor samples, bus state, CAN frames
  kStop = 0x03,       // simulator -> image: end of the run (the image exits 0)
  kReady = 0x81,      // image -> simulator: answer to kStart
  kTickReply = 0x82,  // image -> simulator: drive command, controller report, CAN frames sent, link counters
};

// CRC-32/ISO-HDLC (reflected polynomial 0xEDB88320, init and xorout 0xFFFFFFFF): "123456789" -> 0xCBF43926.
std::uint32_t Crc32(const std::uint8_t* data, std::size_t size);

// Writes one frame into `out` (capacity `capacity`). Returns the frame's size, 0 when the payload is longer
// than kMaxPayload or the frame does not fit.
std::size_t EncodeFrame(MessageType type, std::uint32_t sequence, const std::uint8_t* payload, std::size_t payload_size,
                        std::uint8_t* out, std::size_t capacity);

enum class [[nodiscard]] DecodeResult : std::uint8_t{
    kNeedMore = 0,  // feed wanted() more bytes
    kFrame,         // frame() is a complete frame with a good CRC
    kBadMagic,      // the bytes at a frame start were not a header (hunting for the next magic)
    kBadVersion,    // a header of another link version
    kBadLength,     // a header whose payload length is above kMaxPayload
    kBadChecksum,   // a complete frame whose CRC does not match
};

const char* Name(DecodeResult result);

struct FrameView {
  MessageType type = MessageType::kStart;
  std::uint32_t sequence = 0;
  const std::uint8_t* payload = nullptr;
  std::size_t payload_size = 0;
};

class FrameDecoder {
 public:
  // How many bytes the decoder can take next: a whole header at a frame start, the payload and CRC after
  // a good header, one byte at a time while hunting; 0 when bytes it already holds make up a piece (after a
  // bad frame): call Feed with no bytes then.
  std::size_t wanted() const;

  // Takes up to `size` bytes (at most wanted() are used; `used` says how many). A result other than
  // kNeedMore ends one frame or one bad piece of the stream: call Feed again with the rest.
  DecodeResult Feed(const std::uint8_t* data, std::size_t size, std::size_t& used);

  // The frame of the last kFrame result; valid until the next Feed.
  const FrameView& frame() const { return frame_; }

 private:
  DecodeResult EndHeader();
  DecodeResult EndFrame();
  // Drops the first byte of what was collected and goes on hunting for a magic in the rest.
  void Resync();

  std::uint8_t buffer_[kMaxFrameBytes] = {};
  std::uint8_t spare_[kMaxPayload] = {};  // a frame's payload when the next frame's bytes came with it
  std::size_t have_ = 0;
  std::size_t need_ = kHeaderBytes;  // total bytes of the piece being collected
  bool hunting_ = false;
  FrameView frame_;
};

// Little-endian payload fields, bounds-checked: a reader past the end sets !ok() and reads zeros.
class PayloadWriter {
 public:
  PayloadWriter(std::uint8_t* out, std::size_t capacity) : out_(out), capacity_(capacity) {}
  void U8(std::uint8_t v);
  void U16(std::uint16_t v);
  void U32(std::uint32_t v);
  void I64(std::int64_t v);
  void F32(float v);
  void Bytes(const std::uint8_t* data, std::size_t size);
  std::size_t size() const { return size_; }
  bool ok() const { return ok_; }

 private:
  bool Room(std::size_t n);
  std::uint8_t* out_;
  std::size_t capacity_;
  std::size_t size_ = 0;
  bool ok_ = true;
};

class PayloadReader {
 public:
  PayloadReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  std::uint8_t U8();
  std::uint16_t U16();
  std::uint32_t U32();
  std::int64_t I64();
  float F32();
  void Bytes(std::uint8_t* out, std::size_t size);
  bool ok() const { return ok_; }
  std::size_t remaining() const { return size_ - at_; }

 private:
  bool Take(std::size_t n);
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t at_ = 0;
  bool ok_ = true;
};

}  // namespace cdpr::pil_link
