// A robot's tolerances, all at once: the ranges a real machine has together (each cable's EA0, the carried
// mass, each tension gauge's noise, offset and gain, each slope sensor's noise and offset, each encoder's zero,
// the sensors' delay) and its events (a winch restarted mid-run; a gauge that turns noisy, drifts or sticks),
// read from a file beside the robot file (host_sim/data/<robot>_tolerances.json), and one sample of it drawn
// from a seed. A sample is the plant's truth only: the coordinator and the winches keep the robot file's and
// the scenario's nominal values and see the sample through their sensors.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "sim/plant.h"
#include "sim/scenario.h"

namespace cdpr::sim {

// A closed range [min, max]; a sample is uniform in it (every point of the envelope as likely as the nominal).
// A key the file leaves out is no tolerance: the nominal value (given false).
struct ToleranceRange {
  double min = 0;
  double max = 0;
  bool given = false;
};

struct ToleranceEnvelope {
  std::string source_name;                      // the file, for messages
  ToleranceRange axial_stiffness_factor{1, 1};  // per cable, on the robot file's EA0, each cable on its own
  ToleranceRange mass_factor{1, 1};             // on the scenario's mass_kg (platform + payload), once per run
  ToleranceRange tension_noise_n{0, 0};         // per gauge: white noise RMS
  ToleranceRange tension_offset_n{0, 0};        // per gauge
  ToleranceRange tension_gain_error{0, 0};      // per gauge, relative
  ToleranceRange slope_noise_rad{0, 0};         // per slope sensor
  ToleranceRange slope_offset_rad{0, 0};
  ToleranceRange encoder_zero_m{0, 0};  // per drum: the homing's error
  ToleranceRange sensor_delay_s{0, 0};  // per winch, its tension and slope sensors alike
  // Events, each at a time uniform in event_window (fractions of the motion between the start and end holds).
  ToleranceRange event_window{0.1, 0.9};
  double restart_probability = 0;                  // one winch, uniform among the cables, killed and restarted...
  ToleranceRange restart_down_s{0, 0};             // ...this long after
  double gauge_failure_probability = 0;            // one gauge, uniform among the cables, fails as one of:
  std::vector<SensorFailure> gauge_failure_kinds;  // kNoisy, kDrifting, kStuck (uniform among them)
  ToleranceRange gauge_noisy_n{0, 0};              // kNoisy: the added noise RMS
  ToleranceRange gauge_drift_n_per_s{0, 0};        // kDrifting: the drift rate (either sign)
};

// Reads an envelope. false with `error` naming the key or value at fault (unknown key with the nearest known
// one, a range with min > max or outside what the simulator models); `out` is untouched then.
bool LoadToleranceEnvelope(const std::string& path, ToleranceEnvelope* out, std::string* error);
bool ParseToleranceEnvelope(std::string_view json_text, const std::string& source_name, ToleranceEnvelope* out,
                            std::string* error);

// A scenario's "tolerances" that turns the robot's envelope off (the nominal plant only, as a test needs).
inline constexpr const char* kNoTolerances = "none";

// The envelope a scenario uses: its "tolerances" file (a bare name is looked up beside the robot files), or
// else <robot file's stem>_tolerances.json beside the robot file; "" when there is none or it is "none".
std::string ToleranceEnvelopePath(const Scenario& scenario);

struct ToleranceSample {
  std::uint64_t seed = 0;
  std::string envelope;  // the file it was drawn from
  double mass_factor = 1;
  int cable_count = 0;
  std::array<double, kMaxWinches> axial_stiffness_factor{};
  std::array<WinchSensorTruth, kMaxWinches> sensors{};  // the nominal quantum and sample period, drawn errors
  // Events (node 0: none); times as fractions of the motion window, resolved by ApplyToleranceSample.
  int restart_node = 0;
  double restart_at_fraction = 0, restart_down_s = 0;
  int gauge_failure_node = 0;
  SensorFailure gauge_failure_kind = SensorFailure::kNone;
  double gauge_failure_at_fraction = 0;
  double gauge_noisy_n = 0, gauge_drift_n_per_s = 0;
};

// One sample for `cable_count` cables whose nominal sensors are `nominal` (their quantum and sample period
// are kept). The same envelope, count and seed give the same sample on every platform (sim/random.h), and
// each quantity has its own stream, so widening one range changes no other quantity's draw.
ToleranceSample DrawToleranceSample(const ToleranceEnvelope& envelope, const PlantSensorSpecs& nominal, int cable_count,
                                    std::uint64_t seed);

// Makes `scenario`'s plant the sample's truth: its cables' EA0 factors, its sensors, the carried mass
// (carried_mass_kg = mass_factor x mass_kg; the coordinator still plans with mass_kg), and the events in its
// fault plan at motion_start_s + fraction x (motion_end_s - motion_start_s). false with `error` when the
// scenario already injects what the sample would (a killed winch, a carried mass of its own).
bool ApplyToleranceSample(const ToleranceSample& sample, double motion_start_s, double motion_end_s, Scenario* scenario,
                          std::string* error);

// The sample as JSON text (an object), with its resolved event times: the summary's "tolerance_sample".
std::string ToleranceSampleJson(const ToleranceSample& sample, const Scenario& applied);

}  // namespace cdpr::sim
