// The configuration's relations at their edges, with values whose products are exact in float (powers of
// two), so the edge itself is tested and not a rounding of it.
#include <gtest/gtest.h>

#include <cmath>

#include "winch/config.h"

namespace cdpr::winch {
namespace {

// 128 Hz control, 64 Hz exchange: the timeouts below are whole control periods in binary fractions.
WinchConfig BinaryRates() {
  WinchConfig c;
  c.control_rate_hz = 128.0f;
  c.exchange_rate_hz = 64.0f;
  c.sensor_timeout_s = 2.0f / 128.0f;  // the default 5 ms would be below one period
  return c;
}

TEST(WinchConfigRelationEdges, ASensorTimeoutOfExactlyOneControlPeriodIsAccepted) {
  WinchConfig c = BinaryRates();
  c.sensor_timeout_s = 1.0f / 128.0f;  // 1 period: a cycle without a new sample is not yet stale
  ParameterKey bad = ParameterKey::kNone;
  EXPECT_EQ(ValidateConfig(c, bad), ParameterStatus::kOk) << protocol::Name(bad);
}

TEST(WinchConfigRelationEdges, ASensorTimeoutBelowOneControlPeriodIsInconsistent) {
  WinchConfig c = BinaryRates();
  c.sensor_timeout_s = std::nextafter(1.0f / 128.0f, 0.0f);
  ParameterKey bad = ParameterKey::kNone;
  EXPECT_EQ(ValidateConfig(c, bad), ParameterStatus::kInconsistent);
  EXPECT_EQ(bad, ParameterKey::kSensorTimeoutS);
}

TEST(WinchConfigRelationEdges, ASetpointTimeoutOfExactlyOneExchangePeriodIsInconsistent) {
  WinchConfig c = BinaryRates();
  c.setpoint_timeout_s = 1.0f / 64.0f;  // must exceed one exchange period
  ParameterKey bad = ParameterKey::kNone;
  EXPECT_EQ(ValidateConfig(c, bad), ParameterStatus::kInconsistent);
  EXPECT_EQ(bad, ParameterKey::kSetpointTimeoutS);
  c.setpoint_timeout_s = std::nextafter(1.0f / 64.0f, 1.0f);
  EXPECT_EQ(ValidateConfig(c, bad), ParameterStatus::kOk) << protocol::Name(bad);
}

TEST(WinchConfigRelationEdges, AHeartbeatTimeoutOfExactlyOneControlPeriodIsInconsistent) {
  WinchConfig c = BinaryRates();
  c.heartbeat_timeout_s = 1.0f / 128.0f;
  ParameterKey bad = ParameterKey::kNone;
  EXPECT_EQ(ValidateConfig(c, bad), ParameterStatus::kInconsistent);
  EXPECT_EQ(bad, ParameterKey::kHeartbeatTimeoutS);
}

TEST(WinchConfigRelationEdges, ExchangeRateEqualToTheControlRateIsAccepted) {
  WinchConfig c = BinaryRates();
  c.exchange_rate_hz = 128.0f;
  ParameterKey bad = ParameterKey::kNone;
  EXPECT_EQ(ValidateConfig(c, bad), ParameterStatus::kOk) << protocol::Name(bad);
  c.exchange_rate_hz = std::nextafter(128.0f, 1000.0f);
  EXPECT_EQ(ValidateConfig(c, bad), ParameterStatus::kInconsistent);
  EXPECT_EQ(bad, ParameterKey::kExchangeRateHz);
}

}  // namespace
}  // namespace cdpr::winch
