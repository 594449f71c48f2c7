// Non-volatile parameters: a fixed-capacity map from 16-bit keys to float32 values, the same keys and value
// type as the protocol's parameter read/write frames. Writes are staged until Commit() makes them persistent
// (one flash erase-write per commit, not one per parameter).
#pragma once

#include <cstdint>

#include "hal/finite.h"
#include "hal/status.h"

namespace cdpr::hal {

class ParameterStorage {
 public:
  // kNotFound when the key has never been written; kDataLoss when the stored copy is corrupt.
  Status Read(std::uint16_t key, float& value) const { return DoRead(key, value); }
  // kResourceExhausted when the store is full, kInvalidArgument for a non-finite value.
  Status Write(std::uint16_t key, float value) {
    if (!IsFinite(value)) return Status::kInvalidArgument;
    return DoWrite(key, value);
  }
  // Makes every staged write persistent. kInternal when the medium failed (the old copy is kept).
  Status Commit() { return DoCommit(); }

 protected:
  // Never deleted through the interface (no heap): non-virtual, so no vtable references operator delete.
  ~ParameterStorage() = default;

 private:
  virtual Status DoRead(std::uint16_t key, float& value) const = 0;
  virtual Status DoWrite(std::uint16_t key, float value) = 0;
  virtual Status DoCommit() = 0;
};

}  // namespace cdpr::hal
