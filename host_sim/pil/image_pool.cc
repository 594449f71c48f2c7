#include "pil/image_pool.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "hal/host/bus.h"
#include "hal/sim/manual_clock.h"
#include "hal/sim/winch_hal.h"
#include "protocol/frames.h"
#include "sim/fault_bus.h"
#include "sim/lockstep_can.h"
#include "winch/config.h"

namespace cdpr::pil {
namespace {

using Clock = std::chrono::steady_clock;
using pil_link::LinkCounters;

constexpr std::int64_t kSyncTimeoutNs = 2'000'000'000;

std::string CounterText(const LinkCounters& c) {
  std::string s;
  const auto add = [&s](std::uint32_t n, const char* what) {
    if (n > 0) s += (s.empty() ? "" : ", ") + std::to_string(n) + " " + what;
  };
  add(c.bad_magic, "bad magic");
  add(c.bad_version, "bad version");
  add(c.bad_length, "bad length");
  add(c.bad_checksum, "checksum error(s)");
  add(c.out_of_sequence, "out of sequence");
  add(c.malformed, "malformed");
  add(c.time_gaps, "time gap(s) (silent link)");
  return s;
}

// Instructions per controller cycle as the images report them (-icount shift=0, SysTick: 40 per count), the
// first (boot) cycle of each image apart, the rest split as winch_insns_check.sh splits them: cycles with
// frames to take (an exchange: Sync, setpoint, heartbeat) and plain ones.
struct InstructionStats {
  std::uint64_t cycles = 0, plain = 0, plain_sum = 0, exchange = 0, exchange_sum = 0;
  std::uint32_t boot_max = 0, plain_max = 0, exchange_max = 0;
  void Add(std::uint32_t instructions, bool boot, bool exchange_cycle) {
    ++cycles;
    if (boot) {
      boot_max = std::max(boot_max, instructions);
    } else if (exchange_cycle) {
      ++exchange, exchange_sum += instructions, exchange_max = std::max(exchange_max, instructions);
    } else {
      ++plain, plain_sum += instructions, plain_max = std::max(plain_max, instructions);
    }
  }
  void Merge(const InstructionStats& o) {
    cycles += o.cycles, plain += o.plain, plain_sum += o.plain_sum, exchange += o.exchange;
    exchange_sum += o.exchange_sum;
    boot_max = std::max(boot_max, o.boot_max), plain_max = std::max(plain_max, o.plain_max);
    exchange_max = std::max(exchange_max, o.exchange_max);
  }
  static double Mean(std::uint64_t sum, std::uint64_t n) {
    return n > 0 ? static_cast<double>(sum) / static_cast<double>(n) : 0.0;
  }
};

pil_link::StartMessage StartOf(const winch::WinchConfig& config) {
  pil_link::StartMessage m;
  std::size_t count = 0;
  const winch::ParameterSpec* table = winch::ParameterTable(count);
  for (std::size_t i = 0; i < count && m.count < pil_link::kMaxParameters; ++i) {
    m.parameters[m.count].key = static_cast<std::uint16_t>(table[i].key);
    m.parameters[m.count].value = winch::ReadField(config, table[i]);
    ++m.count;
  }
  return m;
}

// The simulator's side of one image winch.
class ImageNode {
 public:
  bool Open(const QemuOptions& qemu, const sim::WinchStart& start, int node, std::string* error) {
    node_ = node;
    hal::host::BusOptions options;
    options.clock = &clock_;
    options.receive_own = false;
    std::string message;
    endpoint_ = hal::host::OpenBus(start.bus_uri, message, options);
    if (!endpoint_) {
      *error = message;
      return false;
    }
    lockstep_ = std::make_unique<sim::LockstepCan>(*endpoint_, &sim::IsCoordinatorFrame);
    faulty_ = std::make_unique<sim::FaultyCan>(*lockstep_, clock_, start.faults, start.seed);
    pil_link::ReadyMessage ready;
    if (!link_.Start(qemu, StartOf(start.config), &ready, error)) {
      *error = "winch " + std::to_string(node) + " image: " + *error;
      return false;
    }
    if (ready.unknown != 0 || ready.node_id != start.config.node_id) {
      *error = "winch " + std::to_string(node) + " image: took " + std::to_string(ready.applied) + " parameters, " +
               std::to_string(ready.unknown) + " unknown, node id " + std::to_string(ready.node_id) +
               ": not the image of this simulator";
      return false;
    }
    return true;
  }

