#include <cstdint>

#include "winch/setpoint.h"

namespace cdpr::winch {

void SetpointInterpolator::Append(const Point& point) {
  if (count_ == kCapacity) {
    for (std::uint8_t i = 1; i < kCapacity; ++i) points_[i - 1] = points_[i];
    --count_;
  }
  points_[count_++] = point;
}

void SetpointInterpolator::Push(const CableSetpoint& setpoint, std::int64_t target_time_ns, std::int64_t now_ns) {
  if (count_ == 0) {
    // Nothing to ramp from: the first setpoint is held from now on (the length reference limits the
    // approach to it).
    Append(Point{now_ns, setpoint});
    if (target_time_ns > now_ns) Append(Point{target_time_ns, setpoint});
    return;
  }
  const bool stale = now_ns > points_[count_ - 1].time_ns;
  // Segments wholly in the past are done with (the value at now stays the same).
  while (count_ > 1 && points_[1].time_ns <= now_ns) {
    for (std::uint8_t i = 1; i < count_; ++i) points_[i - 1] = points_[i];
    --count_;
  }
  if (stale) {
    const CableSetpoint held = points_[count_ - 1].value;  // past the newest instant: held
    count_ = 0;
    Append(Point{now_ns, held});
  } else {
    std::uint8_t keep = count_;
    while (keep > 0 && points_[keep - 1].time_ns >= target_time_ns) --keep;
    if (keep == 0 || points_[keep - 1].time_ns < now_ns) {
      // The replaced points carried the current segment: restart it from the value at now (sampled
      // before they go; only here, the common case needs no sample).
      CableSetpoint held{};
      bool unused_stale = false;
      Sample(now_ns, held, unused_stale);
      count_ = keep;
      while (count_ > 0 && points_[count_ - 1].time_ns >= now_ns) --count_;
      Append(Point{now_ns, held});
    } else {
      count_ = keep;
    }
  }
  if (target_time_ns > points_[count_ - 1].time_ns) {
    Append(Point{target_time_ns, setpoint});
  } else {
    points_[count_ - 1].value = setpoint;  // target in the past: hold it from now
  }
}

}  // namespace cdpr::winch
