#include "coordinator/rest_check.h"

#include <cmath>

namespace cdpr::coordinator {

void RestCheck::Reset() {
  block_start_ns_ = -1;
  samples_ = blocks_ = steady_ = 0;
  sum_n_.fill(0);
}

bool RestCheck::Add(std::int64_t now_ns, const protocol::WinchFeedback* feedback, int count) {
  if (count < 1 || count > kMaxWinches || (blocks_ > 0 && count != count_)) {
    Reset();
    return false;
  }
  count_ = count;
  // A block is [start, start + block_ns): the first reading at or after its end closes it and opens the next.
  if (block_start_ns_ >= 0 && now_ns - block_start_ns_ >= config_.block_ns) CloseBlock();
  if (block_start_ns_ < 0) block_start_ns_ = now_ns;
  for (int i = 0; i < count; ++i) {
    const protocol::WinchFeedback& f = feedback[i];
    sum_n_[static_cast<std::size_t>(i)] +=
        static_cast<double>(f.tension_n) * std::cos(static_cast<double>(f.slope_rad));
  }
  ++samples_;
  return at_rest();
}

void RestCheck::CloseBlock() {
  bool steady = true;
  for (int i = 0; i < count_; ++i) {
    const std::size_t c = static_cast<std::size_t>(i);
    const double mean = sum_n_[c] / samples_;
    steady = steady && blocks_ > 0 && std::fabs(mean - previous_mean_n_[c]) <= config_.steady_n;
    previous_mean_n_[c] = mean;
  }
  ++blocks_;
  steady_ = steady ? steady_ + 1 : 0;
  block_start_ns_ = -1;
  samples_ = 0;
  sum_n_.fill(0);
}

}  // namespace cdpr::coordinator
