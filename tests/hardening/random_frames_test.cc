// One million random CAN frames into the winch firmware (WinchController on the HAL test doubles, the
// drum following its speed command exactly, sensors steady and valid), one frame per 1 ms control cycle:
//  - random ids (standard and extended, any size and flags);
//  - the ids the winch listens to with fully random payloads, and with wrong sizes or flags;
//  - the same ids with payloads drawn from the fields' meaningful ranges (commands, setpoints near the
//    drum's length, sequences that mostly advance), so the state machine is driven through every state.
// After every cycle the test checks, from its own reading of docs/winch_firmware.md and docs/cdpr.dbc (not
// from the controller's code):
//  1. the state is one of boot, pre-operational, operational, hold, fault, and the step was a legal
//     transition (fault never straight to operational; operational only on a start command, a live
//     coordinator heartbeat and valid measurements);
//  2. the drum moves only in operational, with the drive enabled and the brake released, after a setpoint
//     that was in range was accepted since operation began; outside operational the brake is on (and in
//     pre-operational and fault the drive is off);
//  3. every frame the winch had to reject is counted: undecodable frames (frames_undecodable), refused
//     state commands (commands_rejected), setpoints while not operational or settling a settle_and_hold
//     (setpoints_ignored), setpoints in
//     operation (accepted, duplicated, or out of range -> hold setpoint_out_of_range: exactly one of them),
//     parameter requests (one response each; parameter_writes_rejected counts the non-ok ones). The
//     acceptance filter lets through exactly the five (id, standard) pairs of the winch.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>

#include "protocol/frames.h"
#include "winch/config.h"
#include "winch/winch_controller.h"
#include "winch_bench_test.h"

