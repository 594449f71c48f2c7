#include "realtime/preflight.h"

#include <cstdio>

#include "protocol/frames.h"

namespace cdpr::realtime {
namespace {

struct Reader {
  std::size_t next_key = 0;  // index into the compared keys
  std::uint8_t sequence = 0;
  int sends = 0;
  std::int64_t sent_ns = -1;
  bool done = false;
};

std::string Number(float v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", static_cast<double>(v));
  return text;
}

void SendRead(hal::Can& can, int node, protocol::ParameterKey key, Reader& r, std::int64_t now_ns) {
  protocol::ParameterRequest request;
  request.command = protocol::ParameterCommand::kRead;
  request.sequence = r.sequence;
  request.key = key;
  hal::CanFrame frame;
  if (protocol::Encode(request, static_cast<std::uint8_t>(node), frame) == hal::Status::kOk) (void)can.Send(frame);
  ++r.sends;
  r.sent_ns = now_ns;
}

}  // namespace

std::vector<protocol::ParameterKey> ComparedKeys() {
  std::size_t count = 0;
  const winch::ParameterSpec* table = winch::ParameterTable(count);
  std::vector<protocol::ParameterKey> keys;
  for (std::size_t i = 0; i < count; ++i) {
    if (table[i].key != protocol::ParameterKey::kLengthAtZeroCountM) keys.push_back(table[i].key);
  }
  return keys;
}

std::string PreflightResult::Describe() const {
  std::string text;
  for (int node : missing_nodes) text += "winch " + std::to_string(node) + ": not present (no heartbeat)\n";
  for (const std::string& m : mismatches) text += m + "\n";
  for (const std::string& u : unanswered) text += u + "\n";
  if (text.empty()) text = "every winch present, " + std::to_string(parameters_compared) + " parameters match\n";
  return text;
}

PreflightResult RunPreflight(hal::Can& can, const std::vector<winch::WinchConfig>& expected,
                             const PreflightOptions& options, const std::function<std::int64_t()>& now_ns,
                             const std::function<void(std::int64_t)>& sleep_until_ns) {
  PreflightResult result;
  const int n = static_cast<int>(expected.size());
  const std::vector<protocol::ParameterKey> keys = ComparedKeys();
  std::vector<bool> heard(static_cast<std::size_t>(n), false);
  std::vector<Reader> readers(static_cast<std::size_t>(n));
  const std::int64_t start_ns = now_ns();
  std::int64_t wake_ns = start_ns;
  int heard_count = 0, finished = 0;
  while (finished < n) {
    const std::int64_t t = now_ns();
    hal::CanFrame frame;
    while (can.Receive(frame) == hal::Status::kOk) {
      protocol::AnyMessage m;
      if (protocol::DecodeAny(frame, m) != hal::Status::kOk || m.node < 1 || m.node > n) continue;
      const std::size_t i = static_cast<std::size_t>(m.node - 1);
      if (m.kind == protocol::MessageKind::kWinchHeartbeat && !heard[i]) {
        heard[i] = true;
        ++heard_count;
      }
      if (m.kind != protocol::MessageKind::kParameterResponse || readers[i].done) continue;
      const protocol::ParameterResponse& r = m.as.parameter_response;
      Reader& reader = readers[i];
      const protocol::ParameterKey key = keys[reader.next_key];
      if (r.command != protocol::ParameterCommand::kRead || r.sequence != reader.sequence || r.key != key) continue;
      float want = 0;
      (void)winch::GetParameter(expected[i], key, want);  // every key of the table reads
      const std::string name = "winch " + std::to_string(m.node) + " " + protocol::Name(key);
      if (r.status != protocol::ParameterStatus::kOk) {
        result.mismatches.push_back(name + ": read refused (" + protocol::Name(r.status) + ")");
      } else if (r.value != want) {  // both are the float32 the winch holds: equal or not
        result.mismatches.push_back(name + ": winch has " + Number(r.value) + ", robot file and scenario give " +
                                    Number(want));
      }
      ++result.parameters_compared;
      reader.sequence = static_cast<std::uint8_t>((reader.sequence + 1) & 0x0F);
      reader.sends = 0;
      if (++reader.next_key == keys.size()) {
        reader.done = true;
        ++finished;
      }
    }
    if (heard_count < n) {
      if (t - start_ns > options.presence_timeout_ns) {
        for (int i = 0; i < n; ++i) {
          if (!heard[static_cast<std::size_t>(i)]) result.missing_nodes.push_back(i + 1);
        }
        return result;
      }
    } else {
      for (int i = 0; i < n; ++i) {
        Reader& reader = readers[static_cast<std::size_t>(i)];
        if (reader.done || (reader.sends > 0 && t - reader.sent_ns < options.answer_timeout_ns)) continue;
        if (reader.sends >= options.max_sends) {
          result.unanswered.push_back("winch " + std::to_string(i + 1) + " " + protocol::Name(keys[reader.next_key]) +
                                      ": no answer after " + std::to_string(options.max_sends) + " reads");
          reader.done = true;
          ++finished;
          continue;
        }
        SendRead(can, i + 1, keys[reader.next_key], reader, t);
      }
    }
    wake_ns += options.poll_period_ns;
    sleep_until_ns(wake_ns);
  }
  result.ok = result.mismatches.empty() && result.unanswered.empty();
  return result;
}

}  // namespace cdpr::realtime
