// Round trips per second through the image-in-the-loop link: `link_bench IMAGE [IMAGES] [ROUNDS] [noicount,sequential]`
// starts IMAGES QEMUs on IMAGE (pil_link_echo_image.elf for the transport alone, winch_pil_image.elf is
// not meant for it), sends each ROUNDS tick messages of the simulator's typical size (a Sync, a setpoint
// and a heartbeat frame) and prints the round trips per second, all images together, and the mean time
// per tick of all images (docs/image_in_the_loop.md).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "pil/qemu_link.h"
#include "protocol/frames.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: link_bench IMAGE [IMAGES] [ROUNDS] [noicount,sequential]\n");
    return 2;
  }
  cdpr::pil::QemuOptions options;
  options.image = argv[1];
  // A whole decimal number, else -1 (refused below).
  const auto integer = [](const char* text) {
    char* end = nullptr;
    const long v = std::strtol(text, &end, 10);
    return end != text && *end == 0 ? v : -1L;
  };
  const long images = argc > 2 ? integer(argv[2]) : 1;
  const long rounds = argc > 3 ? integer(argv[3]) : 20000;
  const std::string mode = argc > 4 ? argv[4] : "";
  options.icount = mode.find("noicount") == std::string::npos;
  const bool sequential = mode.find("sequential") != std::string::npos;  // one image at a time
  if (images < 1 || images > cdpr::protocol::kWinchCount || rounds < 1) {
    std::fprintf(stderr, "link_bench: IMAGES 1..%d (the winch nodes), ROUNDS >= 1\n", cdpr::protocol::kWinchCount);
    return 2;
  }
  std::vector<std::unique_ptr<cdpr::pil::QemuLink>> links;
  std::string error;
  for (long i = 0; i < images; ++i) {
    links.push_back(std::make_unique<cdpr::pil::QemuLink>());
    cdpr::pil_link::ReadyMessage ready;
    if (!links.back()->Start(options, cdpr::pil_link::StartMessage{}, &ready, &error)) {
      std::fprintf(stderr, "link_bench: %s\n", error.c_str());
      return 1;
    }
  }
  cdpr::pil_link::TickMessage tick;
  tick.received.count = 3;
  for (int f = 0; f < 3; ++f) tick.received.frames[f].size = 8;
  cdpr::pil_link::TickReplyMessage reply;
  const auto t0 = std::chrono::steady_clock::now();
  for (long r = 0; r < rounds; ++r) {
    tick.time_ns = r;
    for (std::size_t i = 0; i < links.size(); ++i) {
      if (!links[i]->SendTick(tick, &error)) return std::fprintf(stderr, "link_bench: %s\n", error.c_str()), 1;
      if (sequential && !links[i]->ReceiveReply(&reply, &error)) {
        return std::fprintf(stderr, "link_bench: %s\n", error.c_str()), 1;
      }
    }
    for (std::size_t i = 0; i < links.size() && !sequential; ++i) {
      if (!links[i]->ReceiveReply(&reply, &error)) return std::fprintf(stderr, "link_bench: %s\n", error.c_str()), 1;
    }
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (auto& l : links) l->Stop();
  std::printf("link_bench: %ld image(s), %ld rounds, %s, %s: %.0f round trips/s, %.1f us per tick of all images\n",
              images, rounds, options.icount ? "icount shift=0" : "no icount", sequential ? "sequential" : "parallel",
              static_cast<double>(images * rounds) / s, s / static_cast<double>(rounds) * 1e6);
  return 0;
}
