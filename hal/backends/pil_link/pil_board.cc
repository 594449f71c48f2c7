#include "pil_link/pil_board.h"

namespace cdpr::pil_link {

hal::Status LinkCan::DoSend(const hal::CanFrame& frame) {
  if (link_fault_ || bus_state_ == hal::CanBusState::kBusOff) return hal::Status::kFailedPrecondition;
  if (tx_ == nullptr || tx_->count >= kMaxFramesPerTick) {
    ++tx_dropped_;
    return hal::Status::kResourceExhausted;
  }
  tx_->frames[tx_->count++] = frame;
  ++tx_frames_;
  return hal::Status::kOk;
}

bool LinkCan::SkipFiltered() {
  while (next_rx_ < rx_.count && !hal::FilterAccepts(filters_, filter_count_, rx_.frames[next_rx_])) ++next_rx_;
  return next_rx_ < rx_.count;
}

hal::Status LinkCan::DoReceive(hal::CanFrame& frame) {
  if (!SkipFiltered()) return hal::Status::kUnavailable;
  frame = rx_.frames[next_rx_++];
  ++rx_frames_;
  return hal::Status::kOk;
}

hal::Status LinkCan::DoPoll(std::int64_t) { return SkipFiltered() ? hal::Status::kOk : hal::Status::kDeadlineExceeded; }

hal::Status LinkCan::DoSetFilters(const hal::CanFilter* filters, std::size_t count) {
  if (count > kMaxFilters) return hal::Status::kResourceExhausted;
  for (std::size_t i = 0; i < count; ++i) filters_[i] = filters[i];
  filter_count_ = count;
  return hal::Status::kOk;
}

hal::CanBusStatus LinkCan::DoGetBusStatus() const {
  hal::CanBusStatus s;
  s.state = link_fault_ ? hal::CanBusState::kBusOff : bus_state_;
  s.rx_frame_count = rx_frames_;
  s.tx_frame_count = tx_frames_;
  s.tx_dropped_count = tx_dropped_;
  return s;
}

hal::Status LinkDrum::DoEnable(bool enabled) {
  status_.enabled = enabled;
  if (!enabled) command_ = 0.0f;
  return hal::Status::kOk;
}

hal::Status LinkDrum::DoSetBrake(bool engaged) {
  status_.brake_engaged = engaged;
  if (engaged) command_ = 0.0f;
  return hal::Status::kOk;
}

// A drive with a speed or torque limit clamps the command to it and says so.
hal::Status LinkDrum::Command(hal::DrumCommandMode mode, float value, float limit) {
  if (!status_.enabled || status_.brake_engaged) return hal::Status::kFailedPrecondition;
  status_.mode = mode;
  const float clamped = value > limit ? limit : (value < -limit ? -limit : value);
  command_ = clamped;
  return clamped == value ? hal::Status::kOk : hal::Status::kOutOfRange;
}

hal::Status LinkDrum::DoCommandTorque(float torque_nm) {
  return Command(hal::DrumCommandMode::kTorque, torque_nm, status_.torque_limit_nm);
}

hal::Status LinkDrum::DoCommandVelocity(float velocity_rad_per_s) {
  return Command(hal::DrumCommandMode::kVelocity, velocity_rad_per_s, status_.velocity_limit_rad_per_s);
}

hal::DrumActuatorStatus LinkDrum::DoGetStatus() const { return status_; }

hal::Status LinkEncoder::DoRead(hal::EncoderReading& reading) {
  if (status_ == hal::Status::kOk) reading = reading_;
  return status_;
}

hal::Status LinkTensionSensor::DoRead(hal::TensionReading& reading) {
  if (status_ == hal::Status::kOk) reading = reading_;
  return status_;
}

hal::Status LinkSlopeSensor::DoRead(hal::SlopeReading& reading) {
  if (status_ == hal::Status::kOk) reading = reading_;
  return status_;
}

void PilBoard::LatchFault() {
  can_.link_fault_ = true;
  // The drive loses its controller's link: it holds at once, before the controller's next cycle.
  drum_.status_.brake_engaged = true;
  drum_.command_ = 0.0f;
}

bool PilBoard::WaitStart(StartMessage& start) {
  const DecodeResult r = link_.Receive();
  if (r != DecodeResult::kFrame) return false;
  answering_ = link_.frame().sequence;
  if (!link_.in_sequence() || link_.frame().type != MessageType::kStart) return false;
  return Decode(link_.frame().payload, link_.frame().payload_size, start);
}

bool PilBoard::SendReady(const ReadyMessage& ready) {
  const std::size_t n = Encode(ready, payload_, sizeof payload_);
  return n > 0 && link_.Send(MessageType::kReady, payload_, n);
}

bool PilBoard::Apply(const TickMessage& tick) {
  if (have_time_ && period_ns_ > 0 && tick.time_ns != clock_.now_ns_ + period_ns_) {
    ++counters_.time_gaps;
    return false;
  }
  if (!have_time_ && tick.time_ns < 0) {
    ++counters_.time_gaps;
    return false;
  }
  have_time_ = true;
  clock_.now_ns_ = tick.time_ns;
  encoder_.status_ = tick.encoder_status;
  encoder_.reading_ = tick.encoder;
  tension_.status_ = tick.tension_status;
  tension_.reading_ = tick.tension;
  slope_.status_ = tick.slope_status;
  slope_.reading_ = tick.slope;
  drum_.status_.drive_fault = tick.drive_fault;
  drum_.status_.torque_limit_nm = tick.torque_limit_nm;
  drum_.status_.velocity_limit_rad_per_s = tick.velocity_limit_rad_per_s;
  can_.bus_state_ = tick.bus_state;
  can_.rx_.count = tick.received.count;
  for (std::size_t i = 0; i < tick.received.count; ++i) can_.rx_.frames[i] = tick.received.frames[i];
  can_.next_rx_ = 0;
  return true;
}

PilBoard::Tick PilBoard::WaitTick() {
  can_.rx_.count = 0;
  can_.next_rx_ = 0;
  const DecodeResult r = link_.Receive();
  switch (r) {
    case DecodeResult::kNeedMore: return Tick::kEnded;
    case DecodeResult::kBadMagic: ++counters_.bad_magic; break;
    case DecodeResult::kBadVersion: ++counters_.bad_version; break;
    case DecodeResult::kBadLength: ++counters_.bad_length; break;
    case DecodeResult::kBadChecksum: ++counters_.bad_checksum; break;
    case DecodeResult::kFrame: break;
  }
  if (r != DecodeResult::kFrame) {
    LatchFault();
    return Tick::kBad;
  }
  const FrameView& f = link_.frame();
  answering_ = f.sequence;
  if (!link_.in_sequence()) {
    ++counters_.out_of_sequence;
    LatchFault();
    return Tick::kBad;
  }
  if (f.type == MessageType::kStop && f.payload_size == 0) return Tick::kStop;
  if (f.type != MessageType::kTick || !Decode(f.payload, f.payload_size, tick_)) {
    ++counters_.malformed;
    LatchFault();
    return Tick::kBad;
  }
  if (!Apply(tick_)) {
    LatchFault();
    return Tick::kBad;
  }
  return Tick::kStep;
}

TickReplyMessage& PilBoard::BeginReply() {
  reply_.sent.count = 0;
  can_.tx_ = &reply_.sent;
  return reply_;
}

bool PilBoard::SendReply() {
  can_.tx_ = nullptr;
  reply_.answers_sequence = answering_;
  reply_.enabled = drum_.status_.enabled;
  reply_.brake_engaged = drum_.status_.brake_engaged;
  reply_.mode = drum_.status_.mode;
  reply_.command = drum_.command_;
  reply_.link = counters_;
  const std::size_t n = Encode(reply_, payload_, sizeof payload_);
  return n > 0 && link_.Send(MessageType::kTickReply, payload_, n);
}

}  // namespace cdpr::pil_link
