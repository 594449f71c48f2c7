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
  const WinchConfig probe;
  for (std::size_t i = 0; i < count; ++i) {
    keys.insert(static_cast<int>(table[i].key));
    fields.insert(&(probe.*table[i].field));
    EXPECT_LT(static_cast<int>(table[i].key), 256) << "the codec carries 8-bit keys";
  }
  EXPECT_EQ(keys.size(), count);
  EXPECT_EQ(fields.size(), count);
  EXPECT_EQ(count * sizeof(float), sizeof(WinchConfig)) << "a WinchConfig field without a parameter key";
}

TEST(WinchConfigTest, RangeChecksNameTheProblem) {
  EXPECT_EQ(ValidateParameter(ParameterKey::kDrumRadiusM, 0.0f), ParameterStatus::kOutOfRange);
  EXPECT_EQ(ValidateParameter(ParameterKey::kDrumRadiusM, 0.1f), ParameterStatus::kOk);
  EXPECT_EQ(ValidateParameter(ParameterKey::kDrumRadiusM, std::nanf("")), ParameterStatus::kNotFinite);
  EXPECT_EQ(ValidateParameter(ParameterKey::kDrumRadiusM, INFINITY), ParameterStatus::kNotFinite);
  EXPECT_EQ(ValidateParameter(ParameterKey::kNodeId, 9.0f), ParameterStatus::kOutOfRange);
  EXPECT_EQ(ValidateParameter(ParameterKey::kNodeId, 2.5f), ParameterStatus::kOutOfRange);
  EXPECT_EQ(ValidateParameter(ParameterKey::kFeedbackUse, 2.0f), ParameterStatus::kOk);
  EXPECT_EQ(ValidateParameter(ParameterKey::kNone, 1.0f), ParameterStatus::kUnknownKey);
}

TEST(WinchConfigTest, RelationsBetweenFieldsAreChecked) {
  WinchConfig c;
  ParameterKey bad = ParameterKey::kNone;
  c.tension_min_n = c.tension_max_n;
  EXPECT_EQ(ValidateConfig(c, bad), ParameterStatus::kOutOfRange);
  EXPECT_EQ(bad, ParameterKey::kTensionMinN);
  c = WinchConfig{};
  c.exchange_rate_hz = 2000.0f;  // faster than the 1 kHz control
  EXPECT_EQ(ValidateConfig(c, bad), ParameterStatus::kOutOfRange);
  EXPECT_EQ(bad, ParameterKey::kExchangeRateHz);
  c = WinchConfig{};
  c.setpoint_timeout_s = 0.004f;  // a single exchange period
  EXPECT_EQ(ValidateConfig(c, bad), ParameterStatus::kOutOfRange);
  EXPECT_EQ(bad, ParameterKey::kSetpointTimeoutS);
}

TEST(WinchConfigTest, SetParameterLeavesTheConfigUnchangedOnRejection) {
  WinchConfig c;
  EXPECT_EQ(SetParameter(c, ParameterKey::kTensionMaxN, 50.0f), ParameterStatus::kOutOfRange);  // below min
  EXPECT_EQ(c.tension_max_n, 5000.0f);
  EXPECT_EQ(SetParameter(c, ParameterKey::kTensionMaxN, 3000.0f), ParameterStatus::kOk);
  EXPECT_EQ(c.tension_max_n, 3000.0f);
  float v = 0.0f;
  EXPECT_EQ(GetParameter(c, ParameterKey::kTensionMaxN, v), ParameterStatus::kOk);
  EXPECT_EQ(v, 3000.0f);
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
