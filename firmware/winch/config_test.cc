#include "winch/config.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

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

TEST(WinchConfigTest, RelationsBetweenFieldsAreChecked) {
  WinchConfig c;
  ParameterKey bad = ParameterKey::kNone;
  c.tension_min_n = c.tension_max_n;
  EXPECT_EQ(ValidateConfig(c, bad), ParameterStatus::kInconsistent);
  EXPECT_EQ(bad, ParameterKey::kTensionMinN);
  c = WinchConfig{};
  c.exchange_rate_hz = 2000.0f;  // faster than the 1 kHz control
  EXPECT_EQ(ValidateConfig(c, bad), ParameterStatus::kInconsistent);
  EXPECT_EQ(bad, ParameterKey::kExchangeRateHz);
  c = WinchConfig{};
  c.setpoint_timeout_s = 0.004f;  // a single exchange period
  EXPECT_EQ(ValidateConfig(c, bad), ParameterStatus::kInconsistent);
  EXPECT_EQ(bad, ParameterKey::kSetpointTimeoutS);
  c = WinchConfig{};
  c.length_max_m = c.length_min_m;
  EXPECT_EQ(ValidateConfig(c, bad), ParameterStatus::kInconsistent);
  EXPECT_EQ(bad, ParameterKey::kLengthMinM);
  c = WinchConfig{};
  c.tension_sensor_max_n = c.tension_max_n - 1.0f;  // the sensor could not see an over-tension
  EXPECT_EQ(ValidateConfig(c, bad), ParameterStatus::kInconsistent);
  EXPECT_EQ(bad, ParameterKey::kTensionMaxN);
  c = WinchConfig{};
  c.sensor_timeout_s = 0.0005f;  // shorter than one control period
  EXPECT_EQ(ValidateConfig(c, bad), ParameterStatus::kInconsistent);
  EXPECT_EQ(bad, ParameterKey::kSensorTimeoutS);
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

}  // namespace
}  // namespace cdpr::winch
