// The other process of the bus tests: opens a bus by URI and plays one role.
//   bus_peer <uri> winch <node> <count>   answer each Sync with this node's WinchFeedback (count Syncs)
//   bus_peer <uri> count <frames> <timeout_ms>
//                                         count WinchSetpoints, print "received R lost L duplicated D"
//   bus_peer <uri> interop                python-can interop: announce with a heartbeat, send the scripted
//                                         frames on request, print every protocol frame received as JSON
// Refuses UDP buses outside a namespace that has only lo.
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "hal/host/bus.h"
#include "private_netns.h"
#include "protocol/frame_catalog.h"
#include "protocol/frames.h"
#include "protocol/sequence.h"

namespace {

using namespace cdpr;
using namespace cdpr::protocol;

// A whole decimal argument in [min, max], else false (atoi would take "12x" as 12 and "x" as 0).
bool ParseArgument(const char* text, long min, long max, int* out) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(text, &end, 10);
  if (errno != 0 || end == text || *end != '\0' || v < min || v > max) {
    std::fprintf(stderr, "bus_peer: '%s' is not a whole number in [%ld, %ld]\n", text, min, max);
    return false;
  }
  *out = static_cast<int>(v);
  return true;
}

bool SendOrComplain(hal::Can& bus, const hal::CanFrame& frame) {
  const hal::Status s = bus.Send(frame);
  if (s != hal::Status::kOk) std::fprintf(stderr, "bus_peer: send failed: %s\n", hal::Name(s));
  return s == hal::Status::kOk;
}

