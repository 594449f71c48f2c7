// What every fuzz target shares: reading typed values off libFuzzer's byte string (zeros once it runs out,
// so every input is a complete case) and a property check that aborts with the line, so that libFuzzer
// saves the input as a crash.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace cdpr::fuzz {

class FuzzInput {
 public:
  FuzzInput(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  template <typename T>
  T Take() {
    T value{};
    if (size_ >= sizeof(T)) {
      std::memcpy(&value, data_, sizeof(T));
      data_ += sizeof(T);
      size_ -= sizeof(T);
    } else {
      size_ = 0;
    }
    return value;
  }
  std::size_t remaining() const { return size_; }
  const std::uint8_t* data() const { return data_; }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
};

[[noreturn]] inline void PropertyViolated(const char* file, int line, const char* what) {
  std::fprintf(stderr, "%s:%d: property violated: %s\n", file, line, what);
  std::abort();
}

}  // namespace cdpr::fuzz

#define CDPR_FUZZ_REQUIRE(property) \
  ((property) ? (void)0 : ::cdpr::fuzz::PropertyViolated(__FILE__, __LINE__, #property))
