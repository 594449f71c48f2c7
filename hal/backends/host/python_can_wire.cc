#include "hal/host/python_can_wire.h"

#include <cstring>
#include <string_view>

namespace cdpr::hal::host {
namespace {

class Writer {
 public:
  explicit Writer(std::uint8_t* out) : out_(out) {}
  void Byte(std::uint8_t b) { out_[n_++] = b; }
  void Str(std::string_view s) {  // every key is shorter than 32: fixstr
    Byte(static_cast<std::uint8_t>(0xA0 | s.size()));
    for (char c : s) Byte(static_cast<std::uint8_t>(c));
  }
  void Bool(bool b) { Byte(b ? 0xC3 : 0xC2); }
  void Uint(std::uint64_t v) {  // msgpack-python's choice: the smallest form
    if (v < 0x80) {
      Byte(static_cast<std::uint8_t>(v));
    } else if (v <= 0xFF) {
      Byte(0xCC);
      Byte(static_cast<std::uint8_t>(v));
    } else if (v <= 0xFFFF) {
      Byte(0xCD);
      BigEndian(v, 2);
    } else {
      Byte(0xCE);
      BigEndian(v, 4);
    }
  }
  void Float64(double d) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &d, sizeof bits);
    Byte(0xCB);
    BigEndian(bits, 8);
  }
  void Bin(const std::uint8_t* data, std::size_t size) {
    Byte(0xC4);
    Byte(static_cast<std::uint8_t>(size));
    for (std::size_t i = 0; i < size; ++i) Byte(data[i]);
  }
  std::size_t size() const { return n_; }

