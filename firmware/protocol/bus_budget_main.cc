// Prints the bus-load budget of the protocol's periodic frames (docs/protocol.md) at the DBC's default
// cycle times and at other exchange rates, for the DBC's winch count and for 9 and 12 winches (every
// per-node family once per winch): `protocol_bus_budget [bitrate_bps]`.
#include <cstdio>
#include <cstdlib>

#include "protocol/bus_load.h"
#include "protocol/frame_catalog.h"

namespace {

using cdpr::protocol::kWinchCount;
using cdpr::protocol::WorstCaseBits;
using cdpr::protocol::catalog::kMessages;

// The periodic traffic's share of the bit rate that leaves room for parameter and fault frames
// (docs/protocol.md, "Bus-load budget").
constexpr double kLoadLimit = 0.60;

// The exchange frames are those with the shortest cycle (Sync, setpoints, feedback); the others
// (heartbeats) keep their own period whatever the exchange rate. A per-node family counts once per winch.
double BitsPerSecond(double exchange_hz, unsigned exchange_cycle_ms, unsigned winches, bool print) {
  double total = 0.0;
  for (const auto& m : kMessages) {
    if (m.cycle_time_ms == 0) continue;
    const unsigned count = m.first_node == 0 ? 1u : winches;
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
  const unsigned dbc_winches = kWinchCount;
  const double total = BitsPerSecond(default_hz, exchange_ms, dbc_winches, true);
  std::printf("| total | | | | | %9.0f bit/s = %.1f %% |\n\n", total, 100.0 * total / bitrate);
  // The DBC's winch count first, then 9 and 12 winches unless the DBC has that many.
  unsigned winch_counts[3] = {dbc_winches, 0, 0};
  unsigned columns = 1;
  for (unsigned n : {9u, 12u}) {
    if (n != dbc_winches) winch_counts[columns++] = n;
  }
  std::printf("| exchange rate |");
  for (unsigned c = 0; c < columns; ++c) std::printf(" %u winches |", winch_counts[c]);
  std::printf("\n|---|");
  for (unsigned c = 0; c < columns; ++c) std::printf("---|");
  std::printf("\n");
  const double rates[] = {100.0, 200.0, 250.0, 500.0, 1000.0};
  for (double hz : rates) {
    std::printf("| %.0f Hz |", hz);
    for (unsigned c = 0; c < columns; ++c) {
      std::printf(" %.1f %% |", 100.0 * BitsPerSecond(hz, exchange_ms, winch_counts[c], false) / bitrate);
    }
    std::printf("\n");
  }
  // The highest exchange rate of a whole-millisecond cycle whose load stays within the budget's limit.
  std::printf("| fastest cycle <= %.0f %% |", 100.0 * kLoadLimit);
  for (unsigned c = 0; c < columns; ++c) {
    unsigned ms = 1;
    while (BitsPerSecond(1000.0 / ms, exchange_ms, winch_counts[c], false) > kLoadLimit * bitrate) ++ms;
    std::printf(" %u ms (%.1f Hz): %.1f %% |", ms, 1000.0 / ms,
                100.0 * BitsPerSecond(1000.0 / ms, exchange_ms, winch_counts[c], false) / bitrate);
  }
  std::printf("\n");
  return 0;
}