namespace cdpr::winch {
namespace {

using protocol::ParameterCommand;
using protocol::StateCommandCode;

constexpr std::int64_t kPeriodNs = 1'000'000;
constexpr std::uint64_t kFrames = 1'000'000;
constexpr std::uint32_t kStateCommandId = 0x000, kSyncId = 0x080, kSetpointBase = 0x200, kRequestBase = 0x600,
                        kResponseBase = 0x580, kHeartbeatId = 0x700;

// docs/cdpr.dbc: the sizes of the five messages the winch receives.
int ExpectedSize(std::uint32_t id, std::uint8_t node) {
  if (id == kStateCommandId) return 3;
  if (id == kSyncId) return 1;
  if (id == kSetpointBase + node) return 7;
  if (id == kRequestBase + node) return 7;
  if (id == kHeartbeatId) return 3;
  return -1;
}

std::uint64_t Word(const hal::CanFrame& f, int size) {
  std::uint64_t w = 0;
  for (int i = 0; i < size; ++i) w |= std::uint64_t{f.data[static_cast<std::size_t>(i)]} << (8 * i);
  return w;
}
void PutWord(std::uint64_t w, int size, hal::CanFrame& f) {
  for (int i = 0; i < size; ++i) f.data[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(w >> (8 * i));
}

class Generator {
 public:
  Generator(std::uint64_t seed, const WinchConfig& defaults) : rng_(seed), defaults_(defaults) {}
  std::uint32_t Bits(int n) { return static_cast<std::uint32_t>(rng_() & ((std::uint64_t{1} << n) - 1)); }
  double Uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  bool Chance(double p) { return Uniform(0, 1) < p; }

  // `config` and `state` are what the coordinator would read back from the winch before repairing it.
  hal::CanFrame Next(std::uint8_t node, float length_m, const WinchConfig& config, WinchState state) {
    hal::CanFrame f;
    const double r = Uniform(0, 1);
    if (r < 0.25) return RandomId();
    const std::uint32_t ids[5] = {kStateCommandId, kSyncId, kSetpointBase + node, kRequestBase + node, kHeartbeatId};
    f.id = ids[Bits(8) % 5];
    f.size = static_cast<std::uint8_t>(ExpectedSize(f.id, node));
    if (r < 0.50) {  // listened-to id, random payload
      for (auto& b : f.data) b = static_cast<std::uint8_t>(Bits(8));
      return f;
    }
    if (r < 0.60) {  // listened-to id, wrong size or flags
      for (auto& b : f.data) b = static_cast<std::uint8_t>(Bits(8));
      switch (Bits(2)) {
        case 0: f.size = static_cast<std::uint8_t>((f.size + 1 + Bits(3)) % 9); break;
        case 1:
          f.fd = true;
          f.size = Chance(0.5) ? 64 : f.size;
          break;
        case 2: f.remote = true; break;
        default: f.extended = true; break;
      }
      return f;
    }
    return Structured(node, length_m, config, state);
  }

 private:
  hal::CanFrame RandomId() {
    hal::CanFrame f;
    f.extended = Chance(0.5);
    f.id = f.extended ? Bits(29) : Bits(11);
    f.fd = Chance(0.1);
    f.remote = !f.fd && Chance(0.05);
    static constexpr std::uint8_t kFdSizes[] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64};
    f.size = f.fd ? kFdSizes[Bits(4)] : static_cast<std::uint8_t>(Bits(4) % 9);
    for (auto& b : f.data) b = static_cast<std::uint8_t>(Bits(8));
    return f;
  }

  hal::CanFrame Structured(std::uint8_t node, float length_m, const WinchConfig& config, WinchState state) {
    hal::CanFrame f;
    const double r = Uniform(0, 1);
    std::uint64_t w = 0;
    if (r < 0.10) {  // state command
      static constexpr std::uint8_t kCodes[] = {1, 1, 1, 1, 1, 1, 1, 1, 3, 3, 2, 2, 4, 4, 4, 5, 0, 6, 7, 200};
      const std::uint8_t code = kCodes[Bits(8) % 20];
      const std::uint8_t target = Chance(0.6) ? 0 : (Chance(0.7) ? node : static_cast<std::uint8_t>(Bits(8)));
      w = code | (std::uint64_t{target} << 8) | (std::uint64_t{Bits(8)} << 16);
      f.id = kStateCommandId;
      f.size = 3;
    } else if (r < 0.35) {  // sync
      sync_ = Chance(0.95) ? static_cast<std::uint8_t>(sync_ + 1) : static_cast<std::uint8_t>(Bits(8));
      w = sync_;
      f.id = kSyncId;
      f.size = 1;
    } else if (r < 0.65) {  // setpoint near the drum's length, or anywhere in the field's range
      const double length = Chance(0.9) ? length_m + Uniform(-0.002, 0.002) : Uniform(-1, 170);
      const double tension = Chance(0.9) ? Uniform(500, 1500) : Uniform(-10, 14000);
      const auto raw_length =
          static_cast<std::uint64_t>(std::llround(std::fmin(std::fmax(length, 0), 167.77215) * 1e5));
      const auto raw_tension = static_cast<std::uint64_t>(std::llround(std::fmin(std::fmax(tension, 0), 13107.1) * 10));
      const std::uint8_t sequence = Chance(0.9) ? sync_ : static_cast<std::uint8_t>(Bits(8));
      w = raw_length | (raw_tension << 24) | (std::uint64_t{sequence} << 48);
      f.id = kSetpointBase + node;
      f.size = 7;
    } else if (r < 0.90) {  // coordinator heartbeat
      heartbeat_ =
          Chance(0.95) ? static_cast<std::uint8_t>((heartbeat_ + 1) & 0x0F) : static_cast<std::uint8_t>(Bits(4));
      w = 2u | (std::uint64_t{heartbeat_} << 4);
      f.id = kHeartbeatId;
      f.size = 3;
    } else {  // parameter request: mostly reads and writes of random bits; now and then a plausible write
      std::size_t count = 0;
      const ParameterSpec* table = ParameterTable(count);
      std::uint32_t key = Bits(16);
      if (Chance(0.7)) key = static_cast<std::uint32_t>(table[Bits(16) % count].key);  // any known key
      const double c = Uniform(0, 1);
      // 1 read, 2 write, 3 commit (docs/cdpr.dbc); other codes are bad commands.
      const std::uint32_t command = c < 0.55 ? 1 : c < 0.9 ? 2 : c < 0.92 ? 3 : Bits(4);
      std::uint32_t value_bits = Bits(32);
      const ParameterSpec* changed =
          command == 2 && state == WinchState::kFault && Chance(0.5) ? ChangedParameter(table, count, config) : nullptr;
      if (changed != nullptr) {
        // The coordinator repairing a winch in fault: one changed field back to its default. Random writes
        // in range are taken in fault too, and some (a slope range that excludes the cable's slope, say)
        // fault the winch again after every reset until they are undone.
        key = static_cast<std::uint32_t>(changed->key);
        const float value = ReadField(defaults_, *changed);
        std::memcpy(&value_bits, &value, sizeof value);
      } else if (command == 2 && Chance(0.1)) {
        // Plausible values of the tuning keys: taken, and changing the winch's behaviour.
        static constexpr ParameterKey kTuning[] = {ParameterKey::kVelocityLimitMPerS,
                                                   ParameterKey::kAccelerationLimitMPerS2,
                                                   ParameterKey::kPositionGainPerS,
                                                   ParameterKey::kFeedbackBlend,
                                                   ParameterKey::kFeedbackUse,
                                                   ParameterKey::kModelOrder,
                                                   ParameterKey::kNuLimit,
                                                   ParameterKey::kEtaLimit};
        key = static_cast<std::uint32_t>(kTuning[Bits(8) % 8]);
        const float value = static_cast<float>(Uniform(0.5, 2.0) * (1 + Bits(2)));
        std::memcpy(&value_bits, &value, sizeof value);
      }
      w = command | (std::uint64_t{Bits(4)} << 4) | (std::uint64_t{key} << 8) | (std::uint64_t{value_bits} << 24);
      f.id = kRequestBase + node;
      f.size = 7;
    }
    PutWord(w, f.size, f);
    return f;
  }

  const ParameterSpec* ChangedParameter(const ParameterSpec* table, std::size_t count, const WinchConfig& config) {
    const std::size_t start = Bits(16) % count;
    for (std::size_t i = 0; i < count; ++i) {
      const ParameterSpec& p = table[(start + i) % count];
      if (ReadField(config, p) != ReadField(defaults_, p)) return &p;
    }
    return nullptr;
  }

  std::mt19937_64 rng_;
  const WinchConfig defaults_;
  std::uint8_t sync_ = 0;
  std::uint8_t heartbeat_ = 0;
};

bool IsLegalState(WinchState s) {
  return s == WinchState::kBoot || s == WinchState::kPreOperational || s == WinchState::kOperational ||
         s == WinchState::kHold || s == WinchState::kFault;
}

// docs/winch_firmware.md, "States": whether a state command addressed to the winch is carried out.
bool CommandAllowed(std::uint8_t code, WinchState s, bool heartbeat_live, bool measurements_valid,
                    const WinchConfig& config) {
  switch (code) {
    case 1: return (s == WinchState::kPreOperational || s == WinchState::kHold) && heartbeat_live && measurements_valid;
    case 2: return s == WinchState::kOperational || s == WinchState::kHold;
    case 3:  // hold
    case 6:  // settle_and_hold: hold, once the drum has settled
      return s == WinchState::kOperational;
    case 4: {  // in fault, and the whole configuration validates (writes in fault are checked one at a time)
      ParameterKey bad = ParameterKey::kNone;
      return s == WinchState::kFault && ValidateConfig(config, bad) == ParameterStatus::kOk;
    }
    case 5: return s != WinchState::kOperational;
    default: return false;  // none and unknown codes
  }
}

// One run of random frames against one controller: the state the checks carry from cycle to cycle, one
// method per group of checks (the numbers are the groups of the header comment).
class RandomFrames : public ::testing::Test {
 protected:
  static constexpr std::uint64_t kSeed = 20261212;

