// The image's end of the link: two host FIFOs opened through semihosting (SYS_OPEN, SYS_READ, SYS_WRITE;
// QEMU -semihosting-config enable=on,target=native). QEMU resolves the names relative to its working
// directory, which the simulator makes a private folder per winch. Measured as the fastest way into and
// out of QEMU mps2-an386 (docs/image_in_the_loop.md); a read blocks the whole machine, virtual time
// included, so the image cannot tell how long the simulator took.
#pragma once

#include <cstddef>
#include <cstdint>

#include "pil_link/link_endpoint.h"

namespace cdpr::pil_link {

class SemihostingTransport final : public LinkTransport {
 public:
  // false when either FIFO does not open (the image was started without the simulator).
  [[nodiscard]] bool Open();

 private:
  std::size_t DoRead(std::uint8_t* data, std::size_t size) override;
  bool DoWrite(const std::uint8_t* data, std::size_t size) override;

  int in_ = -1;
  int out_ = -1;
};

}  // namespace cdpr::pil_link
