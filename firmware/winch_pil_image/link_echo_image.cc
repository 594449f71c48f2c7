// The link's own cost, without a controller: answers the start message and then every tick with an empty
// reply. host_sim/pil/link_bench.cc times round trips through it (docs/image_in_the_loop.md).
#include "board/exit.h"
#include "pil_link/pil_board.h"
#include "pil_link/semihosting_transport.h"

namespace {

cdpr::pil_link::SemihostingTransport g_transport;
cdpr::pil_link::PilBoard g_board(g_transport);
cdpr::pil_link::StartMessage g_start;

}  // namespace

int main() {
  if (!g_transport.Open()) return 3;
  if (!g_board.WaitStart(g_start) || !g_board.SendReady(cdpr::pil_link::ReadyMessage{})) return 4;
  for (;;) {
    const cdpr::pil_link::PilBoard::Tick tick = g_board.WaitTick();
    if (tick == cdpr::pil_link::PilBoard::Tick::kStop) return 0;
    if (tick == cdpr::pil_link::PilBoard::Tick::kEnded) return 5;
    g_board.BeginReply().stepped = tick == cdpr::pil_link::PilBoard::Tick::kStep;
    if (!g_board.SendReply()) return 5;
  }
}