  RandomFrames() : defaults_(Defaults()), controller_(plant_.Hal(), defaults_), gen_(kSeed, defaults_) {}

  static WinchConfig Defaults() {
    WinchConfig c;
    c.node_id = 3;
    return c;
  }
  void SetUp() override {
    plant_.SetLength(10.0, defaults_);
    plant_.tension.Set(1000.0f);
    plant_.slope.Set(-0.3f);
  }

  // What the checks compare the cycle's outcome with: the controller just before the cycle.
  struct Before {
    std::int64_t now_ns = 0;
    WinchState state = WinchState::kBoot;
    FaultCode fault = FaultCode::kNone;
    WinchConfig config;
    WinchCounters counters;
    std::uint16_t out_of_range = 0;
    std::uint8_t node = 0;
    bool settling = false;  // a settle_and_hold under way: setpoints are ignored
  };
  // What the checks derive from the cycle's frame and the controller just after it.
  struct Seen {
    hal::CanFrame frame;
    bool decodable = false;
    WinchState after = WinchState::kBoot;
    bool heartbeat_live = false;
    bool measurements_valid = false;
    WinchState at_receive = WinchState::kBoot;
    FaultCode fault_at_receive = FaultCode::kNone;
    std::uint64_t word = 0;
    std::uint8_t code = 0;
    std::uint8_t target = 0;
    bool command_for_us = false;
  };

