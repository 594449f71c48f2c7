#include "winch/config.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <utility>

namespace cdpr::winch {
namespace {

TEST(WinchConfigTest, DefaultsValidate) {
  ParameterKey bad = ParameterKey::kNone;
  EXPECT_EQ(ValidateConfig(WinchConfig{}, bad), ParameterStatus::kOk) << static_cast<int>(bad);
}

TEST(WinchConfigTest, EveryKeyIsUniqueAndEveryFieldHasOne) {
  std::size_t count = 0;
  const ParameterSpec* table = ParameterTable(count);
  std::set<int> keys;
  std::set<const float*> fields;
  std::set<int> typed;
  const WinchConfig probe;
  for (std::size_t i = 0; i < count; ++i) {
    keys.insert(static_cast<int>(table[i].key));
    if (table[i].field != nullptr) {
      fields.insert(&(probe.*table[i].field));
    } else {
      typed.insert(static_cast<int>(table[i].key));
    }
    EXPECT_LT(static_cast<int>(table[i].key), 256) << "the codec carries 8-bit keys";
  }
  EXPECT_EQ(keys.size(), count);
  EXPECT_EQ(typed, (std::set<int>{static_cast<int>(ParameterKey::kNodeId), static_cast<int>(ParameterKey::kModelOrder),
                                  static_cast<int>(ParameterKey::kFeedbackUse)}));
  EXPECT_EQ(fields.size() + typed.size(), count);
  EXPECT_EQ(count * sizeof(float), sizeof(WinchConfig)) << "a WinchConfig field without a parameter key";
}

TEST(WinchConfigTest, RangeChecksNameTheProblem) {
  EXPECT_EQ(ValidateParameter(ParameterKey::kDrumRadiusM, 0.0f), ParameterStatus::kOutOfRange);
  EXPECT_EQ(ValidateParameter(ParameterKey::kDrumRadiusM, 0.1f), ParameterStatus::kOk);
  EXPECT_EQ(ValidateParameter(ParameterKey::kDrumRadiusM, std::nanf("")), ParameterStatus::kNotFinite);
  EXPECT_EQ(ValidateParameter(ParameterKey::kDrumRadiusM, INFINITY), ParameterStatus::kNotFinite);
  EXPECT_EQ(ValidateParameter(ParameterKey::kNodeId, 2.5f), ParameterStatus::kNotInteger);
  EXPECT_EQ(ValidateParameter(ParameterKey::kFeedbackUse, 2.0f), ParameterStatus::kOk);
  EXPECT_EQ(ValidateParameter(ParameterKey::kNone, 1.0f), ParameterStatus::kUnknownKey);
}

// The node ids are the winch nodes of the DBC's per-node messages, whatever their count.
TEST(WinchConfigTest, NodeIdIsAWinchNodeOfTheBus) {
  const float last = static_cast<float>(protocol::kLastWinchNode);
  EXPECT_EQ(ValidateParameter(ParameterKey::kNodeId, 0.0f), ParameterStatus::kOutOfRange);
  EXPECT_EQ(ValidateParameter(ParameterKey::kNodeId, 1.0f), ParameterStatus::kOk);
  EXPECT_EQ(ValidateParameter(ParameterKey::kNodeId, last), ParameterStatus::kOk);
  EXPECT_EQ(ValidateParameter(ParameterKey::kNodeId, last + 1.0f), ParameterStatus::kOutOfRange);
}

TEST(WinchConfigTest, EstimatorParametersAreCheckedAtTheirEdges) {
  // feedback_bandwidth_hz in [0.001, 1000] Hz, feedback_direct_share in [0, 1], feedback_damping_gain in [0, 10].
  using K = ParameterKey;
  EXPECT_EQ(ValidateParameter(K::kFeedbackBandwidthHz, 0.001f), ParameterStatus::kOk);
  EXPECT_EQ(ValidateParameter(K::kFeedbackBandwidthHz, 0.00099f), ParameterStatus::kOutOfRange);
  EXPECT_EQ(ValidateParameter(K::kFeedbackBandwidthHz, 1000.0f), ParameterStatus::kOk);
  EXPECT_EQ(ValidateParameter(K::kFeedbackBandwidthHz, 1000.1f), ParameterStatus::kOutOfRange);
  EXPECT_EQ(ValidateParameter(K::kFeedbackBandwidthHz, 0.0f), ParameterStatus::kOutOfRange);
  EXPECT_EQ(ValidateParameter(K::kFeedbackBandwidthHz, std::nanf("")), ParameterStatus::kNotFinite);
  EXPECT_EQ(ValidateParameter(K::kFeedbackBandwidthHz, INFINITY), ParameterStatus::kNotFinite);
  EXPECT_EQ(ValidateParameter(K::kFeedbackDirectShare, 0.0f), ParameterStatus::kOk);
  EXPECT_EQ(ValidateParameter(K::kFeedbackDirectShare, 1.0f), ParameterStatus::kOk);
  EXPECT_EQ(ValidateParameter(K::kFeedbackDirectShare, -1e-4f), ParameterStatus::kOutOfRange);
  EXPECT_EQ(ValidateParameter(K::kFeedbackDirectShare, 1.0001f), ParameterStatus::kOutOfRange);
  EXPECT_EQ(ValidateParameter(K::kFeedbackDirectShare, -INFINITY), ParameterStatus::kNotFinite);
  EXPECT_EQ(ValidateParameter(K::kFeedbackDampingGain, 0.0f), ParameterStatus::kOk);
  EXPECT_EQ(ValidateParameter(K::kFeedbackDampingGain, -1e-4f), ParameterStatus::kOutOfRange);
  EXPECT_EQ(ValidateParameter(K::kFeedbackDampingGain, 10.0f), ParameterStatus::kOk);
  EXPECT_EQ(ValidateParameter(K::kFeedbackDampingGain, 10.001f), ParameterStatus::kOutOfRange);
  EXPECT_EQ(ValidateParameter(K::kFeedbackDampingGain, std::nanf("")), ParameterStatus::kNotFinite);
  WinchConfig c;
  EXPECT_EQ(SetParameter(c, K::kFeedbackDampingGain, INFINITY), ParameterStatus::kNotFinite);
  EXPECT_EQ(SetParameter(c, K::kFeedbackDampingGain, 11.0f), ParameterStatus::kOutOfRange);
  EXPECT_EQ(c.feedback_damping_gain, 0.0f);  // unchanged
  EXPECT_EQ(SetParameter(c, K::kFeedbackDampingGain, 6.0f), ParameterStatus::kOk);
  EXPECT_EQ(c.feedback_damping_gain, 6.0f);
  EXPECT_EQ(SetParameter(c, K::kFeedbackBandwidthHz, std::nanf("")), ParameterStatus::kNotFinite);
  EXPECT_EQ(c.feedback_bandwidth_hz, WinchConfig{}.feedback_bandwidth_hz);  // unchanged
  EXPECT_EQ(SetParameter(c, K::kFeedbackBandwidthHz, 0.1f), ParameterStatus::kOk);
  EXPECT_EQ(c.feedback_bandwidth_hz, 0.1f);
}

// The gauges' calibration: a gain error within +-0.5 (-1 would divide by zero), a slope offset within +-0.5
// rad, a tension offset within +-1e6 N; each at its edge and the next float beyond.
TEST(WinchConfigTest, GaugeCalibrationIsCheckedAtItsEdges) {
  using K = ParameterKey;
  for (const auto& [key, edge] : {std::pair{K::kTensionGainError, 0.5f}, std::pair{K::kSlopeOffsetRad, 0.5f},
                                  std::pair{K::kTensionOffsetN, 1e6f}}) {
    EXPECT_EQ(ValidateParameter(key, edge), ParameterStatus::kOk) << protocol::Name(key);
    EXPECT_EQ(ValidateParameter(key, -edge), ParameterStatus::kOk) << protocol::Name(key);
    EXPECT_EQ(ValidateParameter(key, std::nextafter(edge, 2 * edge)), ParameterStatus::kOutOfRange)
        << protocol::Name(key);
    EXPECT_EQ(ValidateParameter(key, std::nextafter(-edge, -2 * edge)), ParameterStatus::kOutOfRange)
        << protocol::Name(key);
    EXPECT_EQ(ValidateParameter(key, std::nanf("")), ParameterStatus::kNotFinite) << protocol::Name(key);
  }
  WinchConfig c;
  EXPECT_EQ(c.tension_offset_n, 0.0f);  // uncalibrated: the readings as they are
  EXPECT_EQ(c.tension_gain_error, 0.0f);
  EXPECT_EQ(c.slope_offset_rad, 0.0f);
  EXPECT_EQ(SetParameter(c, K::kTensionOffsetN, -12.5f), ParameterStatus::kOk);
  EXPECT_EQ(c.tension_offset_n, -12.5f);
}

TEST(WinchConfigTest, SetParameterLeavesTheConfigUnchangedOnRejection) {
  WinchConfig c;
  EXPECT_EQ(SetParameter(c, ParameterKey::kTensionMaxN, 50.0f), ParameterStatus::kInconsistent);  // below min
  EXPECT_EQ(SetParameter(c, ParameterKey::kTensionMaxN, 0.5f), ParameterStatus::kOutOfRange);
  EXPECT_EQ(c.tension_max_n, 5000.0f);
  EXPECT_EQ(SetParameter(c, ParameterKey::kTensionMaxN, 3000.0f), ParameterStatus::kOk);
  EXPECT_EQ(c.tension_max_n, 3000.0f);
  float v = 0.0f;
  EXPECT_EQ(GetParameter(c, ParameterKey::kTensionMaxN, v), ParameterStatus::kOk);
  EXPECT_EQ(v, 3000.0f);
}

// The seven fields the first protocol version had no keys for are parameters under the DBC's keys.
TEST(WinchConfigTest, FieldsOnceWithoutDbcKeysHaveThem) {
  const struct {
    ParameterKey key;
    float WinchConfig::*field;
  } expected[] = {
      {ParameterKey::kLengthAtZeroCountM, &WinchConfig::length_at_zero_count_m},
      {ParameterKey::kTensionSensorMaxN, &WinchConfig::tension_sensor_max_n},
      {ParameterKey::kLengthMinM, &WinchConfig::length_min_m},
      {ParameterKey::kLengthMaxM, &WinchConfig::length_max_m},
      {ParameterKey::kSensorTimeoutS, &WinchConfig::sensor_timeout_s},
      {ParameterKey::kNuLimit, &WinchConfig::nu_limit},
      {ParameterKey::kEtaLimit, &WinchConfig::eta_limit},
  };
  for (const auto& e : expected) {
    const ParameterSpec* spec = FindParameter(e.key);
    ASSERT_NE(spec, nullptr) << protocol::Name(e.key);
    EXPECT_TRUE(spec->field == e.field) << protocol::Name(e.key);
  }
  WinchConfig c;
  EXPECT_EQ(SetParameter(c, ParameterKey::kNuLimit, 0.2f), ParameterStatus::kOk);
  EXPECT_EQ(c.nu_limit, 0.2f);
}

TEST(WinchConfigTest, PeriodsFromRates) {
  WinchConfig c;
  EXPECT_EQ(ControlPeriodNs(c), 1'000'000);
  EXPECT_EQ(ExchangePeriodNs(c), 4'000'000);
  c.control_rate_hz = 500.0f;
  EXPECT_EQ(ControlPeriodNs(c), 2'000'000);
}

// --- Relations between fields at their edges ------------------------------------------------------------

// Each relation between configuration fields at its edge: the value just inside holds, the value one float
// step outside is kInconsistent naming the key a fix would change. Rates of powers of two make the edges of
// the timeout relations exact products (timeout * rate = 1 exactly), so no float rounding decides them.

using K = ParameterKey;

float Up(float x) { return std::nextafter(x, INFINITY); }
float Down(float x) { return std::nextafter(x, -INFINITY); }

// The defaults with rates of 1024 Hz (control) and 256 Hz (exchange).
WinchConfig PowerOfTwoRates() {
  WinchConfig c;
  c.control_rate_hz = 1024.0f;
  c.exchange_rate_hz = 256.0f;
  return c;
}

// K::kNone when the configuration validates, else the key ValidateConfig names for a broken relation (every
// value here is inside its range, so any other status fails the test).
K Broken(const WinchConfig& c) {
  K bad = K::kNone;
  const ParameterStatus s = ValidateConfig(c, bad);
  EXPECT_TRUE(s == ParameterStatus::kOk || s == ParameterStatus::kInconsistent) << protocol::Name(s);
  return s == ParameterStatus::kOk ? K::kNone : bad;
}

TEST(WinchConfigRelations, DefaultsAndPowerOfTwoRatesHoldEveryRelation) {
  EXPECT_EQ(Broken(WinchConfig{}), K::kNone);
  EXPECT_EQ(Broken(PowerOfTwoRates()), K::kNone);
}

// One relation: the field set to `inside` holds, to `outside` (one float step further) breaks it, naming `key`.
struct RelationEdge {
  const char* relation;
  float WinchConfig::*field;
  float inside;
  float outside;
  K key;
};

// Edges of PowerOfTwoRates(): tension 100 < 5000 <= 10000 N, slope -1.5 < 1.5 rad, length 0.1 < 30 m.
const RelationEdge kEdges[] = {
    {"tension_min < tension_max", &WinchConfig::tension_min_n, Down(5000.0f), 5000.0f, K::kTensionMinN},
    {"tension_max <= tension_sensor_max", &WinchConfig::tension_max_n, 10000.0f, Up(10000.0f), K::kTensionMaxN},
    {"slope_min < slope_max", &WinchConfig::slope_min_rad, Down(1.5f), 1.5f, K::kSlopeMinRad},
    {"length_min < length_max", &WinchConfig::length_min_m, Down(30.0f), 30.0f, K::kLengthMinM},
    {"exchange_rate <= control_rate", &WinchConfig::exchange_rate_hz, 1024.0f, Up(1024.0f), K::kExchangeRateHz},
    // Exactly one exchange period: a single late frame would stop the winch.
    {"setpoint_timeout > 1 / exchange_rate", &WinchConfig::setpoint_timeout_s, Up(1.0f / 256.0f), 1.0f / 256.0f,
     K::kSetpointTimeoutS},
    {"heartbeat_timeout > 1 / control_rate", &WinchConfig::heartbeat_timeout_s, Up(1.0f / 1024.0f), 1.0f / 1024.0f,
     K::kHeartbeatTimeoutS},
    // One period: a sample every cycle is never stale.
    {"sensor_timeout >= 1 / control_rate", &WinchConfig::sensor_timeout_s, 1.0f / 1024.0f, Down(1.0f / 1024.0f),
     K::kSensorTimeoutS},
};

TEST(WinchConfigRelations, EachRelationHoldsJustInsideItsEdgeAndBreaksOneFloatOutside) {
  for (const RelationEdge& e : kEdges) {
    WinchConfig c = PowerOfTwoRates();
    c.*e.field = e.inside;
    EXPECT_EQ(Broken(c), K::kNone) << e.relation;
    c.*e.field = e.outside;
    EXPECT_EQ(Broken(c), e.key) << e.relation;
  }
}

TEST(WinchConfigRelations, SetParameterTakesTheEdgeValueAndRefusesTheNextFloat) {
  WinchConfig c = PowerOfTwoRates();
  EXPECT_EQ(SetParameter(c, K::kTensionMaxN, c.tension_sensor_max_n), ParameterStatus::kOk);
  EXPECT_EQ(c.tension_max_n, c.tension_sensor_max_n);
  const WinchConfig before = c;
  EXPECT_EQ(SetParameter(c, K::kTensionSensorMaxN, Down(c.tension_max_n)), ParameterStatus::kInconsistent);
  EXPECT_EQ(c.tension_sensor_max_n, before.tension_sensor_max_n);
}

}  // namespace
}  // namespace cdpr::winch
