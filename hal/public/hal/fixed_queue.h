// A first-in first-out queue of at most kCapacity values, the storage inside the object (ETL-style: no
// heap, the capacity in the type). Push refuses when full; what to do about that (drop the newest, count an
// overflow) is the owner's. Values go in and out through CopyPolicy::Copy(from, to): assignment, unless the
// owner knows a cheaper copy (a CAN mailbox copies only the bytes a frame uses).
#pragma once

#include <array>
#include <cstddef>

namespace cdpr::hal {

struct AssignValue {
  template <typename T>
  static void Copy(const T& from, T& to) {
    to = from;
  }
};

template <typename T, std::size_t kCapacity, typename CopyPolicy = AssignValue>
class FixedQueue {
  static_assert(kCapacity > 0, "a queue holds at least one value");

 public:
  static constexpr std::size_t capacity() { return kCapacity; }

  [[nodiscard]] bool Push(const T& value) {
    if (count_ == kCapacity) return false;
    CopyPolicy::Copy(value, values_[(head_ + count_) % kCapacity]);
    ++count_;
    return true;
  }
  [[nodiscard]] bool Pop(T& value) {
    if (count_ == 0) return false;
    CopyPolicy::Copy(values_[head_], value);
    head_ = (head_ + 1) % kCapacity;
    --count_;
    return true;
  }
  // The i-th oldest value, i < size().
  const T& operator[](std::size_t i) const { return values_[(head_ + i) % kCapacity]; }
  std::size_t size() const { return count_; }
  bool empty() const { return count_ == 0; }
  bool full() const { return count_ == kCapacity; }
  void Clear() { head_ = count_ = 0; }

 private:
  std::array<T, kCapacity> values_{};
  std::size_t head_ = 0;
  std::size_t count_ = 0;
};

}  // namespace cdpr::hal