  Before Capture() {
    Before b;
    b.now_ns = plant_.clock.NowNs();
    b.state = controller_.state();
    b.fault = controller_.fault();
    b.config = controller_.config();
    b.counters = controller_.counters();
    b.out_of_range = controller_.fault_counters().count(FaultCode::kSetpointOutOfRange);
    b.node = controller_.node_id();
    b.settling = controller_.settling();
    return b;
  }

  // The boot cycle installs new filters (the node id may have changed): no frame in that one.
  void InjectFrame(const Before& b, Seen& seen) {
    if (b.state == WinchState::kBoot) return;
    seen.frame =
        gen_.Next(b.node, static_cast<float>(plant_.Length(controller_.config())), controller_.config(), b.state);
    ++injected_;
    const bool accepted_by_filter = plant_.can.InjectReceive(seen.frame);
    const int expected_size = ExpectedSize(seen.frame.id, b.node);
    // The acceptance filter: exactly the five standard ids of this winch, whatever the size and flags.
    ASSERT_EQ(accepted_by_filter, !seen.frame.extended && expected_size >= 0) << "id " << seen.frame.id;
    if (!accepted_by_filter) {
      ++filtered_;
    } else {
      seen.decodable = !seen.frame.fd && !seen.frame.remote && seen.frame.size == expected_size;
      if (!seen.decodable) ++expected_undecodable_;
    }
  }

