// Prints the codec's view of the DBC (catalog) and test vectors of every message and node as JSON lines,
// for tests/bus/dbc_consistency.py, which checks them against the DBC with an independent parser
// (python3-canmatrix). Inputs are printed as the floats the codec saw (%.9g round-trips a float).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "protocol/frame_catalog.h"
#include "protocol/frames.h"

namespace {

using namespace cdpr::protocol;

std::uint64_t lcg_state = 0x2545F4914F6CDD1Dull;
double Uniform() {  // deterministic: the same vectors on every run
  lcg_state = lcg_state * 6364136223846793005ull + 1442695040888963407ull;
  return static_cast<double>(lcg_state >> 11) / 9007199254740992.0;
}

// The value the struct member actually holds (floats are float, integers are integers).
double AsStored(const catalog::SignalInfo& s, double v) {
  if (s.is_float || s.scale != 1.0 || s.offset != 0.0) return static_cast<double>(static_cast<float>(v));
  return std::floor(v);
}

void PrintArray(const std::vector<double>& values) {
  std::printf("[");
  for (std::size_t i = 0; i < values.size(); ++i) std::printf("%s%.9g", i ? ", " : "", values[i]);
  std::printf("]");
}

void PrintCatalog() {
  for (const catalog::MessageInfo& m : catalog::kMessages) {
    std::printf(
        "{\"type\": \"message\", \"name\": \"%s\", \"base_id\": %u, \"first_node\": %u, \"last_node\": %u, "
        "\"size\": %u, \"cycle_time_ms\": %u, \"signals\": [",
        m.name, static_cast<unsigned>(m.base_id), m.first_node, m.last_node, m.size, m.cycle_time_ms);
    for (std::size_t i = 0; i < m.signal_count; ++i) {
      const catalog::SignalInfo& s = m.signals[i];
      std::printf(
          "%s{\"name\": \"%s\", \"field\": \"%s\", \"start_bit\": %u, \"length\": %u, \"is_signed\": %s, "
          "\"is_float\": %s, \"scale\": %.17g, \"offset\": %.17g, \"minimum\": %.17g, \"maximum\": %.17g, "
          "\"unit\": \"%s\"}",
          i ? ", " : "", s.name, s.field, s.start_bit, s.length, s.is_signed ? "true" : "false",
          s.is_float ? "true" : "false", s.scale, s.offset, s.minimum, s.maximum, s.unit);
    }
    std::printf("]}\n");
  }
}

void PrintVector(const catalog::MessageInfo& m, std::uint8_t node, const std::vector<double>& wanted) {
  std::vector<double> input(m.signal_count);
  for (std::size_t i = 0; i < m.signal_count; ++i) input[i] = wanted[i];
  AnyMessage message;
  message.kind = m.kind;
  message.node = node;
  catalog::SetSignals(message, input.data());
  catalog::GetSignals(message, input.data());  // what the struct holds, after the type's own clamping
  cdpr::hal::CanFrame frame;
  const cdpr::hal::Status encoded = catalog::EncodeAny(message, frame);
  AnyMessage back;
  const cdpr::hal::Status decoded_status = DecodeAny(frame, back);
  std::vector<double> decoded(m.signal_count);
  catalog::GetSignals(back, decoded.data());
  std::printf("{\"type\": \"vector\", \"message\": \"%s\", \"node\": %u, \"id\": %u, \"data\": \"", m.name, node,
              static_cast<unsigned>(frame.id));
  for (std::uint8_t i = 0; i < frame.size; ++i) std::printf("%02x", frame.data[i]);
  std::printf("\", \"encode_status\": \"%s\", \"decode_status\": \"%s\", \"input\": ", cdpr::hal::Name(encoded),
              cdpr::hal::Name(decoded_status));
  PrintArray(input);
  std::printf(", \"decoded\": ");
  PrintArray(decoded);
  std::printf("}\n");
}

}  // namespace

int main() {
  PrintCatalog();
  for (const catalog::MessageInfo& m : catalog::kMessages) {
    const std::uint8_t first = m.first_node;
    const std::uint8_t last = m.last_node;
    for (unsigned node = first; node <= last; ++node) {
      for (int v = 0; v < 8; ++v) {
        std::vector<double> values(m.signal_count);
        for (std::size_t i = 0; i < m.signal_count; ++i) {
          const catalog::SignalInfo& s = m.signals[i];
          const double span = s.maximum - s.minimum;
          double x = 0.0;
          if (s.is_float) {
            x = v == 0 ? 0.0675 : v == 1 ? -1.5 : (Uniform() - 0.5) * 2e6;
          } else if (v == 0) {
            x = s.minimum;
          } else if (v == 1) {
            x = s.maximum;
          } else if (v == 6) {
            x = s.maximum + 0.5 * span + 10.0 * s.scale;  // beyond the range: must saturate at the maximum
          } else if (v == 7) {
            x = s.minimum - 0.5 * span - 10.0 * s.scale;  // and at the minimum
          } else {
            x = s.minimum + Uniform() * span;
          }
          values[i] = AsStored(s, x);
        }
        PrintVector(m, static_cast<std::uint8_t>(node), values);
      }
    }
  }
  return 0;
}
