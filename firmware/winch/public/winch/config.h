// The winch's configuration: what it knows about its drum, its cable and its limits. Every field is one
// parameter (a key and a float32 value, as in parameter storage and the protocol's ParameterRequest),
// validated against its range and then as a whole. The node id and the two model choices are typed here;
// the float of the bus and of storage is converted in ReadField / WriteField only.
#pragma once

#include <cstddef>
#include <cstdint>

#include "cable/cable_types.h"
#include "protocol/frames.h"

namespace cdpr::winch {

using protocol::ParameterKey;
using protocol::ParameterStatus;

// Which horizontal force tbx the unstrained length (31) is evaluated at.
enum class FeedbackUse : std::uint8_t {
  kPlannedTension = 0,   // the coordinator's tension distribution (setpoint)
  kMeasuredTension = 1,  // planned + the estimated difference to the forward model's tbx (from the sensors)
  kBlend = 2,            // planned + feedback_blend (measured - planned), the difference estimated as for 1
};

constexpr const char* Name(FeedbackUse value) {
  switch (value) {
    case FeedbackUse::kPlannedTension: return "planned";
    case FeedbackUse::kMeasuredTension: return "measured";
    case FeedbackUse::kBlend: return "blend";
  }
  return "unknown";
}

struct WinchConfig {
  // The integer parameters, typed (each padded to a word: sizeof stays one word per parameter).
  std::uint8_t node_id = 1;                                          // protocol::kFirstWinchNode..kLastWinchNode
  cable::SeriesOrder model_order = cable::SeriesOrder::kThirdOrder;  // series order of (31)
  FeedbackUse feedback_use = FeedbackUse::kMeasuredTension;
  float control_rate_hz = 1000.0f;
  float exchange_rate_hz = 250.0f;  // Sync / setpoint rate (protocol default cycle 4 ms)
  // Exit point A in the robot's base frame; the controller works in the cable plane with A at the origin.
  float exit_point_x_m = 0.0f;
  float exit_point_y_m = 0.0f;
  float exit_point_z_m = 0.0f;
  // Drum: unstrained length = length_at_zero_count_m + counts * 2 pi drum_radius_m / encoder_counts_per_turn.
  float drum_radius_m = 0.0675f;  // CoGiRo (cogiro.json)
  float encoder_counts_per_turn = 65536.0f;
  float drum_inertia_kg_m2 = 0.27f;     // stored for torque-mode ports; the velocity loop does not use it
  float length_at_zero_count_m = 0.0f;  // L0 between A and B when the encoder reads 0 (set at homing)
  // The gauges' calibration (a self-calibration's, docs/calibration.md): the tension gauge reads
  // (1 + tension_gain_error) T + tension_offset_n, the slope sensor the slope + slope_offset_rad; the winch
  // takes each reading back to T and the slope before it uses it. 0: the readings are taken as they are.
  float tension_offset_n = 0.0f;
  float tension_gain_error = 0.0f;
  float slope_offset_rad = 0.0f;
  // Cable (papers/000 Section VI values for CoGiRo).
  float weight_per_length_n_per_m = 0.62784f;  // w
  float axial_stiffness_n = 287178.5f;         // EA0 = 35 GPa * 8.2051e-6 m^2
  // Limits.
  float tension_min_n = 100.0f;           // below: slack cable (hold)
  float tension_max_n = 5000.0f;          // above: over-tension (hold)
  float tension_sensor_max_n = 10000.0f;  // a reading outside [0, this] is a broken sensor (fault)
  float slope_min_rad = -1.5f;            // a slope outside [min, max] is a broken sensor (fault)
  float slope_max_rad = 1.5f;
  float length_min_m = 0.1f;  // setpoints and measured lengths outside [min, max] are refused
  float length_max_m = 30.0f;
  float velocity_limit_m_per_s = 2.0f;  // of the length reference
  float acceleration_limit_m_per_s2 = 5.0f;
  float position_gain_per_s = 50.0f;    // drum speed (m/s) per metre of length error
  float following_error_max_m = 0.05f;  // |reference - measured| above: fault
  // Timing.
  float setpoint_timeout_s = 0.02f;  // 5 exchange periods
  float heartbeat_timeout_s = 0.3f;  // 3 coordinator heartbeats
  float sensor_timeout_s = 0.005f;   // a sensor that delivers nothing new for this long is faulty
  // Model use.
  float feedback_blend = 0.5f;  // weight of the measured tbx for kBlend
  // Corner of the cable-state estimator's low-pass on the measured-minus-planned tbx (feedback_correction.h);
  // designed well below the platform's cable-stiffness mode (docs/feedback_design.md).
  float feedback_bandwidth_hz = 0.2f;
  // The part of the tension error used unfiltered (proportional, acts at once on drag and load changes);
  // the rest goes through the low-pass. 0 for noisy sensors on sagging cables (the camera robot).
  float feedback_direct_share = 0.35f;
  // g of the estimator's second low-pass: the filtered part is (1 - g) x + g x2 (feedback_correction.h). 0: the
  // plain low-pass; above 1 its lag at the platform's modes turns into damping (the camera robot, which has no
  // drag to absorb the low-pass's integral action).
  float feedback_damping_gain = 0.0f;
  // What a tension gauge that stops delivering (sensor_timeout_s) does while operational. 0: a fault (drive
  // off), the winch alone cannot know whether anyone watches the cable's tension. 1: the winch goes on with
  // planned tension (the fallback of feedback_use 0), reports tension_gauge_lost and keeps the length loop;
  // its slack and over-tension checks are then blind, so only a coordinator that supervises that cable's
  // tension through the statics sets it.
  float gauge_loss_fallback = 0.0f;
  float nu_limit = 0.1f;    // model_valid false above (papers/000 asks nu << 1)
  float eta_limit = 0.01f;  // and above this eta (eta << 1)
};

struct ParameterSpec {
  ParameterKey key;
  float WinchConfig::*field;  // nullptr for the typed fields (node_id, model_order, feedback_use)
  float minimum;
  float maximum;
  bool integer;
};

// The table every parameter goes through (config.cc).
const ParameterSpec* ParameterTable(std::size_t& count);
const ParameterSpec* FindParameter(ParameterKey key);  // nullptr for an unknown key

// Range check of one value for one key: kUnknownKey, kNotFinite, kOutOfRange, kNotInteger (a fraction
// for an integer parameter).
[[nodiscard]] ParameterStatus ValidateParameter(ParameterKey key, float value);
// Every field's range, then the relations between fields (kInconsistent naming in `bad_key` the field a
// fix would most likely change).
[[nodiscard]] ParameterStatus ValidateConfig(const WinchConfig& config, ParameterKey& bad_key);
// Sets one field when the value and the whole configuration with it both validate; else no change.
[[nodiscard]] ParameterStatus SetParameter(WinchConfig& config, ParameterKey key, float value);
[[nodiscard]] ParameterStatus GetParameter(const WinchConfig& config, ParameterKey key, float& value);

// The one place a field meets its float32 value. WriteField takes a float field's value as it is (the
// relations are the caller's); a typed field only a value that passes its range and integer check (else
// unchanged, the status says why: a typed field cannot hold a broken value).
float ReadField(const WinchConfig& config, const ParameterSpec& spec);
[[nodiscard]] ParameterStatus WriteField(WinchConfig& config, const ParameterSpec& spec, float value);

// Nanoseconds per control cycle and per exchange cycle, rounded.
std::int64_t ControlPeriodNs(const WinchConfig& c);
std::int64_t ExchangePeriodNs(const WinchConfig& c);

}  // namespace cdpr::winch