  // 1. Legal states and transitions; what the frame met (the state at receive).
  void CheckTransitions(const Before& b, Seen& seen) {
    const WinchState after = seen.after;
    ASSERT_TRUE(IsLegalState(after)) << "state " << static_cast<int>(after) << " at cycle " << cycles_;
    visits_[static_cast<int>(after)]++;
    ASSERT_FALSE(b.state == WinchState::kFault && after == WinchState::kOperational) << "cycle " << cycles_;
    ASSERT_FALSE(b.state == WinchState::kBoot && after == WinchState::kOperational) << "cycle " << cycles_;
    seen.heartbeat_live = last_heartbeat_ns_ != 0 && b.now_ns - last_heartbeat_ns_ <=
                                                         static_cast<std::int64_t>(b.config.heartbeat_timeout_s * 1e9f);
    // docs/winch_firmware.md, "One cycle": the sensors are read before the frames are taken, and a bad
    // reading (here: outside ranges a parameter write changed) stops the winch in fault at once. The frame
    // meets the state after that.
    seen.measurements_valid = controller_.last_cycle().measurements_valid;
    const bool sensor_fault = !seen.measurements_valid && b.state != WinchState::kBoot && b.state != WinchState::kFault;
    seen.at_receive = sensor_fault ? WinchState::kFault : b.state;
    seen.fault_at_receive = sensor_fault ? FaultCode::kTensionOutOfRange : b.fault;
    seen.word = seen.decodable ? Word(seen.frame, seen.frame.size) : 0;
    const bool is_command = seen.decodable && seen.frame.id == kStateCommandId;
    seen.code = static_cast<std::uint8_t>(seen.word & 0xFF);
    seen.target = static_cast<std::uint8_t>((seen.word >> 8) & 0xFF);
    seen.command_for_us = is_command && (seen.target == 0 || seen.target == b.node);
    if (after == WinchState::kOperational && b.state != WinchState::kOperational) {
      ASSERT_TRUE(seen.command_for_us && seen.code == 1) << "operational without a start command, cycle " << cycles_;
      ASSERT_TRUE(seen.heartbeat_live) << "operational without a live coordinator heartbeat, cycle " << cycles_;
      ASSERT_TRUE(controller_.last_cycle().measurements_valid);
      ++operational_entries_;
      valid_setpoint_since_start_ = false;
      if (range_fault_since_start_) ++restarts_after_a_range_fault_;
      range_fault_since_start_ = false;
    }
    if (after == WinchState::kFault &&
        (controller_.fault() == FaultCode::kSlopeOutOfRange || controller_.fault() == FaultCode::kTensionOutOfRange ||
         controller_.fault() == FaultCode::kEncoderFault)) {
      range_fault_since_start_ = true;
    }
  }

  // 3. Counting: commands, setpoints.
  void CheckCommandsAndSetpoints(const Before& b, const Seen& seen) {
    const WinchCounters& counters = controller_.counters();
    if (seen.command_for_us &&
        !CommandAllowed(seen.code, seen.at_receive, seen.heartbeat_live, seen.measurements_valid, b.config)) {
      ++expected_rejected_commands_;
    }
    if (seen.decodable && seen.frame.id == kHeartbeatId) last_heartbeat_ns_ = b.now_ns;
    if (!(seen.decodable && seen.frame.id == kSetpointBase + b.node)) {
      ASSERT_EQ(counters.setpoints_accepted, b.counters.setpoints_accepted) << "cycle " << cycles_;
      return;
    }
    const float length = static_cast<float>(seen.word & 0xFFFFFF) / 100000.0f;
    const float tension = static_cast<float>((seen.word >> 24) & 0x1FFFF) / 10.0f;
    const bool in_range = length >= b.config.length_min_m && length <= b.config.length_max_m && tension > 0.0f &&
                          tension <= b.config.tension_max_n;
    if (seen.at_receive != WinchState::kOperational || b.settling) {
      ++expected_ignored_setpoints_;
      return;
    }
    const std::uint32_t accepted = counters.setpoints_accepted - b.counters.setpoints_accepted;
    const std::uint32_t duplicated = counters.setpoints_duplicated - b.counters.setpoints_duplicated;
    const std::uint32_t refused = controller_.fault_counters().count(FaultCode::kSetpointOutOfRange) - b.out_of_range;
    if (b.out_of_range != 0xFFFF) {  // the fault counter saturates
      ASSERT_EQ(accepted + duplicated + refused, 1u) << "cycle " << cycles_;
    }
    if (accepted == 1) {
      ASSERT_TRUE(in_range) << "accepted a setpoint of " << length << " m, " << tension << " N";
      valid_setpoint_since_start_ = true;
      ++accepted_setpoints_;
    }
    if (refused == 1) {
      ASSERT_FALSE(in_range);
      ASSERT_EQ(seen.after, WinchState::kHold);
      ASSERT_EQ(controller_.fault(), FaultCode::kSetpointOutOfRange);
    }
  }

