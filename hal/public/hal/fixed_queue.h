// A first-in first-out queue of at most kCapacity values, the storage inside the object (ETL-style: no
// heap, the capacity in the type). Push refuses when full; what to do about that (drop the newest, count an
// overflow) is the owner's.
#pragma once

#include <array>
#include <cstddef>

namespace cdpr::hal {

template <typename T, std::size_t kCapacity>
class FixedQueue {
  static_assert(kCapacity > 0, "a queue holds at least one value");

 public:
  static constexpr std::size_t capacity() { return kCapacity; }

  [[nodiscard]] bool Push(const T& value) {
    if (count_ == kCapacity) return false;
    values_[(head_ + count_) % kCapacity] = value;
    ++count_;
    return true;
  }
  [[nodiscard]] bool Pop(T& value) {
    if (count_ == 0) return false;
    value = values_[head_];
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
