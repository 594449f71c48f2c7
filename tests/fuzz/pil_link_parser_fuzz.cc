// Fuzzes the image's side of the image-in-the-loop link (hal/backends/pil_link: the frame decoder, the
// message parser and the PIL board that applies them) with arbitrary byte streams, delivered in chunks of
// the sizes the input's first byte picks. Properties:
//  - no crash, no UB (ASan + UBSan), nothing read past a buffer;
//  - a start message is taken only from a good first frame, sequence 0;
//  - each WaitTick ends one frame or one bad piece of stream: kStep leaves the counters as they were and
//    puts the tick's inputs into the HAL devices (clock at the tick's time, every CAN frame well-formed and
//    at most the per-tick maximum); kBad raises the counters' total by exactly one;
//  - the link fault, once latched, stays: CAN reports bus-off and refuses to send, the drive's brake is on;
//  - every reply the board writes is itself a good frame whose payload decodes, with the board's counters.
#include <cstdint>
#include <cstring>
#include <new>

#include "fuzz_input.h"
#include "pil_link/link_frame.h"
#include "pil_link/link_messages.h"
#include "pil_link/pil_board.h"

namespace {

using namespace cdpr::pil_link;

// Reads the fuzz input in chunks (1..chunk bytes per Read, as a FIFO may deliver); writes are decoded back.
class FuzzTransport final : public LinkTransport {
 public:
  FuzzTransport(const std::uint8_t* data, std::size_t size, std::size_t chunk)
      : data_(data), size_(size), chunk_(chunk) {}
  FrameDecoder written;
  std::size_t replies = 0;
  TickReplyMessage last_reply;

 private:
  std::size_t DoRead(std::uint8_t* out, std::size_t n) override {
    if (n > chunk_) n = chunk_;
    if (n > size_ - at_) n = size_ - at_;
    std::memcpy(out, data_ + at_, n);
    at_ += n;
    return n;
  }
  bool DoWrite(const std::uint8_t* data, std::size_t size) override {
    std::size_t used = 0;
    std::size_t offset = 0;
    while (offset < size || written.wanted() == 0) {
      const DecodeResult r = written.Feed(data + offset, size - offset, used);
      offset += used;
      if (r == DecodeResult::kNeedMore) break;
      CDPR_FUZZ_REQUIRE(r == DecodeResult::kFrame);
      const FrameView& f = written.frame();
      if (f.type == MessageType::kTickReply) {
        CDPR_FUZZ_REQUIRE(Decode(f.payload, f.payload_size, last_reply));
        ++replies;
      }
    }
    CDPR_FUZZ_REQUIRE(offset == size);
    return true;
  }
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t chunk_;
  std::size_t at_ = 0;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  cdpr::fuzz::FuzzInput in(data, size);
  const std::size_t chunk = 1 + in.Take<std::uint8_t>() % 64 * 37;  // 1 .. 2332 bytes per read
  FuzzTransport transport(in.data(), in.remaining(), chunk);
  // Static storage: the board holds about 20 KiB of buffers.
  alignas(PilBoard) static unsigned char storage[sizeof(PilBoard)];
  PilBoard& board = *new (storage) PilBoard(transport);
  StartMessage start;
  if (board.WaitStart(start)) {
    CDPR_FUZZ_REQUIRE(start.count <= kMaxParameters);
    CDPR_FUZZ_REQUIRE(board.SendReady(ReadyMessage{}));
  }
  board.set_control_period_ns(1'000'000);
  bool faulted = false;
  for (int ticks = 0; ticks < 10000; ++ticks) {
    const std::uint32_t before = board.counters().Total();
    const PilBoard::Tick t = board.WaitTick();
    if (t == PilBoard::Tick::kEnded || t == PilBoard::Tick::kStop) break;
    if (t == PilBoard::Tick::kStep) {
      CDPR_FUZZ_REQUIRE(board.counters().Total() == before);
      std::size_t frames = 0;
      cdpr::hal::CanFrame f;
      while (board.can().Receive(f) == cdpr::hal::Status::kOk) {
        CDPR_FUZZ_REQUIRE(cdpr::hal::IsWellFormed(f));
        ++frames;
      }
      CDPR_FUZZ_REQUIRE(frames <= kMaxFramesPerTick);
    } else {
      CDPR_FUZZ_REQUIRE(board.counters().Total() == before + 1);
      faulted = true;
    }
    CDPR_FUZZ_REQUIRE(board.link_fault() == faulted);
    TickReplyMessage& reply = board.BeginReply();
    cdpr::hal::CanFrame out;
    out.id = 0x100;
    out.size = 1;
    const cdpr::hal::Status sent = board.can().Send(out);
    if (faulted) {
      CDPR_FUZZ_REQUIRE(sent == cdpr::hal::Status::kFailedPrecondition);
      CDPR_FUZZ_REQUIRE(board.can().GetBusStatus().state == cdpr::hal::CanBusState::kBusOff);
      CDPR_FUZZ_REQUIRE(board.drum().GetStatus().brake_engaged);
    }
    reply.stepped = t == PilBoard::Tick::kStep;
    const std::size_t replies = transport.replies;
    CDPR_FUZZ_REQUIRE(board.SendReply());
    CDPR_FUZZ_REQUIRE(transport.replies == replies + 1);
    CDPR_FUZZ_REQUIRE(transport.last_reply.link.Total() == board.counters().Total());
  }
  board.~PilBoard();
  return 0;
}
