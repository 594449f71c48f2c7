#include "pil_link/semihosting_transport.h"

#include <cstring>

#include "board/semihosting.h"

namespace cdpr::pil_link {
namespace {

using board::semihosting::Call;
using board::semihosting::Operation;

// ARM semihosting operation numbers (ARM IHI 0046) the board's header does not list.
constexpr auto kOpen = static_cast<Operation>(0x01);
constexpr auto kWrite = static_cast<Operation>(0x05);
constexpr auto kRead = static_cast<Operation>(0x06);
constexpr std::uint32_t kModeReadBinary = 1;   // "rb"
constexpr std::uint32_t kModeWriteBinary = 5;  // "wb"

int OpenFile(const char* name, std::uint32_t mode) {
  const std::uint32_t args[3] = {reinterpret_cast<std::uint32_t>(name), mode,
                                 static_cast<std::uint32_t>(std::strlen(name))};
  return static_cast<int>(Call(kOpen, args));
}

}  // namespace

bool SemihostingTransport::Open() {
  in_ = OpenFile(kToImageFifo, kModeReadBinary);
  out_ = OpenFile(kFromImageFifo, kModeWriteBinary);
  return in_ >= 0 && out_ >= 0;
}

std::size_t SemihostingTransport::DoRead(std::uint8_t* data, std::size_t size) {
  if (in_ < 0 || size == 0) return 0;
  const std::uint32_t args[3] = {static_cast<std::uint32_t>(in_), reinterpret_cast<std::uint32_t>(data),
                                 static_cast<std::uint32_t>(size)};
  const std::uint32_t not_read = Call(kRead, args);  // SYS_READ returns the bytes NOT read
  return not_read >= size ? 0 : size - not_read;
}

bool SemihostingTransport::DoWrite(const std::uint8_t* data, std::size_t size) {
  while (size > 0) {
    const std::uint32_t args[3] = {static_cast<std::uint32_t>(out_), reinterpret_cast<std::uint32_t>(data),
                                   static_cast<std::uint32_t>(size)};
    const std::uint32_t not_written = Call(kWrite, args);
    if (out_ < 0 || not_written >= size) return false;
    data += size - not_written;
    size = not_written;
  }
  return true;
}

}  // namespace cdpr::pil_link
