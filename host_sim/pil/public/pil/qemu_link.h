// One winch image under QEMU mps2-an386 and the simulator's end of its link (docs/image_in_the_loop.md):
// a private folder with the two FIFOs the image opens through semihosting, the QEMU process (no network
// device, semihosting console into a file there), the start handshake and one exchange per tick. Every
// wait has a timeout, QEMU dies with the simulator (PR_SET_PDEATHSIG), and each failure is an error text
// that says what went wrong (QEMU missing, not an ARM image, no handshake, a timeout, a bad reply).
#pragma once

#include <sys/types.h>

#include <cstdint>
#include <memory>
#include <string>

#include "pil_link/link_endpoint.h"
#include "pil_link/link_messages.h"

namespace cdpr::pil {

struct QemuOptions {
  std::string image;                               // the winch_pil_image.elf
  std::string qemu = "qemu-system-arm";            // or a path
  std::int64_t start_timeout_ns = 20'000'000'000;  // QEMU start + the image's ready message
  std::int64_t tick_timeout_ns = 5'000'000'000;    // one tick's reply
  bool icount = true;  // -icount shift=0,align=off,sleep=off: instruction counts per cycle in the replies
};

// Checks that `path` is a readable 32-bit little-endian ARM ELF executable; false with the reason.
bool CheckArmImage(const std::string& path, std::string* error);

class QemuLink {
 public:
  QemuLink();
  ~QemuLink();
  QemuLink(const QemuLink&) = delete;
  QemuLink& operator=(const QemuLink&) = delete;

  // Starts QEMU on the image, sends the start message and waits for the image's ready answer.
  bool Start(const QemuOptions& options, const pil_link::StartMessage& start, pil_link::ReadyMessage* ready,
             std::string* error);
  // Sends one tick (two halves, so that the caller can send every winch's tick before waiting for any).
  bool SendTick(const pil_link::TickMessage& tick, std::string* error);
  bool ReceiveReply(pil_link::TickReplyMessage* reply, std::string* error);
  // Raw bytes onto the link (the tests' corrupted frames).
  bool SendRaw(const std::uint8_t* data, std::size_t size, std::string* error);
  std::uint32_t next_send_sequence() const;

  // Asks the image to stop and waits for QEMU (then kills it if it does not exit).
  void Stop();
  // SIGKILL, as the --kill-winch fault.
  void Kill();
  bool running() const { return pid_ > 0; }
  // The image's console and QEMU's stderr so far (for error messages).
  std::string Diagnostics() const;

 private:
  class FdTransport;
  bool Fail(const std::string& what, std::string* error);
  void Cleanup();

  std::string dir_;
  pid_t pid_ = -1;
  int to_image_ = -1;
  int from_image_ = -1;
  std::unique_ptr<FdTransport> transport_;
  std::unique_ptr<pil_link::LinkEndpoint> endpoint_;
  std::int64_t tick_timeout_ns_ = 0;
};

}  // namespace cdpr::pil