  // First half of a tick: the plant's samples and the frames received go to the image.
  bool Send(const sim::PlantToWinch& in, std::uint64_t coordinator_frames_total, const LinkFault& fault,
            std::string* error) {
    clock_.SetNowNs(in.time_ns);
    io_.in = in;
    faulty_->Flush();
    synced_ = lockstep_->SyncTo(coordinator_frames_total, kSyncTimeoutNs);
    tick_.time_ns = in.time_ns;
    tick_.encoder_status = encoder_.Read(tick_.encoder);
    tick_.tension_status = tension_.Read(tick_.tension);
    tick_.slope_status = slope_.Read(tick_.slope);
    tick_.drive_fault = in.drive_fault;
    tick_.torque_limit_nm = in.torque_limit_nm;
    tick_.velocity_limit_rad_per_s = in.velocity_limit_rad_per_s;
    tick_.bus_state = faulty_->GetBusStatus().state;
    tick_.received.count = 0;
    while (tick_.received.count < pil_link::kMaxFramesPerTick &&
           faulty_->Receive(tick_.received.frames[tick_.received.count]) == hal::Status::kOk) {
      ++tick_.received.count;
    }
    hal::CanFrame extra;
    if (faulty_->Receive(extra) == hal::Status::kOk) {
      *error = Name() + ": more than " + std::to_string(pil_link::kMaxFramesPerTick) + " frames in one tick";
      return false;
    }
    skipped_ = false;
    if (!fault_sent_ && fault.kind != LinkFault::Kind::kNone && fault.node == node_ && in.time_ns >= fault.at_ns) {
      fault_sent_ = true;
      return SendFaulty(fault.kind, error);
    }
    if (!link_.SendTick(tick_, error)) return Named(error);
    return true;
  }

  // Second half: the image's answer, its frames onto the bus.
  bool Receive(sim::WinchToPlant* out, sim::WinchReport* report, std::string* error) {
    if (skipped_) return true;  // no tick sent, no reply: the drive keeps the last command
    const Clock::time_point t0 = Clock::now();
    const bool ok = link_.ReceiveReply(&reply_, error);
    wait_ += Clock::now() - t0;
    if (!ok) return Named(error);
    if (reply_.link.Total() != 0 || !reply_.stepped) {
      *error = Name() + ": the image reports a link fault (" + CounterText(reply_.link) + ") and holds; state " +
               protocol::Name(static_cast<protocol::WinchState>(reply_.state)) + ", fault " +
               protocol::Name(static_cast<protocol::FaultCode>(reply_.fault));
      return false;
    }
    if (!synced_) {
      *error = Name() + ": the coordinator's frames did not arrive";
      return false;
    }
    for (std::size_t i = 0; i < reply_.sent.count; ++i) {
      const hal::Status s = faulty_->Send(reply_.sent.frames[i]);
      if (s != hal::Status::kOk) {
        *error = Name() + ": the bus refused a frame of the image (" + hal::Name(s) + ")";
        return false;
      }
    }
    out->enabled = reply_.enabled;
    out->brake_engaged = reply_.brake_engaged;
    out->mode = reply_.mode;
    out->command = reply_.command;
    report->state = reply_.state;
    report->fault = reply_.fault;
    report->target_length_m = reply_.target_length_m;
    report->reference_length_m = reply_.reference_length_m;
    report->drum_velocity_command_rad_per_s = reply_.drum_velocity_rad_per_s;
    report->nu = reply_.nu;
    report->eta = reply_.eta;
    report->deadline_misses = reply_.deadline_misses;
    report->wire_frames = faulty_->meter().frames;
    report->wire_bits = faulty_->meter().nominal_bits;
    stats_.Add(reply_.step_instructions, stats_.cycles == 0, tick_.received.count > 0);
    return true;
  }

