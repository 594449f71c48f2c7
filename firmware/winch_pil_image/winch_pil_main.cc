// The winch image in the loop (docs/image_in_the_loop.md): the firmware's WinchController on the PIL board
// (hal/backends/pil_link), cross-compiled for the Cortex-M4F and run by cdpr_sim --winch-image under QEMU
// mps2-an386, one QEMU per winch. The simulator gives the configuration (node id included) in its start
// message, so the eight winches run one binary; then each tick message is one control cycle.
// Exit status: 0 after the simulator's stop message; 3 the link FIFOs did not open (not started by the
// simulator); 4 no good start message; 5 the link ended or failed mid-run. A bad link frame holds the
// winch (pil_board.h) and is reported in the reply; the simulator then ends the run.
#include <cstdint>
#include <new>

#include "board/console.h"
#include "board/exit.h"
#include "board/systick.h"
#include "hal/sim/parameter_storage.h"
#include "hal/sim/watchdog.h"
#include "pil_link/pil_board.h"
#include "pil_link/semihosting_transport.h"
#include "winch/config.h"
#include "winch/winch_controller.h"

namespace cdpr::winch_pil {
namespace {

using board::systick::Elapsed;

// Static: the board's link buffers and message copies are about 20 KiB, the stack 16 KiB.
pil_link::SemihostingTransport g_transport;
pil_link::PilBoard g_board(g_transport);
pil_link::StartMessage g_start;
hal::sim::RamParameterStorage<64> g_storage;
hal::sim::ClockWatchdog g_watchdog(g_board.clock());
// The controller is built once the start message has brought its configuration (placement new into
// static storage: no heap, and not on the stack, where -Wstack-usage=512 keeps every frame small).
alignas(winch::WinchController) unsigned char g_controller_storage[sizeof(winch::WinchController)];

[[noreturn]] void Stop(int status, const char* why) {
  board::PutString("winch_pil: ");
  board::PutString(why);
  board::PutString("\n");
  board::Exit(status);
}

// Every parameter the simulator sent, straight into the defaults; the controller validates the whole at boot
// (an invalid set ends in kParameterInvalid, reported on the bus as on a real winch).
winch::WinchConfig ConfigOf(const pil_link::StartMessage& start, pil_link::ReadyMessage& ready) {
  winch::WinchConfig config;
  for (std::size_t i = 0; i < start.count; ++i) {
    const winch::ParameterSpec* spec = winch::FindParameter(static_cast<winch::ParameterKey>(start.parameters[i].key));
    // An unknown key, or a value a typed field cannot hold (counted alike: the pool refuses the image).
    if (spec == nullptr || winch::WriteField(config, *spec, start.parameters[i].value) != winch::ParameterStatus::kOk) {
      ++ready.unknown;
      continue;
    }
    ++ready.applied;
  }
  ready.node_id = config.node_id;
  return config;
}

void Report(const winch::WinchController& c, pil_link::TickReplyMessage& reply) {
  const winch::CycleRecord& r = c.last_cycle();
  reply.state = static_cast<std::uint8_t>(c.state());
  reply.fault = static_cast<std::uint8_t>(c.fault());
  reply.target_length_m = r.target_length_m;
  reply.reference_length_m = r.reference_length_m;
  reply.drum_velocity_rad_per_s = r.drum_velocity_rad_per_s;
  reply.nu = r.nu;
  reply.eta = r.eta;
  reply.deadline_misses = c.counters().deadline_misses;
}

int Run() {
  board::systick::Start();
  if (!g_transport.Open()) Stop(3, "the link FIFOs to_image/from_image did not open");
  if (!g_board.WaitStart(g_start)) Stop(4, "no good start message on the link");
  pil_link::ReadyMessage ready;
  const winch::WinchHal hal{g_board.clock(),   g_board.can(),   g_board.drum(), g_board.encoder(),
                            g_board.tension(), g_board.slope(), g_storage,      &g_watchdog};
  winch::WinchController& controller =
      *new (g_controller_storage) winch::WinchController(hal, ConfigOf(g_start, ready));
  g_board.set_control_period_ns(controller.control_period_ns());
  if (!g_board.SendReady(ready)) Stop(5, "the link failed sending the ready message");
  for (;;) {
    const pil_link::PilBoard::Tick tick = g_board.WaitTick();
    if (tick == pil_link::PilBoard::Tick::kStop) return 0;
    if (tick == pil_link::PilBoard::Tick::kEnded) Stop(5, "the link ended");
    pil_link::TickReplyMessage& reply = g_board.BeginReply();
    reply.stepped = tick == pil_link::PilBoard::Tick::kStep;
    reply.step_instructions = 0;
    if (reply.stepped) {
      const std::uint32_t before = board::systick::Now();
      controller.Step();
      reply.step_instructions = Elapsed(before, board::systick::Now()) * board::systick::kInstructionsPerTickAtShift0;
    } else {
      // A bad tick brought no inputs: one more cycle at the last tick's time and samples, in which the
      // controller finds the link's bus-off and holds (kBusOff), so the reply carries the reaction.
      controller.Step();
    }
    Report(controller, reply);
    if (!g_board.SendReply()) Stop(5, "the link failed sending a reply");
  }
}

}  // namespace
}  // namespace cdpr::winch_pil

int main() { return cdpr::winch_pil::Run(); }
