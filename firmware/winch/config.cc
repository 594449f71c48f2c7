#include "winch/config.h"

#include <cmath>

#include "hal/finite.h"

namespace cdpr::winch {
namespace {

using K = ParameterKey;

// Ranges are what the firmware can work with at all, not what a given robot needs: a wrong but in-range
// value is the commissioning engineer's, a value that would break the arithmetic is refused here.
constexpr ParameterSpec kTable[] = {
    {K::kNodeId, nullptr, static_cast<float>(protocol::kFirstWinchNode), static_cast<float>(protocol::kLastWinchNode),
     true},
    {K::kControlRateHz, &WinchConfig::control_rate_hz, 10.0f, 10000.0f, false},
    {K::kExchangeRateHz, &WinchConfig::exchange_rate_hz, 1.0f, 10000.0f, false},
    {K::kExitPointXM, &WinchConfig::exit_point_x_m, -1000.0f, 1000.0f, false},
    {K::kExitPointYM, &WinchConfig::exit_point_y_m, -1000.0f, 1000.0f, false},
    {K::kExitPointZM, &WinchConfig::exit_point_z_m, -1000.0f, 1000.0f, false},
    {K::kDrumRadiusM, &WinchConfig::drum_radius_m, 0.005f, 2.0f, false},
    {K::kEncoderCountsPerTurn, &WinchConfig::encoder_counts_per_turn, 1.0f, 16777216.0f, true},
    {K::kDrumInertiaKgM2, &WinchConfig::drum_inertia_kg_m2, 0.0f, 1000.0f, false},
    {K::kLengthAtZeroCountM, &WinchConfig::length_at_zero_count_m, -1000.0f, 1000.0f, false},
    // A gain error of -1 would divide by zero; +-0.5 is a gauge off by half, far past any calibration.
    {K::kTensionOffsetN, &WinchConfig::tension_offset_n, -1e6f, 1e6f, false},
    {K::kTensionGainError, &WinchConfig::tension_gain_error, -0.5f, 0.5f, false},
    {K::kSlopeOffsetRad, &WinchConfig::slope_offset_rad, -0.5f, 0.5f, false},
    {K::kCableWeightPerLengthNPerM, &WinchConfig::weight_per_length_n_per_m, 1e-4f, 1000.0f, false},
    {K::kCableAxialStiffnessN, &WinchConfig::axial_stiffness_n, 1.0f, 1e10f, false},
    {K::kModelOrder, nullptr, 1.0f, 3.0f, true},
    {K::kTensionMinN, &WinchConfig::tension_min_n, 0.0f, 1e6f, false},
    {K::kTensionMaxN, &WinchConfig::tension_max_n, 1.0f, 1e6f, false},
    {K::kTensionSensorMaxN, &WinchConfig::tension_sensor_max_n, 1.0f, 1e6f, false},
    {K::kSlopeMinRad, &WinchConfig::slope_min_rad, -1.57f, 1.57f, false},
    {K::kSlopeMaxRad, &WinchConfig::slope_max_rad, -1.57f, 1.57f, false},
    {K::kLengthMinM, &WinchConfig::length_min_m, 0.01f, 1000.0f, false},
    {K::kLengthMaxM, &WinchConfig::length_max_m, 0.02f, 1000.0f, false},
    {K::kVelocityLimitMPerS, &WinchConfig::velocity_limit_m_per_s, 0.001f, 20.0f, false},
    {K::kAccelerationLimitMPerS2, &WinchConfig::acceleration_limit_m_per_s2, 0.001f, 100.0f, false},
    {K::kPositionGainPerS, &WinchConfig::position_gain_per_s, 0.0f, 1000.0f, false},
    {K::kFollowingErrorMaxM, &WinchConfig::following_error_max_m, 1e-5f, 100.0f, false},
    {K::kSetpointTimeoutS, &WinchConfig::setpoint_timeout_s, 1e-4f, 10.0f, false},
    {K::kHeartbeatTimeoutS, &WinchConfig::heartbeat_timeout_s, 1e-4f, 10.0f, false},
    {K::kSensorTimeoutS, &WinchConfig::sensor_timeout_s, 1e-4f, 10.0f, false},
    {K::kFeedbackUse, nullptr, 0.0f, 2.0f, true},
    {K::kFeedbackBlend, &WinchConfig::feedback_blend, 0.0f, 1.0f, false},
    {K::kFeedbackBandwidthHz, &WinchConfig::feedback_bandwidth_hz, 0.001f, 1000.0f, false},
    {K::kFeedbackDirectShare, &WinchConfig::feedback_direct_share, 0.0f, 1.0f, false},
    {K::kFeedbackDampingGain, &WinchConfig::feedback_damping_gain, 0.0f, 10.0f, false},
    {K::kGaugeLossFallback, &WinchConfig::gauge_loss_fallback, 0.0f, 1.0f, true},
    {K::kNuLimit, &WinchConfig::nu_limit, 1e-6f, 50.0f, false},
    {K::kEtaLimit, &WinchConfig::eta_limit, 1e-6f, 1.0f, false},
};
constexpr std::size_t kTableSize = sizeof(kTable) / sizeof(kTable[0]);

bool IsInteger(float value) {
  // Every value that passed the range check is below 2^24, where the cast is exact.
  return static_cast<float>(static_cast<std::int32_t>(value)) == value;
}

ParameterStatus CheckRange(const ParameterSpec& spec, float value) {
  if (!hal::IsFinite(value)) return ParameterStatus::kNotFinite;
  if (value < spec.minimum || value > spec.maximum) return ParameterStatus::kOutOfRange;
  if (spec.integer && !IsInteger(value)) return ParameterStatus::kNotInteger;
  return ParameterStatus::kOk;
}

// The relations between fields; the key returned is the field a fix would most likely change.
ParameterStatus CheckRelations(const WinchConfig& c, ParameterKey& bad_key) {
  struct Relation {
    bool holds;
    ParameterKey key;
  };
  const Relation relations[] = {
      {c.tension_min_n < c.tension_max_n, K::kTensionMinN},
      {c.tension_max_n <= c.tension_sensor_max_n, K::kTensionMaxN},
      {c.slope_min_rad < c.slope_max_rad, K::kSlopeMinRad},
      {c.length_min_m < c.length_max_m, K::kLengthMinM},
      {c.exchange_rate_hz <= c.control_rate_hz, K::kExchangeRateHz},
      {c.setpoint_timeout_s * c.exchange_rate_hz > 1.0f, K::kSetpointTimeoutS},
      {c.heartbeat_timeout_s * c.control_rate_hz > 1.0f, K::kHeartbeatTimeoutS},
      {c.sensor_timeout_s * c.control_rate_hz >= 1.0f, K::kSensorTimeoutS},
  };
  for (const Relation& r : relations) {
    if (!r.holds) {
      bad_key = r.key;
      return ParameterStatus::kInconsistent;
    }
  }
  return ParameterStatus::kOk;
}

std::int64_t PeriodNs(float rate_hz) { return static_cast<std::int64_t>(std::llround(1e9f / rate_hz)); }

}  // namespace

const ParameterSpec* ParameterTable(std::size_t& count) {
  count = kTableSize;
  return kTable;
}

const ParameterSpec* FindParameter(ParameterKey key) {
  for (const ParameterSpec& spec : kTable) {
    if (spec.key == key) return &spec;
  }
  return nullptr;
}

ParameterStatus ValidateParameter(ParameterKey key, float value) {
  const ParameterSpec* spec = FindParameter(key);
  if (spec == nullptr) return ParameterStatus::kUnknownKey;
  return CheckRange(*spec, value);
}

ParameterStatus ValidateConfig(const WinchConfig& config, ParameterKey& bad_key) {
  for (const ParameterSpec& spec : kTable) {
    const ParameterStatus s = CheckRange(spec, ReadField(config, spec));
    if (s != ParameterStatus::kOk) {
      bad_key = spec.key;
      return s;
    }
  }
  return CheckRelations(config, bad_key);
}

ParameterStatus SetParameter(WinchConfig& config, ParameterKey key, float value) {
  const ParameterSpec* spec = FindParameter(key);
  if (spec == nullptr) return ParameterStatus::kUnknownKey;
  if (const ParameterStatus s = CheckRange(*spec, value); s != ParameterStatus::kOk) return s;
  WinchConfig candidate = config;
  if (const ParameterStatus s = WriteField(candidate, *spec, value); s != ParameterStatus::kOk) return s;
  ParameterKey bad_key = ParameterKey::kNone;
  if (const ParameterStatus s = ValidateConfig(candidate, bad_key); s != ParameterStatus::kOk) return s;
  config = candidate;
  return ParameterStatus::kOk;
}

ParameterStatus GetParameter(const WinchConfig& config, ParameterKey key, float& value) {
  const ParameterSpec* spec = FindParameter(key);
  if (spec == nullptr) return ParameterStatus::kUnknownKey;
  value = ReadField(config, *spec);
  return ParameterStatus::kOk;
}

float ReadField(const WinchConfig& config, const ParameterSpec& spec) {
  if (spec.field != nullptr) return config.*spec.field;
  switch (spec.key) {
    case K::kNodeId: return static_cast<float>(config.node_id);
    case K::kModelOrder: return static_cast<float>(static_cast<int>(config.model_order));
    case K::kFeedbackUse: return static_cast<float>(static_cast<int>(config.feedback_use));
    default: return __builtin_nanf("");  // a table entry without a field: ValidateConfig refuses it
  }
}

ParameterStatus WriteField(WinchConfig& config, const ParameterSpec& spec, float value) {
  if (spec.field != nullptr) {
    config.*spec.field = value;
    return ParameterStatus::kOk;
  }
  // Range and integer checked first, so the cast is exact and names an enumerator.
  if (const ParameterStatus s = CheckRange(spec, value); s != ParameterStatus::kOk) return s;
  const int n = static_cast<int>(value);
  switch (spec.key) {
    case K::kNodeId: config.node_id = static_cast<std::uint8_t>(n); break;
    case K::kModelOrder: config.model_order = static_cast<cable::SeriesOrder>(n); break;
    case K::kFeedbackUse: config.feedback_use = static_cast<FeedbackUse>(n); break;
    default: return ParameterStatus::kUnknownKey;
  }
  return ParameterStatus::kOk;
}

std::int64_t ControlPeriodNs(const WinchConfig& c) { return PeriodNs(c.control_rate_hz); }
std::int64_t ExchangePeriodNs(const WinchConfig& c) { return PeriodNs(c.exchange_rate_hz); }

}  // namespace cdpr::winch