 private:
  void BigEndian(std::uint64_t v, int bytes) {
    for (int i = bytes - 1; i >= 0; --i) Byte(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  std::uint8_t* out_;
  std::size_t n_ = 0;
};

class Reader {
 public:
  Reader(const std::uint8_t* data, std::size_t size) : p_(data), end_(data + size) {}
  bool Byte(std::uint8_t& b) {
    if (p_ >= end_) return false;
    b = *p_++;
    return true;
  }
  bool BigEndian(int bytes, std::uint64_t& v) {
    if (end_ - p_ < bytes) return false;
    v = 0;
    for (int i = 0; i < bytes; ++i) v = (v << 8) | *p_++;
    return true;
  }
  bool Bytes(std::size_t n, const std::uint8_t*& at) {
    if (static_cast<std::size_t>(end_ - p_) < n) return false;
    at = p_;
    p_ += n;
    return true;
  }
  bool AtEnd() const { return p_ == end_; }

 private:
  const std::uint8_t* p_;
  const std::uint8_t* end_;
};

// One msgpack value of the kinds python-can's dict holds.
struct Value {
  enum Kind { kNil, kBool, kInt, kFloat, kStr, kBin } kind = kNil;
  bool b = false;
  std::int64_t i = 0;
  double f = 0.0;
  const std::uint8_t* bytes = nullptr;
  std::size_t size = 0;
};

bool ReadValue(Reader& r, Value& v) {
  std::uint8_t tag = 0;
  if (!r.Byte(tag)) return false;
  std::uint64_t u = 0;
  if (tag <= 0x7F) {
    v.kind = Value::kInt;
    v.i = tag;
    return true;
  }
  if (tag >= 0xE0) {
    v.kind = Value::kInt;
    v.i = static_cast<std::int64_t>(tag) - 0x100;  // negative fixint: 0xE0..0xFF is -32..-1
    return true;
  }
  if ((tag & 0xE0) == 0xA0) {
    v.kind = Value::kStr;
    v.size = tag & 0x1F;
    return r.Bytes(v.size, v.bytes);
  }
  switch (tag) {
    case 0xC0: v.kind = Value::kNil; return true;
    case 0xC2:
      v.kind = Value::kBool;
      v.b = false;
      return true;
    case 0xC3:
      v.kind = Value::kBool;
      v.b = true;
      return true;
    case 0xCC:
    case 0xCD:
    case 0xCE:
    case 0xCF: {
      const int n = 1 << (tag - 0xCC);
      if (!r.BigEndian(n, u)) return false;
      v.kind = Value::kInt;
      v.i = static_cast<std::int64_t>(u);
      return u <= 0x7FFFFFFFFFFFFFFFull;
    }
    case 0xD0:
    case 0xD1:
    case 0xD2:
    case 0xD3: {
      const int n = 1 << (tag - 0xD0);
      if (!r.BigEndian(n, u)) return false;
      v.kind = Value::kInt;
      const int shift = 64 - 8 * n;
      v.i = static_cast<std::int64_t>(u << shift) >> shift;
      return true;
    }
    case 0xCA: {
      if (!r.BigEndian(4, u)) return false;
      const std::uint32_t b32 = static_cast<std::uint32_t>(u);
      float f = 0.0f;
      std::memcpy(&f, &b32, sizeof f);
      v.kind = Value::kFloat;
      v.f = f;
      return true;
    }
    case 0xCB: {
      if (!r.BigEndian(8, u)) return false;
      v.kind = Value::kFloat;
      std::memcpy(&v.f, &u, sizeof v.f);
      return true;
    }
    case 0xC4:
    case 0xC5:
    case 0xD9:
    case 0xDA: {
      const bool bin = tag == 0xC4 || tag == 0xC5;
      const int n = (tag == 0xC4 || tag == 0xD9) ? 1 : 2;
      if (!r.BigEndian(n, u)) return false;
      v.kind = bin ? Value::kBin : Value::kStr;
      v.size = static_cast<std::size_t>(u);
      return r.Bytes(v.size, v.bytes);
    }
    default: return false;
  }
}

bool Fail(std::string* reason, const char* why) {
  if (reason != nullptr) *reason = why;
  return false;
}

}  // namespace

std::size_t EncodePythonCan(const CanFrame& frame, double timestamp_s, std::uint8_t (&out)[kMaxPythonCanDatagram]) {
  Writer w(out);
  w.Byte(0x8B);  // fixmap of 11 entries
  w.Str("timestamp");
  w.Float64(timestamp_s);
  w.Str("arbitration_id");
  w.Uint(frame.id);
  w.Str("is_extended_id");
  w.Bool(frame.extended);
  w.Str("is_remote_frame");
  w.Bool(frame.remote);
  w.Str("is_error_frame");
  w.Bool(false);
  w.Str("channel");
  w.Byte(0xC0);
  w.Str("dlc");
  w.Uint(frame.size);
  w.Str("data");
  w.Bin(frame.data.data(), frame.remote ? 0 : frame.size);
  w.Str("is_fd");
  w.Bool(frame.fd);
  w.Str("bitrate_switch");
  w.Bool(frame.bitrate_switch);
  w.Str("error_state_indicator");
  w.Bool(frame.error_state_indicator);
  return w.size();
}

bool DecodePythonCan(const std::uint8_t* datagram, std::size_t size, CanFrame& frame, double& timestamp_s,
                     std::string* reason) {
  Reader r(datagram, size);
  std::uint8_t tag = 0;
  if (!r.Byte(tag)) return Fail(reason, "empty datagram");
  std::size_t entries = 0;
  if ((tag & 0xF0) == 0x80) {
    entries = tag & 0x0F;
  } else if (tag == 0xDE) {
    std::uint64_t n = 0;
    if (!r.BigEndian(2, n)) return Fail(reason, "truncated map");
    entries = static_cast<std::size_t>(n);
  } else {
    return Fail(reason, "not a msgpack map");
  }
  CanFrame f;
  f.extended = true;  // python-can's default when is_extended_id is missing
  double ts = 0.0;
  bool error_frame = false;
  bool have_id = false;
  bool have_dlc = false;
  std::int64_t dlc = 0;
  const std::uint8_t* data = nullptr;
  std::size_t data_size = 0;
  for (std::size_t e = 0; e < entries; ++e) {
    Value key;
    Value v;
    if (!ReadValue(r, key) || key.kind != Value::kStr) return Fail(reason, "map key is not a string");
    if (!ReadValue(r, v)) return Fail(reason, "truncated or unsupported msgpack value");
    const std::string_view k(reinterpret_cast<const char*>(key.bytes), key.size);
    auto boolean = [&](bool& out) {
      if (v.kind == Value::kBool) out = v.b;
      else if (v.kind == Value::kInt) out = v.i != 0;
      else return false;
      return true;
    };
    if (k == "timestamp") {
      if (v.kind == Value::kFloat) ts = v.f;
      else if (v.kind == Value::kInt) ts = static_cast<double>(v.i);
      else return Fail(reason, "timestamp is not a number");
    } else if (k == "arbitration_id") {
      if (v.kind != Value::kInt || v.i < 0 || v.i > kMaxExtendedId) return Fail(reason, "bad arbitration_id");
      f.id = static_cast<std::uint32_t>(v.i);
      have_id = true;
    } else if (k == "is_extended_id") {
      if (!boolean(f.extended)) return Fail(reason, "is_extended_id is not a bool");
    } else if (k == "is_remote_frame") {
      if (!boolean(f.remote)) return Fail(reason, "is_remote_frame is not a bool");
    } else if (k == "is_error_frame") {
      if (!boolean(error_frame)) return Fail(reason, "is_error_frame is not a bool");
    } else if (k == "channel") {
      if (v.kind != Value::kNil && v.kind != Value::kStr && v.kind != Value::kInt) return Fail(reason, "bad channel");
    } else if (k == "dlc") {
      if (v.kind != Value::kInt) return Fail(reason, "dlc is not an integer");
      dlc = v.i;
      have_dlc = true;
    } else if (k == "data") {
      if (v.kind != Value::kBin && v.kind != Value::kNil) return Fail(reason, "data is not bin");
      data = v.bytes;
      data_size = v.kind == Value::kBin ? v.size : 0;
    } else if (k == "is_fd") {
      if (!boolean(f.fd)) return Fail(reason, "is_fd is not a bool");
    } else if (k == "bitrate_switch") {
      if (!boolean(f.bitrate_switch)) return Fail(reason, "bitrate_switch is not a bool");
    } else if (k == "error_state_indicator") {
      if (!boolean(f.error_state_indicator)) return Fail(reason, "error_state_indicator is not a bool");
    } else {
      return Fail(reason, "unknown key");
    }
  }
  if (!r.AtEnd()) return Fail(reason, "trailing bytes after the map");
  if (error_frame) return Fail(reason, "error frame");
  if (!have_id) return Fail(reason, "no arbitration_id");
  if (data_size > kMaxFdDataBytes) return Fail(reason, "more than 64 data bytes");
  if (have_dlc && !f.remote && static_cast<std::size_t>(dlc) != data_size) return Fail(reason, "dlc != len(data)");
  if (!f.extended && f.id > kMaxStandardId) return Fail(reason, "standard id >= 0x800");
  f.size = static_cast<std::uint8_t>(f.remote && have_dlc ? dlc : static_cast<std::int64_t>(data_size));
  if (data_size > 0) std::memcpy(f.data.data(), data, data_size);
  if (!IsWellFormed(f)) return Fail(reason, "not a valid CAN frame (size or flags)");
  frame = f;
  timestamp_s = ts;
  return true;
}

}  // namespace cdpr::hal::host