// Encode's status is not checked here: every frame this peer builds is from fixed in-range values, except
// the one scripted to saturate (kOutOfRange, still encoded), which python checks decoded.
int Winch(hal::Can& bus, std::uint8_t node, int count) {
  // Announce, so the other side knows we listen.
  hal::CanFrame f;
  (void)Encode(WinchHeartbeat{WinchState::kPreOperational, 0, FaultCode::kNone, true, true, false}, node, f);
  SendOrComplain(bus, f);
  int answered = 0;
  while (answered < count) {
    if (bus.Poll(5'000'000'000) != hal::Status::kOk) {
      std::fprintf(stderr, "bus_peer: no Sync for 5 s after %d\n", answered);
      return 1;
    }
    hal::CanFrame in;
    while (bus.Receive(in) == hal::Status::kOk) {
      Sync sync;
      if (Decode(in, sync) != hal::Status::kOk) continue;
      WinchFeedback fb;
      fb.unstrained_length_m = 1.0f + 0.001f * sync.counter;
      fb.tension_n = 0.1f * sync.counter;
      fb.state = WinchState::kOperational;
      fb.sequence = sync.counter & 0x0F;
      fb.model_valid = true;
      (void)Encode(fb, node, f);
      if (!SendOrComplain(bus, f)) return 1;
      ++answered;
    }
  }
  return 0;
}

int Count(hal::Can& bus, int frames, int timeout_ms) {
  hal::CanFrame f;
  (void)Encode(WinchHeartbeat{}, 1, f);
  SendOrComplain(bus, f);  // "ready"
  SequenceTracker<8> tracker;
  int received = 0;
  while (received < frames) {
    if (bus.Poll(std::int64_t{timeout_ms} * 1000000) != hal::Status::kOk) break;
    hal::CanFrame in;
    while (bus.Receive(in) == hal::Status::kOk) {
      WinchSetpoint sp;
      std::uint8_t node = 0;
      if (Decode(in, sp, node) != hal::Status::kOk) continue;
      (void)tracker.Observe(sp.sequence);  // the tracker counts the losses and duplicates printed below
      ++received;
    }
  }
  std::printf("received %d lost %u duplicated %u overflow %u\n", received, tracker.lost_count(),
              tracker.duplicate_count(), bus.GetBusStatus().rx_overflow_count);
  return 0;
}

// The frames python checks, with values written out in python_can_interop.py too.
std::vector<hal::CanFrame> ScriptedFrames() {
  std::vector<hal::CanFrame> frames;
  hal::CanFrame f;
  (void)Encode(Sync{7}, f);
  frames.push_back(f);
  (void)Encode(WinchSetpoint{12.34567f, 1234.5f, 66}, 3, f);
  frames.push_back(f);
  (void)Encode(WinchFeedback{1.0f, 100.0f, -0.5f, WinchState::kOperational, 5, false, true}, 8, f);
  frames.push_back(f);
  (void)Encode(FaultReport{FaultCode::kOverTension, WinchState::kFault, true, 9, -1.5f}, 1, f);
  frames.push_back(f);
  (void)Encode(ParameterResponse{ParameterCommand::kRead, 3, ParameterKey::kDrumRadiusM, 0.0675f, ParameterStatus::kOk},
               7, f);
  frames.push_back(f);
  (void)Encode(WinchSetpoint{500.0f, -3.0f, 1}, 2, f);  // saturates at 167.77215 m and 0 N
  frames.push_back(f);
  return frames;
}

void PrintMessage(const AnyMessage& m) {
  for (const catalog::MessageInfo& info : catalog::kMessages) {
    if (info.kind != m.kind) continue;
    double values[16] = {};
    catalog::GetSignals(m, values);
    std::printf("{\"message\": \"%s\", \"node\": %u, \"values\": {", info.name, m.node);
    for (std::size_t i = 0; i < info.signal_count; ++i) {
      std::printf("%s\"%s\": %.9g", i ? ", " : "", info.signals[i].name, values[i]);
    }
    std::printf("}}\n");
    std::fflush(stdout);
  }
}

int Interop(hal::Can& bus) {
  hal::CanFrame f;
  (void)Encode(CoordinatorHeartbeat{CoordinatorState::kIdle, 0, FaultCode::kNone, 0}, f);
  int announcements = 0;
  for (;;) {
    if (bus.Poll(200'000'000) != hal::Status::kOk) {
      // python may not have joined yet: keep announcing (at most 30 s).
      if (++announcements > 150) return 1;
      SendOrComplain(bus, f);
      continue;
    }
    hal::CanFrame in;
    while (bus.Receive(in) == hal::Status::kOk) {
      AnyMessage m;
      const hal::Status s = DecodeAny(in, m);
      if (s != hal::Status::kOk) {
        std::printf("{\"rejected\": %u, \"status\": \"%s\"}\n", static_cast<unsigned>(in.id), hal::Name(s));
        std::fflush(stdout);
        continue;
      }
      PrintMessage(m);
      if (m.kind != MessageKind::kStateCommand) continue;
      if (m.as.state_command.command == StateCommandCode::kEnterOperational) {
        for (const hal::CanFrame& out : ScriptedFrames()) SendOrComplain(bus, out);
      } else if (m.as.state_command.command == StateCommandCode::kResetNode) {
        return 0;
      }
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: bus_peer <uri> winch <node> <count> | count <frames> <timeout_ms> | interop\n");
    return 2;
  }
  const std::string uri = argv[1];
  const std::string role = argv[2];
  if (uri.rfind("udp:", 0) == 0) {
    const std::string others = bus_test::InterfacesBesidesLoopback();
    if (!others.empty()) {
      std::fprintf(stderr,
                   "bus_peer: refusing to use %s: this network namespace has interfaces besides lo (%s); "
                   "run it through scripts/run_in_netns.sh\n",
                   uri.c_str(), others.c_str());
      return 3;
    }
  }
  std::string error;
  auto bus = hal::host::OpenBus(uri, error);
  if (!bus) {
    std::fprintf(stderr, "bus_peer: %s\n", error.c_str());
    return 4;
  }
  int a = 0, b = 0;
  if (role == "winch" && argc == 5) {
    if (!ParseArgument(argv[3], 1, 8, &a) || !ParseArgument(argv[4], 0, 1 << 30, &b)) return 2;
    return Winch(*bus, static_cast<std::uint8_t>(a), b);
  }
  if (role == "count" && argc == 5) {
    if (!ParseArgument(argv[3], 0, 1 << 30, &a) || !ParseArgument(argv[4], 0, 1 << 30, &b)) return 2;
    return Count(*bus, a, b);
  }
  if (role == "interop") return Interop(*bus);
  std::fprintf(stderr, "bus_peer: bad role or arguments\n");
  return 2;
}