  // 3. Counting: parameter requests and their responses, undecodable frames, the totals so far.
  void CheckParametersAndTotals(const Before& b, const Seen& seen) {
    const WinchCounters& counters = controller_.counters();
    const bool request = seen.decodable && seen.frame.id == kRequestBase + b.node;
    if (request) ++parameter_requests_;
    hal::CanFrame sent;
    while (plant_.can.sent().Pop(sent)) {
      if (sent.id != kResponseBase + b.node) continue;
      ASSERT_TRUE(request) << "a parameter response without a request, cycle " << cycles_;
      ASSERT_EQ(sent.size, 8);
      ++parameter_responses_;
      if (sent.data[7] != 0) ++parameter_non_ok_;  // status byte: 0 = ok (docs/cdpr.dbc)
      if (sent.data[7] == 0 && (seen.word & 0x0F) == 2 && seen.at_receive == WinchState::kFault) {
        ++writes_taken_in_fault_;
      }
    }
    ASSERT_EQ(parameter_responses_, parameter_requests_) << "every request answered, cycle " << cycles_;
    ASSERT_EQ(counters.parameter_writes_rejected, parameter_non_ok_) << "cycle " << cycles_;
    ASSERT_EQ(counters.frames_undecodable, expected_undecodable_) << "cycle " << cycles_;
    ASSERT_EQ(counters.commands_rejected, expected_rejected_commands_)
        << "cycle " << cycles_ << ": command " << int{seen.code} << " for " << int{seen.target} << " in "
        << protocol::Name(seen.at_receive) << " (" << protocol::Name(seen.fault_at_receive) << ") -> "
        << protocol::Name(seen.after) << ", heartbeat " << (seen.heartbeat_live ? "live" : "lost") << ", measurements "
        << (seen.measurements_valid ? "valid" : "invalid");
    ASSERT_EQ(counters.setpoints_ignored, expected_ignored_setpoints_) << "cycle " << cycles_;
  }

  // 2. Motion only in operation, after a valid setpoint.
  void CheckMotion(WinchState after) {
    const hal::DrumActuatorStatus drum = plant_.drum.GetStatus();
    const float velocity = plant_.drum.last_velocity_rad_per_s();
    if (velocity != 0.0f) {
      ++moving_cycles_;
      ASSERT_EQ(after, WinchState::kOperational) << "cycle " << cycles_;
      ASSERT_TRUE(drum.enabled && !drum.brake_engaged);
      ASSERT_TRUE(valid_setpoint_since_start_) << "drum moving without a valid setpoint, cycle " << cycles_;
    }
    if (after != WinchState::kOperational) {
      ASSERT_TRUE(drum.brake_engaged) << "state " << protocol::Name(after) << ", cycle " << cycles_;
      if (after == WinchState::kPreOperational || after == WinchState::kFault) {
        ASSERT_FALSE(drum.enabled);
      }
    }
  }

  void OneCycle() {
    plant_.Advance(kPeriodNs, controller_.config());
    const Before b = Capture();
    settling_cycles_ += b.settling;
    Seen seen;
    ASSERT_NO_FATAL_FAILURE(InjectFrame(b, seen));
    controller_.Step();
    ++cycles_;
    seen.after = controller_.state();
    ASSERT_NO_FATAL_FAILURE(CheckTransitions(b, seen));
    ASSERT_NO_FATAL_FAILURE(CheckCommandsAndSetpoints(b, seen));
    ASSERT_NO_FATAL_FAILURE(CheckParametersAndTotals(b, seen));
    ASSERT_NO_FATAL_FAILURE(CheckMotion(seen.after));
  }

