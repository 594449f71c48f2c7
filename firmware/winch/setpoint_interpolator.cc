#include "winch/setpoint.h"

#include <cstdint>

namespace cdpr::winch {
namespace {

float Lerp(float a, float b, float f) { return a + (b - a) * f; }

}  // namespace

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
  CableSetpoint held{};
  bool stale = false;
  Sample(now_ns, held, stale);
  // Segments wholly in the past are done with.
  while (count_ > 1 && points_[1].time_ns <= now_ns) {
    for (std::uint8_t i = 1; i < count_; ++i) points_[i - 1] = points_[i];
    --count_;
  }
  if (stale) {
    count_ = 0;
    Append(Point{now_ns, held});
  } else {
    while (count_ > 0 && points_[count_ - 1].time_ns >= target_time_ns) --count_;
    if (count_ == 0 || points_[count_ - 1].time_ns < now_ns) {
      // The replaced points carried the current segment: restart it from the value at now.
      while (count_ > 0 && points_[count_ - 1].time_ns >= now_ns) --count_;
      Append(Point{now_ns, held});
    }
  }
  if (target_time_ns > points_[count_ - 1].time_ns) {
    Append(Point{target_time_ns, setpoint});
  } else {
    points_[count_ - 1].value = setpoint;  // target in the past: hold it from now
  }
}

bool SetpointInterpolator::Sample(std::int64_t now_ns, CableSetpoint& target, bool& stale) const {
  if (count_ == 0) return false;
  const Point& newest = points_[count_ - 1];
  stale = now_ns > newest.time_ns;
  if (now_ns >= newest.time_ns) {
    target = newest.value;
    return true;
  }
  if (now_ns <= points_[0].time_ns) {
    target = points_[0].value;
    return true;
  }
  std::uint8_t i = 1;
  while (points_[i].time_ns < now_ns) ++i;  // points_[i - 1].time < now <= points_[i].time
  const Point& a = points_[i - 1];
  const Point& b = points_[i];
  // Segments are a few exchange periods long: the int32 conversions are exact and cheap on the M4.
  const std::int64_t span_ns = b.time_ns - a.time_ns;
  const float fraction = span_ns <= INT32_MAX ? static_cast<float>(static_cast<std::int32_t>(now_ns - a.time_ns)) /
                                                    static_cast<float>(static_cast<std::int32_t>(span_ns))
                                              : static_cast<float>(now_ns - a.time_ns) / static_cast<float>(span_ns);
  target.unstrained_length_m = Lerp(a.value.unstrained_length_m, b.value.unstrained_length_m, fraction);
  target.planned_horizontal_force_n =
      Lerp(a.value.planned_horizontal_force_n, b.value.planned_horizontal_force_n, fraction);
  return true;
}

}  // namespace cdpr::winch
