#include "pil_link/link_messages.h"

namespace cdpr::pil_link {
namespace {

constexpr std::uint8_t kExtended = 1u << 0;
constexpr std::uint8_t kFd = 1u << 1;
constexpr std::uint8_t kBitrateSwitch = 1u << 2;
constexpr std::uint8_t kErrorState = 1u << 3;
constexpr std::uint8_t kRemote = 1u << 4;
constexpr std::uint8_t kKnownFlags = kExtended | kFd | kBitrateSwitch | kErrorState | kRemote;
constexpr std::uint8_t kLastStatus = static_cast<std::uint8_t>(hal::Status::kInternal);
constexpr std::uint8_t kLastBusState = static_cast<std::uint8_t>(hal::CanBusState::kStopped);

void PutBatch(const FrameBatch& b, PayloadWriter& w) {
  w.U8(b.count);
  for (std::size_t i = 0; i < b.count && i < kMaxFramesPerTick; ++i) {
    const hal::CanFrame& f = b.frames[i];
    w.U32(f.id);
    w.U8(static_cast<std::uint8_t>((f.extended ? kExtended : 0) | (f.fd ? kFd : 0) |
                                   (f.bitrate_switch ? kBitrateSwitch : 0) |
                                   (f.error_state_indicator ? kErrorState : 0) | (f.remote ? kRemote : 0)));
    w.U8(f.size);
    w.I64(f.timestamp_ns);
    w.Bytes(f.data.data(), f.size <= hal::kMaxFdDataBytes ? f.size : 0);
  }
  if (b.count > kMaxFramesPerTick) w.Bytes(nullptr, kMaxPayload + 1);  // forces !ok()
}

bool GetBatch(PayloadReader& r, FrameBatch& b) {
  b.count = r.U8();
  if (b.count > kMaxFramesPerTick) return false;
  for (std::size_t i = 0; i < b.count; ++i) {
    hal::CanFrame& f = b.frames[i];
    f.id = r.U32();
    const std::uint8_t flags = r.U8();
    f.size = r.U8();
    f.timestamp_ns = r.I64();
    if ((flags & ~kKnownFlags) != 0 || f.size > hal::kMaxFdDataBytes) return false;
    f.extended = (flags & kExtended) != 0;
    f.fd = (flags & kFd) != 0;
    f.bitrate_switch = (flags & kBitrateSwitch) != 0;
    f.error_state_indicator = (flags & kErrorState) != 0;
    f.remote = (flags & kRemote) != 0;
    r.Bytes(f.data.data(), f.size);
    if (!r.ok() || !hal::IsWellFormed(f)) return false;
  }
  return r.ok();
}

bool GetStatus(PayloadReader& r, hal::Status& s) {
  const std::uint8_t v = r.U8();
  s = static_cast<hal::Status>(v);
  return v <= kLastStatus;
}

bool GetBool(PayloadReader& r, bool& b) {
  const std::uint8_t v = r.U8();
  b = v != 0;
  return v <= 1;
}

bool Done(const PayloadReader& r, bool fields_ok) { return fields_ok && r.ok() && r.remaining() == 0; }

void PutCounters(const LinkCounters& c, PayloadWriter& w) {
  w.U32(c.bad_magic);
  w.U32(c.bad_version);
  w.U32(c.bad_length);
  w.U32(c.bad_checksum);
  w.U32(c.out_of_sequence);
  w.U32(c.malformed);
  w.U32(c.time_gaps);
}

void GetCounters(PayloadReader& r, LinkCounters& c) {
  c.bad_magic = r.U32();
  c.bad_version = r.U32();
  c.bad_length = r.U32();
  c.bad_checksum = r.U32();
  c.out_of_sequence = r.U32();
  c.malformed = r.U32();
  c.time_gaps = r.U32();
}

}  // namespace

std::size_t Encode(const StartMessage& m, std::uint8_t* out, std::size_t capacity) {
  PayloadWriter w(out, capacity);
  if (m.count > kMaxParameters) return 0;
  w.U16(m.count);
  for (std::size_t i = 0; i < m.count; ++i) {
    w.U16(m.parameters[i].key);
    w.F32(m.parameters[i].value);
  }
  return w.ok() ? w.size() : 0;
}

bool Decode(const std::uint8_t* data, std::size_t size, StartMessage& m) {
  PayloadReader r(data, size);
  m.count = r.U16();
  if (m.count > kMaxParameters) return false;
  for (std::size_t i = 0; i < m.count; ++i) {
    m.parameters[i].key = r.U16();
    m.parameters[i].value = r.F32();
  }
  return Done(r, true);
}

std::size_t Encode(const ReadyMessage& m, std::uint8_t* out, std::size_t capacity) {
  PayloadWriter w(out, capacity);
  w.U8(m.node_id);
  w.U16(m.applied);
  w.U16(m.unknown);
  return w.ok() ? w.size() : 0;
}

bool Decode(const std::uint8_t* data, std::size_t size, ReadyMessage& m) {
  PayloadReader r(data, size);
  m.node_id = r.U8();
  m.applied = r.U16();
  m.unknown = r.U16();
  return Done(r, true);
}

std::size_t Encode(const TickMessage& m, std::uint8_t* out, std::size_t capacity) {
  PayloadWriter w(out, capacity);
  w.I64(m.time_ns);
  w.U8(static_cast<std::uint8_t>(m.encoder_status));
  w.I64(m.encoder.counts);
  w.I64(m.encoder.timestamp_ns);
  w.U8(static_cast<std::uint8_t>(m.tension_status));
  w.F32(m.tension.tension_n);
  w.I64(m.tension.timestamp_ns);
  w.U8(static_cast<std::uint8_t>(m.slope_status));
  w.F32(m.slope.slope_rad);
  w.I64(m.slope.timestamp_ns);
  w.U8(m.drive_fault ? 1 : 0);
  w.F32(m.torque_limit_nm);
  w.F32(m.velocity_limit_rad_per_s);
  w.U8(static_cast<std::uint8_t>(m.bus_state));
  PutBatch(m.received, w);
  return w.ok() ? w.size() : 0;
}

bool Decode(const std::uint8_t* data, std::size_t size, TickMessage& m) {
  PayloadReader r(data, size);
  bool ok = true;
  m.time_ns = r.I64();
  ok &= GetStatus(r, m.encoder_status);
  m.encoder.counts = r.I64();
  m.encoder.timestamp_ns = r.I64();
  ok &= GetStatus(r, m.tension_status);
  m.tension.tension_n = r.F32();
  m.tension.timestamp_ns = r.I64();
  ok &= GetStatus(r, m.slope_status);
  m.slope.slope_rad = r.F32();
  m.slope.timestamp_ns = r.I64();
  ok &= GetBool(r, m.drive_fault);
  m.torque_limit_nm = r.F32();
  m.velocity_limit_rad_per_s = r.F32();
  const std::uint8_t bus = r.U8();
  ok &= bus <= kLastBusState;
  m.bus_state = static_cast<hal::CanBusState>(bus);
  ok &= GetBatch(r, m.received);
  return Done(r, ok);
}

std::size_t Encode(const TickReplyMessage& m, std::uint8_t* out, std::size_t capacity) {
  PayloadWriter w(out, capacity);
  w.U32(m.answers_sequence);
  w.U8(m.stepped ? 1 : 0);
  w.U8(m.enabled ? 1 : 0);
  w.U8(m.brake_engaged ? 1 : 0);
  w.U8(static_cast<std::uint8_t>(m.mode));
  w.F32(m.command);
  w.U8(m.state);
  w.U8(m.fault);
  w.F32(m.target_length_m);
  w.F32(m.reference_length_m);
  w.F32(m.drum_velocity_rad_per_s);
  w.F32(m.nu);
  w.F32(m.eta);
  w.U32(m.deadline_misses);
  w.U32(m.step_instructions);
  PutCounters(m.link, w);
  PutBatch(m.sent, w);
  return w.ok() ? w.size() : 0;
}

bool Decode(const std::uint8_t* data, std::size_t size, TickReplyMessage& m) {
  PayloadReader r(data, size);
  bool ok = true;
  m.answers_sequence = r.U32();
  ok &= GetBool(r, m.stepped);
  ok &= GetBool(r, m.enabled);
  ok &= GetBool(r, m.brake_engaged);
  const std::uint8_t mode = r.U8();
  ok &= mode <= static_cast<std::uint8_t>(hal::DrumCommandMode::kVelocity);
  m.mode = static_cast<hal::DrumCommandMode>(mode);
  m.command = r.F32();
  m.state = r.U8();
  m.fault = r.U8();
  m.target_length_m = r.F32();
  m.reference_length_m = r.F32();
  m.drum_velocity_rad_per_s = r.F32();
  m.nu = r.F32();
  m.eta = r.F32();
  m.deadline_misses = r.U32();
  m.step_instructions = r.U32();
  GetCounters(r, m.link);
  ok &= GetBatch(r, m.sent);
  return Done(r, ok);
}

}  // namespace cdpr::pil_link
