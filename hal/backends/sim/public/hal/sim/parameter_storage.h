// Parameter storage in RAM: a fixed table with a staged and a committed copy, so values survive (a simulated
// power cycle) only after Commit(), and a failing medium can be injected. The simulated winch's flash;
// hal/testing's FakeParameterStorage is this class.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "hal/parameter_storage.h"

namespace cdpr::hal::sim {

template <std::size_t kCapacity = 64>
class RamParameterStorage final : public ParameterStorage {
 public:
  struct Entry {
    std::uint16_t key = 0;
    float value = 0.0f;
    bool used = false;
  };
  void SetCommitResult(Status status) { commit_result_ = status; }
  // What survives a power cycle: the staged writes are dropped.
  void PowerCycle() { staged_ = committed_; }
  std::uint32_t commit_count() const { return commit_count_; }

 private:
  using Table = std::array<Entry, kCapacity>;
  static const Entry* Find(const Table& table, std::uint16_t key) {
    for (const Entry& e : table) {
      if (e.used && e.key == key) return &e;
    }
    return nullptr;
  }
  Status DoRead(std::uint16_t key, float& value) const override {
    const Entry* e = Find(staged_, key);
    if (e == nullptr) return Status::kNotFound;
    value = e->value;
    return Status::kOk;
  }
  Status DoWrite(std::uint16_t key, float value) override {
    for (Entry& e : staged_) {
      if (e.used && e.key == key) {
        e.value = value;
        return Status::kOk;
      }
    }
    for (Entry& e : staged_) {
      if (!e.used) {
        e = Entry{key, value, true};
        return Status::kOk;
      }
    }
    return Status::kResourceExhausted;
  }
  Status DoCommit() override {
    if (commit_result_ != Status::kOk) return commit_result_;
    committed_ = staged_;
    ++commit_count_;
    return Status::kOk;
  }

  Table staged_{};
  Table committed_{};
  Status commit_result_ = Status::kOk;
  std::uint32_t commit_count_ = 0;
};

}  // namespace cdpr::hal::sim
