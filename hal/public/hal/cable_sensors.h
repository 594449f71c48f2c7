// The two sensors at a cable's exit point A (papers/000 Section IV): the tension magnitude |tau_A| and the
// slope of the cable leaving A in the cable's vertical plane. Together with the unstrained length they give
// the cable end through the forward model (firmware/cable/forward_model.h).
#pragma once

#include <cstdint>

#include "hal/status.h"

namespace cdpr::hal {

struct TensionReading {
  float tension_n = 0.0f;         // magnitude of the cable force at the exit point
  std::int64_t timestamp_ns = 0;  // sample time on the HAL clock
};

// Slope sign convention (the cable library's): the angle atan(dz/dx) of the cable leaving A, where x is
// horizontal in the cable's vertical plane pointing from A towards the platform and z is up. A cable hanging
// down from a high exit point has a negative slope. Always inside (-pi/2, pi/2).
struct SlopeReading {
  float slope_rad = 0.0f;
  std::int64_t timestamp_ns = 0;
};

// Read() returns the newest sample. kUnavailable when no sample has arrived yet, kDataLoss when the
// sensor reports a fault. A reading that comes back kOk may still be out of range or NaN (a broken
// gauge); checking it is the controller's job, not the driver's.
class TensionSensor {
 public:
  Status Read(TensionReading& reading) { return DoRead(reading); }

 protected:
  // Never deleted through the interface (no heap): non-virtual, so no vtable references operator delete.
  ~TensionSensor() = default;

 private:
  virtual Status DoRead(TensionReading& reading) = 0;
};

class SlopeSensor {
 public:
  Status Read(SlopeReading& reading) { return DoRead(reading); }

 protected:
  // Never deleted through the interface (no heap): non-virtual, so no vtable references operator delete.
  ~SlopeSensor() = default;

 private:
  virtual Status DoRead(SlopeReading& reading) = 0;
};

}  // namespace cdpr::hal
