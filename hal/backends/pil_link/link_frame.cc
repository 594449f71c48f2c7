#include "pil_link/link_frame.h"

#include <array>
#include <cstring>

namespace cdpr::pil_link {
namespace {

constexpr std::array<std::uint32_t, 256> MakeCrcTable() {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) != 0 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    table[i] = c;
  }
  return table;
}
constexpr std::array<std::uint32_t, 256> kCrcTable = MakeCrcTable();

std::uint16_t LoadU16(const std::uint8_t* p) { return static_cast<std::uint16_t>(p[0] | (p[1] << 8)); }
std::uint32_t LoadU32(const std::uint8_t* p) {
  return std::uint32_t{p[0]} | (std::uint32_t{p[1]} << 8) | (std::uint32_t{p[2]} << 16) | (std::uint32_t{p[3]} << 24);
}
void StoreU32(std::uint32_t v, std::uint8_t* p) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}

}  // namespace

std::uint32_t Crc32(const std::uint8_t* data, std::size_t size) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < size; ++i) c = kCrcTable[(c ^ data[i]) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

std::size_t EncodeFrame(MessageType type, std::uint32_t sequence, const std::uint8_t* payload, std::size_t payload_size,
                        std::uint8_t* out, std::size_t capacity) {
  const std::size_t total = kHeaderBytes + payload_size + kCrcBytes;
  if (payload_size > kMaxPayload || total > capacity || (payload_size > 0 && payload == nullptr)) return 0;
  out[0] = kMagic0;
  out[1] = kMagic1;
  out[2] = static_cast<std::uint8_t>(type);
  out[3] = kLinkVersion;
  StoreU32(sequence, out + 4);
  out[8] = static_cast<std::uint8_t>(payload_size);
  out[9] = static_cast<std::uint8_t>(payload_size >> 8);
  if (payload_size > 0) std::memcpy(out + kHeaderBytes, payload, payload_size);
  StoreU32(Crc32(out, kHeaderBytes + payload_size), out + kHeaderBytes + payload_size);
  return total;
}

const char* Name(DecodeResult result) {
  switch (result) {
    case DecodeResult::kNeedMore: return "need_more";
    case DecodeResult::kFrame: return "frame";
    case DecodeResult::kBadMagic: return "bad_magic";
    case DecodeResult::kBadVersion: return "bad_version";
    case DecodeResult::kBadLength: return "bad_length";
    case DecodeResult::kBadChecksum: return "bad_checksum";
  }
  return "unknown";
}

std::size_t FrameDecoder::wanted() const {
  if (hunting_) return 1;
  return have_ >= need_ ? 0 : need_ - have_;
}

void FrameDecoder::Resync() {
  // Keep what follows the first byte from the first possible magic on: a frame may start inside a bad one.
  std::size_t p = 1;
  while (p < have_ && !(buffer_[p] == kMagic0 && (p + 1 == have_ || buffer_[p + 1] == kMagic1))) ++p;
  if (p < have_) std::memmove(buffer_, buffer_ + p, have_ - p);
  have_ = p < have_ ? have_ - p : 0;
  need_ = kHeaderBytes;
  hunting_ = have_ < 2;
}

DecodeResult FrameDecoder::EndHeader() {
  if (buffer_[0] != kMagic0 || buffer_[1] != kMagic1) {
    Resync();
    return DecodeResult::kBadMagic;
  }
  if (buffer_[3] != kLinkVersion) {
    Resync();
    return DecodeResult::kBadVersion;
  }
  const std::size_t length = LoadU16(buffer_ + 8);
  if (length > kMaxPayload) {
    Resync();
    return DecodeResult::kBadLength;
  }
  need_ = kHeaderBytes + length + kCrcBytes;
  return DecodeResult::kNeedMore;
}

DecodeResult FrameDecoder::EndFrame() {
  const std::size_t body = need_ - kCrcBytes;
  if (Crc32(buffer_, body) != LoadU32(buffer_ + body)) {
    Resync();
    return DecodeResult::kBadChecksum;
  }
  frame_.type = static_cast<MessageType>(buffer_[2]);
  frame_.sequence = LoadU32(buffer_ + 4);
  frame_.payload_size = body - kHeaderBytes;
  if (have_ == need_) {
    frame_.payload = buffer_ + kHeaderBytes;  // the next Feed overwrites it, as documented
    have_ = 0;
  } else {
    // Bytes of the next frame came with this one (after a resync): keep the payload aside, move them up.
    std::memcpy(spare_, buffer_ + kHeaderBytes, frame_.payload_size);
    frame_.payload = spare_;
    std::memmove(buffer_, buffer_ + need_, have_ - need_);
    have_ -= need_;
  }
  need_ = kHeaderBytes;
  hunting_ = false;
  if (have_ > 0 && buffer_[0] != kMagic0) {
    // What follows cannot start a frame: hunt from the byte after it.
    Resync();
  }
  return DecodeResult::kFrame;
}

DecodeResult FrameDecoder::Feed(const std::uint8_t* data, std::size_t size, std::size_t& used) {
  used = 0;
  for (;;) {
    if (!hunting_ && have_ >= need_) {
      const DecodeResult r = need_ == kHeaderBytes ? EndHeader() : EndFrame();
      if (r != DecodeResult::kNeedMore) return r;
      continue;
    }
    if (used == size) return DecodeResult::kNeedMore;
    if (hunting_) {
      const std::uint8_t b = data[used++];
      if (have_ == 0) {
        if (b == kMagic0) buffer_[have_++] = b;
      } else if (b == kMagic1) {
        buffer_[have_++] = b;
        hunting_ = false;
        need_ = kHeaderBytes;
      } else if (b != kMagic0) {
        have_ = 0;
      }
      continue;
    }
    std::size_t n = need_ - have_;
    if (n > size - used) n = size - used;
    std::memcpy(buffer_ + have_, data + used, n);
    have_ += n;
    used += n;
  }
}

bool PayloadWriter::Room(std::size_t n) {
  if (!ok_ || capacity_ - size_ < n) {
    ok_ = false;
    return false;
  }
  return true;
}
void PayloadWriter::U8(std::uint8_t v) {
  if (Room(1)) out_[size_++] = v;
}
void PayloadWriter::U16(std::uint16_t v) {
  if (!Room(2)) return;
  out_[size_++] = static_cast<std::uint8_t>(v);
  out_[size_++] = static_cast<std::uint8_t>(v >> 8);
}
void PayloadWriter::U32(std::uint32_t v) {
  if (!Room(4)) return;
  StoreU32(v, out_ + size_);
  size_ += 4;
}
void PayloadWriter::I64(std::int64_t v) {
  const auto u = static_cast<std::uint64_t>(v);
  U32(static_cast<std::uint32_t>(u));
  U32(static_cast<std::uint32_t>(u >> 32));
}
void PayloadWriter::F32(float v) {
  std::uint32_t bits = 0;
  std::memcpy(&bits, &v, sizeof bits);
  U32(bits);
}
void PayloadWriter::Bytes(const std::uint8_t* data, std::size_t size) {
  if (size == 0 || !Room(size)) return;
  std::memcpy(out_ + size_, data, size);
  size_ += size;
}

bool PayloadReader::Take(std::size_t n) {
  if (!ok_ || size_ - at_ < n) {
    ok_ = false;
    return false;
  }
  return true;
}
std::uint8_t PayloadReader::U8() { return Take(1) ? data_[at_++] : 0; }
std::uint16_t PayloadReader::U16() {
  if (!Take(2)) return 0;
  const std::uint16_t v = LoadU16(data_ + at_);
  at_ += 2;
  return v;
}
std::uint32_t PayloadReader::U32() {
  if (!Take(4)) return 0;
  const std::uint32_t v = LoadU32(data_ + at_);
  at_ += 4;
  return v;
}
std::int64_t PayloadReader::I64() {
  const std::uint64_t lo = U32();
  const std::uint64_t hi = U32();
  return static_cast<std::int64_t>(lo | (hi << 32));
}
float PayloadReader::F32() {
  const std::uint32_t bits = U32();
  float v = 0.0f;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}
void PayloadReader::Bytes(std::uint8_t* out, std::size_t size) {
  if (size == 0) return;
  if (!Take(size)) {
    std::memset(out, 0, size);
    return;
  }
  std::memcpy(out, data_ + at_, size);
  at_ += size;
}

}  // namespace cdpr::pil_link
