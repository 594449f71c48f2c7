// Each relation between configuration fields at its edge: the value just inside holds, the value one float
// step outside is kInconsistent naming the key a fix would change. Rates of powers of two make the edges of
// the timeout relations exact products (timeout * rate = 1 exactly), so no float rounding decides them.
#include <gtest/gtest.h>

#include <cmath>

#include "winch/config.h"

namespace cdpr::winch {
namespace {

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
