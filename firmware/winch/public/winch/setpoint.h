// This cable's target from the coordinator, and its interpolation to the control rate.
#pragma once

#include <array>
#include <cstdint>

namespace cdpr::winch {

// The coordinator's target for one instant: the unstrained length it computed for this cable and the
// horizontal force tbx its tension distribution planned (protocol::WinchSetpoint).
struct CableSetpoint {
  float unstrained_length_m = 0.0f;
  float planned_horizontal_force_n = 0.0f;
};

// Piecewise-linear interpolation through setpoints stamped with the instant they are for. A setpoint
// sent after Sync k is for t_(k+2): it arrives one to two exchange periods ahead of its time, so the
// winch interpolates between known points and never extrapolates. Past the newest instant it holds the
// newest setpoint. The target is continuous in time as long as each setpoint's instant is still ahead when
// it arrives; one for an instant already past is held from its arrival (the length reference then limits
// the step).
class SetpointInterpolator {
 public:
  // Forgets every setpoint (on entering operation: the first one received is then held, not ramped to).
  void Reset() { count_ = 0; }

  // A setpoint for `target_time_ns`, received at `now_ns`. Points at or after target_time_ns are
  // replaced (a coordinator that restarted its cycle counter); when now is past every point (late or lost
  // frames), the segment to the new point starts from the value held at now.
  void Push(const CableSetpoint& setpoint, std::int64_t target_time_ns, std::int64_t now_ns);

  // The target at `now_ns`; false when there is none since Reset. `stale` is set past the newest instant.
  // Inline: it runs every control cycle.
  bool Sample(std::int64_t now_ns, CableSetpoint& target, bool& stale) const;

 private:
  struct Point {
    std::int64_t time_ns;
    CableSetpoint value;
  };
  static constexpr std::uint8_t kCapacity = 4;  // 2 ahead + the current segment's start + one spare

  void Append(const Point& point);

  std::array<Point, kCapacity> points_{};  // time order, oldest first
  std::uint8_t count_ = 0;
};

namespace internal {
inline float Lerp(float a, float b, float f) { return a + (b - a) * f; }
}  // namespace internal

inline bool SetpointInterpolator::Sample(std::int64_t now_ns, CableSetpoint& target, bool& stale) const {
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
  target.unstrained_length_m = internal::Lerp(a.value.unstrained_length_m, b.value.unstrained_length_m, fraction);
  target.planned_horizontal_force_n =
      internal::Lerp(a.value.planned_horizontal_force_n, b.value.planned_horizontal_force_n, fraction);
  return true;
}

}  // namespace cdpr::winch