  void Stop() { link_.Stop(); }
  const InstructionStats& stats() const { return stats_; }
  Clock::duration wait() const { return wait_; }

 private:
  std::string Name() const { return "winch " + std::to_string(node_) + " image"; }
  bool Named(std::string* error) {
    *error = Name() + ": " + *error;
    return false;
  }

  // A tick frame broken on purpose (or not sent at all), for the image's bad-input handling.
  bool SendFaulty(LinkFault::Kind kind, std::string* error) {
    std::uint8_t payload[pil_link::kMaxPayload];
    std::uint8_t frame[pil_link::kMaxFrameBytes];
    const std::size_t n = pil_link::Encode(tick_, payload, sizeof payload);
    if (kind == LinkFault::Kind::kSilent) {
      // The simulator skips this tick: the image's next tick comes two periods after its last one.
      skipped_ = true;
      return true;
    }
    if (kind == LinkFault::Kind::kSequence) {
      // A tick with a sequence number from the future (a frame lost before it).
      const std::size_t size = pil_link::EncodeFrame(pil_link::MessageType::kTick, link_.next_send_sequence() + 1,
                                                     payload, n, frame, sizeof frame);
      return link_.SendRaw(frame, size, error) || Named(error);
    }
    std::size_t size = pil_link::EncodeFrame(pil_link::MessageType::kTick, link_.next_send_sequence(), payload, n,
                                             frame, sizeof frame);
    if (kind == LinkFault::Kind::kChecksum) {
      frame[pil_link::kHeaderBytes + n / 2] ^= 0x10;  // one bit of the payload
    } else {
      frame[8] = 0xFF;  // payload length 0xFFxx: above the link's maximum
      frame[9] = 0xFF;
      size = pil_link::kHeaderBytes;
    }
    return link_.SendRaw(frame, size, error) || Named(error);
  }

  int node_ = 0;
  hal::sim::ManualClock clock_;
  std::unique_ptr<hal::host::HostCan> endpoint_;
  std::unique_ptr<sim::LockstepCan> lockstep_;
  std::unique_ptr<sim::FaultyCan> faulty_;
  // The simulator's sensor HAL over this tick's samples: the same fresh-sample gates as an in-process winch.
  sim::WinchIo io_;
  hal::sim::SimDrumEncoder encoder_{io_};
  hal::sim::SimTensionSensor tension_{io_};
  hal::sim::SimSlopeSensor slope_{io_};
  QemuLink link_;
  pil_link::TickMessage tick_;
  pil_link::TickReplyMessage reply_;
  bool synced_ = true;
  bool fault_sent_ = false;
  bool skipped_ = false;
  InstructionStats stats_;
  Clock::duration wait_{};
};

void HoldAll(int count, sim::WinchIo* io) {
  for (int i = 0; i < count; ++i) {
    io[i].out.enabled = false;
    io[i].out.brake_engaged = true;
    io[i].out.command = 0;
  }
}

class ImagePool final : public sim::WinchPool {
 public:
  explicit ImagePool(ImagePoolOptions options) : options_(std::move(options)) {}
  ~ImagePool() override { StopAll(); }

  bool Start(int node, const sim::WinchStart& start, std::string* error) override {
    Kill(node);
    auto n = std::make_unique<ImageNode>();
    if (!n->Open(options_.qemu, start, node, error)) return false;
    nodes_[static_cast<std::size_t>(node - 1)] = std::move(n);
    return true;
  }
  void Kill(int node) override { Retire(static_cast<std::size_t>(node - 1), false); }
  bool alive(int node) const override { return nodes_[static_cast<std::size_t>(node - 1)] != nullptr; }
  void StopAll() override {
    for (std::size_t i = 0; i < nodes_.size(); ++i) Retire(i, true);
    if (options_.print_stats && stats_.cycles > 0) {
      const InstructionStats& s = stats_;
      std::fprintf(stderr,
                   "image-in-the-loop: %llu image cycles; instructions per cycle: plain mean %.0f max %u, with frames "
                   "mean %.0f max %u, all but boot mean %.0f, boot max %u; wall %.3f s in the tick exchange, of it "
                   "%.3f s waiting for the images\n",
                   static_cast<unsigned long long>(s.cycles), InstructionStats::Mean(s.plain_sum, s.plain), s.plain_max,
                   InstructionStats::Mean(s.exchange_sum, s.exchange), s.exchange_max,
                   InstructionStats::Mean(s.plain_sum + s.exchange_sum, s.plain + s.exchange), s.boot_max,
                   std::chrono::duration<double>(exchange_).count(), std::chrono::duration<double>(wait_).count());
      stats_ = InstructionStats{};
    }
  }

