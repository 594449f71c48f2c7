// The board a winch image runs on in the processor-in-the-loop simulation: every HAL device of the winch
// (clock, CAN, drum drive, encoder, tension and slope sensors) is fed by the link to the simulator, one tick
// message per control cycle, and the image answers each with one reply. The image blocks on the link
// between ticks, so its run is lockstep and deterministic whatever QEMU's speed.
//
// A bad link frame (magic, version, length, checksum), one out of sequence, one that does not parse or a
// tick whose time is not one control period after the last (ticks the simulator never sent: the link was
// silent) is counted and latches the link fault: from then on the CAN controller reports bus-off (the
// controller raises kBusOff and holds, as for a CAN failure) and refuses to send, and the drive holds
// (brake on, no command) at once. The counters go back with every reply.
#pragma once

#include <cstddef>
#include <cstdint>

#include "hal/cable_sensors.h"
#include "hal/can.h"
#include "hal/clock.h"
#include "hal/drum_actuator.h"
#include "pil_link/link_endpoint.h"
#include "pil_link/link_messages.h"

namespace cdpr::pil_link {

class PilBoard;

class LinkClock final : public hal::Clock {
 private:
  friend class PilBoard;
  std::int64_t DoNowNs() const override { return now_ns_; }
  std::int64_t now_ns_ = 0;
};

class LinkCan final : public hal::Can {
 public:
  static constexpr std::size_t kMaxFilters = 8;

 private:
  friend class PilBoard;
  hal::Status DoSend(const hal::CanFrame& frame) override;
  hal::Status DoReceive(hal::CanFrame& frame) override;
  // Pending means Receive would return it: frames the filters refuse are passed over first.
  hal::Status DoPoll(std::int64_t) override;
  hal::Status DoSetFilters(const hal::CanFilter* filters, std::size_t count) override;
  hal::CanBusStatus DoGetBusStatus() const override;
  bool DoSupportsFd() const override { return false; }
  // Moves past the frames the filters refuse; true when one they accept is next.
  bool SkipFiltered();

  FrameBatch rx_;  // this tick's frames (acceptance-filtered when taken)
  std::size_t next_rx_ = 0;
  FrameBatch* tx_ = nullptr;  // the reply being built
  hal::CanFilter filters_[kMaxFilters] = {};
  std::size_t filter_count_ = 0;
  hal::CanBusState bus_state_ = hal::CanBusState::kErrorActive;
  bool link_fault_ = false;
  std::uint32_t rx_frames_ = 0;
  std::uint32_t tx_frames_ = 0;
  std::uint32_t tx_dropped_ = 0;
};

class LinkDrum final : public hal::DrumActuator {
 private:
  friend class PilBoard;
  hal::Status DoEnable(bool enabled) override;
  hal::Status DoSetBrake(bool engaged) override;
  hal::Status DoCommandTorque(float torque_nm) override;
  hal::Status DoCommandVelocity(float velocity_rad_per_s) override;
  hal::DrumActuatorStatus DoGetStatus() const override;
  hal::Status Command(hal::DrumCommandMode mode, float value, float limit);

  hal::DrumActuatorStatus status_;  // limits and drive fault from the tick, the rest from the commands
  float command_ = 0.0f;
};

class LinkEncoder final : public hal::DrumEncoder {
 private:
  friend class PilBoard;
  hal::Status DoRead(hal::EncoderReading& reading) override;
  hal::Status status_ = hal::Status::kUnavailable;
  hal::EncoderReading reading_{};
};

// The simulator sends each sample once (kUnavailable on the ticks between samples), so Read() is as fresh
// as the tick.
class LinkTensionSensor final : public hal::TensionSensor {
 private:
  friend class PilBoard;
  hal::Status DoRead(hal::TensionReading& reading) override;
  hal::Status status_ = hal::Status::kUnavailable;
  hal::TensionReading reading_{};
};

class LinkSlopeSensor final : public hal::SlopeSensor {
 private:
  friend class PilBoard;
  hal::Status DoRead(hal::SlopeReading& reading) override;
  hal::Status status_ = hal::Status::kUnavailable;
  hal::SlopeReading reading_{};
};

class PilBoard {
 public:
  explicit PilBoard(LinkTransport& transport) : link_(transport) {}

  hal::Clock& clock() { return clock_; }
  hal::Can& can() { return can_; }
  hal::DrumActuator& drum() { return drum_; }
  hal::DrumEncoder& encoder() { return encoder_; }
  hal::TensionSensor& tension() { return tension_; }
  hal::SlopeSensor& slope() { return slope_; }

  // Waits for the simulator's start message. false: the link ended, or its first frame was not a good
  // start message (counted).
  [[nodiscard]] bool WaitStart(StartMessage& start);
  [[nodiscard]] bool SendReady(const ReadyMessage& ready);

  // Set once the controller knows its period: the time of each tick after the first must be one period on.
  void set_control_period_ns(std::int64_t period_ns) { period_ns_ = period_ns; }

  enum class Tick : std::uint8_t {
    kStep,   // a good tick: the HAL devices hold its inputs; step the controller once
    kBad,    // a bad frame or tick (counted, link fault latched): reply without stepping
    kStop,   // the simulator ended the run
    kEnded,  // the transport ended
  };
  Tick WaitTick();

  // Starts the reply to the last tick: the frames the controller sends until SendReply go into it.
  TickReplyMessage& BeginReply();
  // Adds the drive's state, the link counters and the answered sequence number and sends the reply.
  [[nodiscard]] bool SendReply();

  const LinkCounters& counters() const { return counters_; }
  bool link_fault() const { return can_.link_fault_; }

 private:
  void LatchFault();
  bool Apply(const TickMessage& tick);

  LinkEndpoint link_;
  LinkClock clock_;
  LinkCan can_;
  LinkDrum drum_;
  LinkEncoder encoder_;
  LinkTensionSensor tension_;
  LinkSlopeSensor slope_;
  LinkCounters counters_;
  TickMessage tick_;
  TickReplyMessage reply_;
  std::uint8_t payload_[kMaxPayload] = {};
  std::uint32_t answering_ = 0;
  std::int64_t period_ns_ = 0;
  bool have_time_ = false;
};

}  // namespace cdpr::pil_link
