// Prints the bus-load budget of the protocol's periodic frames (docs/protocol.md) at the DBC's default
// cycle times and at other exchange rates: `protocol_bus_budget [bitrate_bps]`.
#include <cstdio>
#include <cstdlib>

#include "protocol/bus_load.h"
#include "protocol/frame_catalog.h"

namespace {

using cdpr::protocol::WorstCaseBits;
using cdpr::protocol::catalog::kMessages;

// The exchange frames are those with the shortest cycle (Sync, setpoints, feedback); the others
// (heartbeats) keep their own period whatever the exchange rate.
double BitsPerSecond(double exchange_hz, unsigned exchange_cycle_ms, bool print) {
  double total = 0.0;
  for (const auto& m : kMessages) {
    if (m.cycle_time_ms == 0) continue;
    const unsigned count = m.first_node == 0 ? 1u : unsigned(m.last_node - m.first_node + 1);
    const unsigned bits = WorstCaseBits(m.size, false, false, false).nominal_bits;
    const double rate_hz = m.cycle_time_ms == exchange_cycle_ms ? exchange_hz : 1000.0 / m.cycle_time_ms;
    const double bps = count * bits * rate_hz;
    if (print) {
      std::printf("| %-22s | %u | %u B | %u bit | %6.1f Hz | %9.0f bit/s |\n", m.name, count, m.size, bits, rate_hz,
                  bps);
    }
    total += bps;
  }
  return total;
}

}  // namespace

int main(int argc, char** argv) {
  char* end = nullptr;
  const double bitrate = argc > 1 ? std::strtod(argv[1], &end) : 1e6;
  if (argc > 1 && (end == argv[1] || *end != '\0' || !(bitrate > 0))) {
    std::fprintf(stderr, "protocol_bus_budget: bit rate '%s' is not a positive number (bit/s)\n", argv[1]);
    return 2;
  }
  unsigned exchange_ms = 0;
  for (const auto& m : kMessages) {
    if (m.cycle_time_ms != 0 && (exchange_ms == 0 || m.cycle_time_ms < exchange_ms)) exchange_ms = m.cycle_time_ms;
  }
  const double default_hz = 1000.0 / exchange_ms;
  std::printf("Classic CAN, 11-bit ids, worst-case bit stuffing, %.0f bit/s; default exchange %.0f Hz\n\n", bitrate,
              default_hz);
  std::printf("| frame | count | data | worst-case length | rate | load |\n|---|---|---|---|---|---|\n");
  const double total = BitsPerSecond(default_hz, exchange_ms, true);
  std::printf("| total | | | | | %9.0f bit/s = %.1f %% |\n\n", total, 100.0 * total / bitrate);
  std::printf("| exchange rate | load |\n|---|---|\n");
  const double rates[] = {100.0, 200.0, 250.0, 500.0, 1000.0};
  for (double hz : rates) {
    std::printf("| %.0f Hz | %.1f %% |\n", hz, 100.0 * BitsPerSecond(hz, exchange_ms, false) / bitrate);
  }
  return 0;
}