  bool StepAll(int count, sim::WinchIo* io, const std::uint64_t* coordinator_frames, sim::WinchReport* reports,
               std::string* error) override {
    const Clock::time_point t0 = Clock::now();
    bool ok = true;
    for (int i = 0; i < count && ok; ++i) {
      ImageNode* n = nodes_[static_cast<std::size_t>(i)].get();
      if (n != nullptr) ok = n->Send(io[i].in, coordinator_frames[i], options_.fault, error);
    }
    for (int i = 0; i < count && ok; ++i) {
      ImageNode* n = nodes_[static_cast<std::size_t>(i)].get();
      if (n == nullptr) {
        HoldAll(1, &io[i]);  // a dead winch's drive holds, as with host-compiled winches
        continue;
      }
      ok = n->Receive(&io[i].out, &reports[i], error);
    }
    exchange_ += Clock::now() - t0;
    if (!ok) HoldAll(count, io);  // the run stops: every drive holds
    return ok;
  }

 private:
  void Retire(std::size_t i, bool graceful) {
    std::unique_ptr<ImageNode>& n = nodes_[i];
    if (!n) return;
    stats_.Merge(n->stats());
    wait_ += n->wait();
    if (graceful) n->Stop();
    n.reset();  // ~QemuLink kills QEMU if it is still there
  }

  ImagePoolOptions options_;
  std::array<std::unique_ptr<ImageNode>, protocol::kWinchCount> nodes_;
  InstructionStats stats_;
  Clock::duration wait_{};
  Clock::duration exchange_{};
};

}  // namespace

bool ParseLinkFault(const std::string& text, LinkFault* fault, std::string* error) {
  // KIND:N@T
  const std::size_t colon = text.find(':');
  const std::size_t at = text.find('@');
  if (colon == std::string::npos || at == std::string::npos || at < colon) {
    *error = "--link-fault '" + text + "': expected checksum|length|sequence|silent:N@T";
    return false;
  }
  const std::string kind = text.substr(0, colon);
  if (kind == "checksum") fault->kind = LinkFault::Kind::kChecksum;
  else if (kind == "length") fault->kind = LinkFault::Kind::kLength;
  else if (kind == "sequence") fault->kind = LinkFault::Kind::kSequence;
  else if (kind == "silent") fault->kind = LinkFault::Kind::kSilent;
  else {
    *error = "--link-fault '" + text + "': unknown kind '" + kind + "' (checksum, length, sequence, silent)";
    return false;
  }
  char* end = nullptr;
  const std::string node = text.substr(colon + 1, at - colon - 1);
  const long n = std::strtol(node.c_str(), &end, 10);
  if (end == node.c_str() || *end != 0 || n < protocol::kFirstWinchNode || n > protocol::kLastWinchNode) {
    *error = "--link-fault '" + text + "': node '" + node + "' is not " + std::to_string(protocol::kFirstWinchNode) +
             ".." + std::to_string(protocol::kLastWinchNode);
    return false;
  }
  const std::string time = text.substr(at + 1);
  const double t = std::strtod(time.c_str(), &end);
  if (end == time.c_str() || *end != 0 || !(t >= 0) || t > 1e6) {
    *error = "--link-fault '" + text + "': time '" + time + "' is not a number of seconds >= 0";
    return false;
  }
  fault->node = static_cast<int>(n);
  fault->at_ns = std::llround(t * 1e9);
  return true;
}

std::unique_ptr<sim::WinchPool> MakeImagePool(const ImagePoolOptions& options) {
  return std::make_unique<ImagePool>(options);
}

}  // namespace cdpr::pil
