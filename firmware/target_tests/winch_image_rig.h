// What the winch images run the controller on: SysTick for the 1 kHz control tick, the loopback CAN, the
// HAL's test doubles for the drum and the sensors, RAM parameter storage, the tick watchdog, and a drum
// model with a 1 ms speed-loop lag. One static instance per image (the RAM the image reports is then the
// whole state: no heap, no stack-allocated objects).
#pragma once

#include <cstdint>

#include "board/hal_backend.h"
#include "drum_plant.h"
#include "hal/testing/fake_cable_sensors.h"
#include "hal/testing/fake_drum.h"
#include "hal/testing/fake_parameter_storage.h"
#include "winch/config.h"
#include "winch/winch_controller.h"

namespace cdpr::target_tests {

inline constexpr float kImageTwoPi = 6.28318530718f;

struct WinchImageRig {
  explicit WinchImageRig(const winch::WinchConfig& config)
      : meters_per_count(kImageTwoPi * config.drum_radius_m / config.encoder_counts_per_turn),
        plant(config.encoder_counts_per_turn / kImageTwoPi, 1e-3f) {}

  winch::WinchHal Hal() { return winch::WinchHal{tick, can, drum, encoder, tension, slope, storage, &watchdog}; }

  // The drum at `length_m` (from the configuration's zero count).
  void SetLength(float length_m) { plant.SetCounts(static_cast<std::int64_t>(length_m / meters_per_count)); }
  // One control period of the plant: the drum turns at its command, the sensors read fresh samples.
  void Advance(float dt_s, float tension_n, float slope_rad) {
    plant.Advance(drum, dt_s);
    encoder.Set(plant.counts(), tick.NowNs());
    tension.Set(tension_n, tick.NowNs());
    slope.Set(slope_rad, tick.NowNs());
  }
  // One Step under SysTick: the instructions it took (-icount shift=0: 1 ns per instruction, the 25 MHz
  // SysTick counts 40 of them per count).
  std::uint32_t CountedStep(winch::WinchController& controller, const hal::Tick& t) {
    const std::uint32_t interrupts_before = board::SysTickControlTick::Interrupts();
    const std::uint32_t counter_before = board::SysTickControlTick::CounterNow();
    controller.Step(t);
    const std::uint32_t counter_after = board::SysTickControlTick::CounterNow();
    const std::uint32_t interrupts_after = board::SysTickControlTick::Interrupts();
    return ((interrupts_after - interrupts_before) * (tick.reload() + 1) + counter_before - counter_after) * 40;
  }

  board::SysTickControlTick tick;
  board::LoopbackCan can;
  hal::testing::FakeDrumActuator drum{100.0f, 200.0f};
  hal::testing::FakeDrumEncoder encoder;
  hal::testing::FakeTensionSensor tension;
  hal::testing::FakeSlopeSensor slope;
  hal::testing::FakeParameterStorage<8> storage;
  board::TickWatchdog watchdog;
  const float meters_per_count;
  DrumPlant plant;
};

}  // namespace cdpr::target_tests