  void PrintSummary() const {
    const WinchCounters& k = controller_.counters();
    const auto u = [](std::uint64_t v) { return static_cast<unsigned long long>(v); };
    std::printf(
        "cycles %llu, frames %llu: filtered out %llu, undecodable %u, commands refused %u, setpoints "
        "ignored %u / accepted %llu / duplicated %u / out of range %u, parameter requests %llu (not ok %llu)\n",
        u(cycles_), u(injected_), u(filtered_), k.frames_undecodable, k.commands_rejected, k.setpoints_ignored,
        u(accepted_setpoints_), k.setpoints_duplicated,
        controller_.fault_counters().count(FaultCode::kSetpointOutOfRange), u(parameter_requests_),
        u(parameter_non_ok_));
    std::printf(
        "cycles per state: boot %llu, pre-operational %llu, operational %llu, hold %llu, fault %llu; "
        "%llu starts, %llu cycles with the drum moving\n",
        u(visits_[0]), u(visits_[1]), u(visits_[2]), u(visits_[3]), u(visits_[4]), u(operational_entries_),
        u(moving_cycles_));
    std::printf("parameter writes taken in fault %llu, restarts after a range fault %llu\n", u(writes_taken_in_fault_),
                u(restarts_after_a_range_fault_));
    std::printf("faults raised:");
    for (int code = 1; code < 64; ++code) {
      const auto c = static_cast<FaultCode>(code);
      if (controller_.fault_counters().count(c) != 0) {
        std::printf(" %s %u", protocol::Name(c), unsigned{controller_.fault_counters().count(c)});
      }
    }
    std::printf("\n");
  }

  const WinchConfig defaults_;
  testing::Plant plant_;
  WinchController controller_;
  Generator gen_;

  std::uint64_t injected_ = 0, filtered_ = 0, cycles_ = 0;
  std::uint64_t expected_undecodable_ = 0, expected_rejected_commands_ = 0, expected_ignored_setpoints_ = 0;
  std::uint64_t parameter_requests_ = 0, parameter_responses_ = 0, parameter_non_ok_ = 0;
  std::uint64_t moving_cycles_ = 0, operational_entries_ = 0, accepted_setpoints_ = 0;
  // A written range that the steady readings fall outside of faults the winch until a write in fault undoes it.
  std::uint64_t writes_taken_in_fault_ = 0, restarts_after_a_range_fault_ = 0;
  bool range_fault_since_start_ = false;
  std::int64_t last_heartbeat_ns_ = 0;
  bool valid_setpoint_since_start_ = false;
  std::uint64_t visits_[5] = {};
  std::uint64_t settling_cycles_ = 0;  // cycles begun with a settle_and_hold under way
};

TEST_F(RandomFrames, WinchStaysInLegalStatesMovesOnlyOnValidSetpointsAndCountsEveryRejectedFrame) {
  std::printf("seed %llu, %llu frames\n", static_cast<unsigned long long>(kSeed),
              static_cast<unsigned long long>(kFrames));
  while (injected_ < kFrames) {
    ASSERT_NO_FATAL_FAILURE(OneCycle());
  }
  PrintSummary();
  // The run must have exercised what it checks (else it could not fail).
  EXPECT_GT(visits_[static_cast<int>(WinchState::kOperational)], 10000u);
  EXPECT_GT(visits_[static_cast<int>(WinchState::kHold)], 1000u);
  EXPECT_GT(operational_entries_, 100u);
  EXPECT_GT(writes_taken_in_fault_, 100u);
  EXPECT_GT(restarts_after_a_range_fault_, 10u);
  EXPECT_GT(moving_cycles_, 1000u);
  EXPECT_GT(accepted_setpoints_, 1000u);
  EXPECT_GT(expected_rejected_commands_, 1000u);
  EXPECT_GT(expected_undecodable_, 10000u);
  EXPECT_GT(settling_cycles_, 1000u) << settling_cycles_;
}

}  // namespace
}  // namespace cdpr::winch
