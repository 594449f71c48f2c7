// Compiles every HAL and protocol header in the target build (-Wdouble-promotion, no exceptions/RTTI), so a
// header that would not build for the MCU fails the cross build, not the first firmware that includes it.
#include "hal/cable_sensors.h"
#include "hal/can.h"
#include "hal/clock.h"
#include "hal/drum_actuator.h"
#include "hal/parameter_storage.h"
#include "hal/testing/fake_cable_sensors.h"
#include "hal/testing/fake_can.h"
#include "hal/testing/fake_drum.h"
#include "hal/testing/fake_parameter_storage.h"
#include "hal/testing/fake_watchdog.h"
#include "hal/testing/manual_clock.h"
#include "hal/watchdog.h"
#include "protocol/bus_load.h"
#include "protocol/decoder.h"
#include "protocol/frames.h"
#include "protocol/sequence.h"

namespace cdpr::protocol {

// Instantiates the codec so that its code is compiled, not only parsed.
hal::Status HeaderCheckRoundTrip(const WinchFeedback& in, WinchFeedback& out) {
  hal::CanFrame frame;
  const hal::Status status = Encode(in, 1, frame);
  std::uint8_t node = 0;
  FrameDecoder decoder;
  AnyMessage any;
  if (decoder.Decode(frame, any) != hal::Status::kOk) return hal::Status::kDataLoss;
  (void)Decode(frame, out, node);
  return status;
}

}  // namespace cdpr::protocol
