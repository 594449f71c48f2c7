// Whether a held platform has come to rest, from the winches' fed-back tensions alone: a platform braked in
// motion swings on its cables (a pendulum of 0.5-2 Hz on CoGiRo, tens of newtons per millimetre), and a
// restart in that state would take a swinging instant for the held one. The fed-back horizontal tensions are
// averaged over blocks of `block_ns`; the platform is at rest once `steady_blocks` consecutive block means of
// every winch differ from the block before by at most `steady_n`. A block mean of 62 readings (250 ms at the
// 4 ms exchange) of a gauge with 10 N rms of noise varies by 1.3 N rms, so 5 N is 2.7 sigma of a difference;
// a swing shows in adjacent block means with about its amplitude, so the check passes below ~5 N of it.
#pragma once

#include <array>
#include <cstdint>

#include "protocol/frames.h"

namespace cdpr::coordinator {

struct RestCheckConfig {
  std::int64_t block_ns = 250'000'000;
  double steady_n = 5.0;
  int steady_blocks = 2;
};

class RestCheck {
 public:
  static constexpr int kMaxWinches = protocol::kWinchCount;

  explicit RestCheck(const RestCheckConfig& config) : config_(config) {}

  // Starts over (a winch went away, or the check is not wanted now).
  void Reset();
  // One exchange's feedback of `count` winches at `now_ns`; true once the platform is at rest.
  bool Add(std::int64_t now_ns, const protocol::WinchFeedback* feedback, int count);
  bool at_rest() const { return steady_ >= config_.steady_blocks; }
  // The last complete block's mean horizontal tension of winch `index` (0-based): the held platform's.
  double mean_horizontal_tension_n(int index) const { return previous_mean_n_[static_cast<std::size_t>(index)]; }

 private:
  void CloseBlock();

  RestCheckConfig config_;
  std::int64_t block_start_ns_ = -1;  // < 0: no block open
  int count_ = 0;
  int samples_ = 0;
  int blocks_ = 0;  // complete blocks since the reset
  int steady_ = 0;  // consecutive steady comparisons
  std::array<double, kMaxWinches> sum_n_{};
  std::array<double, kMaxWinches> previous_mean_n_{};
};

}  // namespace cdpr::coordinator
