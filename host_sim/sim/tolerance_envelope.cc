#include "sim/tolerance_envelope.h"

#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>

#include "json_object.h"
#include "robot/robot_model.h"
#include "sim/random.h"

namespace cdpr::sim {
namespace {

// What the simulator models, per key: beyond these a range is a mistake, not a tolerance. The EA0 factor is
// model_axial_stiffness_factor's range; the delay is interpolated within one control period (sensor_model.h),
// which ApplyToleranceSample checks against the scenario's rate.
struct RangeKey {
  const char* key;
  ToleranceRange* out;
  double lowest, highest;
};

// One tolerance's object at `key` of `top`: an object of the `known` keys with every `required` one present
// and "source" a string. false with `error` when it is not; true with `out` empty when the key is absent.
bool OpenTolerance(const Object& top, const char* key, const std::vector<std::string_view>& known,
                   std::initializer_list<const char*> required, std::optional<Object>* out, std::string* error) {
  out->reset();
  const Json* j = top.Get(key);
  if (j == nullptr) return true;
  const std::string where = top.prefix() + key + ": ";
  if (!j->is_object()) {
    std::string keys;
    for (std::string_view k : known) keys += (keys.empty() ? "\"" : ", \"") + std::string(k) + "\"";
    *error = where + "expected {" + keys + "}";
    return false;
  }
  out->emplace(*j, where, known);
  if (!(*out)->RefuseUnknownKeys(error) || !(*out)->RefuseNonStrings({"source"}, error)) return false;
  for (const char* k : required) {
    if (!(*out)->Has(k)) {
      *error = where + "'" + k + "' missing (every tolerance names its source or reason)";
      return false;
    }
  }
  return true;
}

bool ReadRange(const Object& top, const RangeKey& k, std::string* error) {
  std::optional<Object> part;
  if (!OpenTolerance(top, k.key, {"min", "max", "source"}, {"min", "max", "source"}, &part, error)) return false;
  if (!part) return true;  // absent: no tolerance (the nominal value)
  const Object& o = *part;
  const std::string& where = o.prefix();
  ToleranceRange r;
  r.given = true;
  if (!Numbers(o, {{"min", &r.min, k.lowest, k.highest, false}, {"max", &r.max, k.lowest, k.highest, false}}, error)) {
    return false;
  }
  if (r.min > r.max) {
    *error = where + "min = " + Format(r.min) + " > max = " + Format(r.max);
    return false;
  }
  *k.out = r;
  return true;
}

bool ReadProbability(const Object& o, double* out, std::string* error) {
  return Numbers(o, {{"probability", out, 0, 1, false}}, error);
}

bool ReadRestart(const Object& top, ToleranceEnvelope* e, std::string* error) {
  std::optional<Object> part;
  if (!OpenTolerance(top, "winch_restart", {"probability", "down_s", "source"}, {"source"}, &part, error)) {
    return false;
  }
  if (!part) return true;
  const Object& o = *part;
  // A winch down for more than a minute is a repair, not a restart.
  return ReadProbability(o, &e->restart_probability, error) &&
         ReadRange(o, {"down_s", &e->restart_down_s, 0, 60}, error);
}

bool ReadGaugeFailure(const Object& top, ToleranceEnvelope* e, std::string* error) {
  std::optional<Object> part;
  if (!OpenTolerance(top, "gauge_failure", {"probability", "kinds", "noisy_n", "drift_n_per_s", "source"}, {"source"},
                     &part, error)) {
    return false;
  }
  if (!part) return true;
  const Object& o = *part;
  const std::string& where = o.prefix();
  if (!ReadProbability(o, &e->gauge_failure_probability, error) ||
      !ReadRange(o, {"noisy_n", &e->gauge_noisy_n, 0, 1000}, error) ||
      !ReadRange(o, {"drift_n_per_s", &e->gauge_drift_n_per_s, -1000, 1000}, error)) {
    return false;
  }
  e->gauge_failure_kinds.clear();
  if (const Json* kinds = o.Get("kinds")) {
    if (!kinds->is_array()) {
      *error = where + "'kinds' must be a list of \"noisy\", \"drift\", \"stuck\"";
      return false;
    }
    for (const Json& k : *kinds) {
      const std::string name = k.is_string() ? k.get<std::string>() : k.dump();
      if (name == "noisy") e->gauge_failure_kinds.push_back(SensorFailure::kNoisy);
      else if (name == "drift") e->gauge_failure_kinds.push_back(SensorFailure::kDrifting);
      else if (name == "stuck") e->gauge_failure_kinds.push_back(SensorFailure::kStuck);
      else {
        *error = where + "kinds: '" + name + "' is not noisy, drift or stuck";
        return false;
      }
    }
  }
  if (e->gauge_failure_probability > 0 && e->gauge_failure_kinds.empty()) {
    *error = where + "probability = " + Format(e->gauge_failure_probability) + " with no 'kinds'";
    return false;
  }
  return true;
}

// The streams of one sample: one per quantity and cable, so that no draw depends on another's range.
enum Stream : std::uint64_t {
  kStiffness = 1,
  kMass,
  kTensionNoise,
  kTensionOffset,
  kTensionGain,
  kSlopeNoise,
  kSlopeOffset,
  kEncoderZero,
  kDelay,
  kRestart,
  kGaugeFailure,
};

// Uniform in `r`, the next draw of `random`.
double Within(const ToleranceRange& r, Random* random) { return r.min + (r.max - r.min) * random->Uniform(); }

// Uniform in `r` from its own stream, or `nominal` when the envelope has no such tolerance.
double Draw(const ToleranceRange& r, double nominal, std::uint64_t seed, std::uint64_t node, Stream stream) {
  if (!r.given) return nominal;
  Random random(StreamSeed(seed, node, stream));
  return Within(r, &random);
}

// Which one of `count` (1..count), or 0 when the event does not happen (probability p).
int DrawEvent(double p, int count, Random* random) {
  if (!(random->Uniform() < p)) return 0;
  return 1 + std::min(count - 1, static_cast<int>(random->Uniform() * count));
}

std::string KindName(SensorFailure k) {
  switch (k) {
    case SensorFailure::kNoisy: return "noisy";
    case SensorFailure::kDrifting: return "drift";
    case SensorFailure::kStuck: return "stuck";
    default: return "none";
  }
}

std::int64_t Ns(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }

}  // namespace

bool ParseToleranceEnvelope(std::string_view json_text, const std::string& source_name, ToleranceEnvelope* out,
                            std::string* error) {
  Json j;
  try {
    j = Json::parse(json_text);
  } catch (const std::exception& e) {
    *error = "tolerances: '" + source_name + "' is not JSON: " + e.what();
    return false;
  }
  if (!j.is_object()) {
    *error = "tolerances: '" + source_name + "' is not a JSON object";
    return false;
  }
  ToleranceEnvelope e;
  e.source_name = source_name;
  const Object top(j, "tolerances '" + source_name + "': ",
                   {"description", "axial_stiffness_factor", "mass_factor", "tension_noise_n", "tension_offset_n",
                    "tension_gain_error", "slope_noise_rad", "slope_offset_rad", "encoder_zero_m", "sensor_delay_s",
                    "event_window", "winch_restart", "gauge_failure"});
  if (!top.RefuseUnknownKeys(error) || !top.RefuseNonStrings({"description"}, error)) return false;
  const RangeKey ranges[] = {
      {"axial_stiffness_factor", &e.axial_stiffness_factor, 0.1, 10},
      {"mass_factor", &e.mass_factor, 0.1, 10},
      {"tension_noise_n", &e.tension_noise_n, 0, 1000},
      {"tension_offset_n", &e.tension_offset_n, -1e4, 1e4},
      {"tension_gain_error", &e.tension_gain_error, -0.5, 0.5},
      {"slope_noise_rad", &e.slope_noise_rad, 0, 0.1},
      {"slope_offset_rad", &e.slope_offset_rad, -0.1, 0.1},
      {"encoder_zero_m", &e.encoder_zero_m, -1, 1},
      {"sensor_delay_s", &e.sensor_delay_s, 0, 1},
      {"event_window", &e.event_window, 0, 1},
  };
  for (const RangeKey& k : ranges) {
    if (!ReadRange(top, k, error)) return false;
  }
  if (!ReadRestart(top, &e, error) || !ReadGaugeFailure(top, &e, error)) return false;
  *out = e;
  return true;
}

bool LoadToleranceEnvelope(const std::string& path, ToleranceEnvelope* out, std::string* error) {
  std::ifstream f(path);
  if (!f) {
    *error = "tolerances: cannot read '" + path + "'";
    return false;
  }
  std::stringstream text;
  text << f.rdbuf();
  return ParseToleranceEnvelope(text.str(), path, out, error);
}

std::string ToleranceEnvelopePath(const Scenario& scenario) {
  const auto beside_robots = [](const std::string& file) {
    return file.find('/') == std::string::npos ? robot::SharedDataPath(file) : file;
  };
  if (scenario.tolerances_file == kNoTolerances) return "";
  if (!scenario.tolerances_file.empty()) return beside_robots(scenario.tolerances_file);
  std::string robot = beside_robots(scenario.robot_file);
  const std::size_t dot = robot.rfind('.');
  const std::string path = (dot == std::string::npos ? robot : robot.substr(0, dot)) + "_tolerances.json";
  return std::ifstream(path).good() ? path : std::string();
}

ToleranceSample DrawToleranceSample(const ToleranceEnvelope& e, const PlantSensorSpecs& nominal, int cable_count,
                                    std::uint64_t seed) {
  ToleranceSample s;
  s.seed = seed;
  s.envelope = e.source_name;
  s.cable_count = cable_count;
  s.mass_factor = Draw(e.mass_factor, 1.0, seed, 0, kMass);
  for (int i = 0; i < cable_count; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const std::uint64_t node = k + 1;
    s.axial_stiffness_factor[k] = Draw(e.axial_stiffness_factor, 1.0, seed, node, kStiffness);
    WinchSensorTruth& t = s.sensors[k];
    t.tension = nominal.tension;
    t.tension.noise_stddev = Draw(e.tension_noise_n, nominal.tension.noise_stddev, seed, node, kTensionNoise);
    t.tension.offset = Draw(e.tension_offset_n, nominal.tension.offset, seed, node, kTensionOffset);
    t.tension.gain_error = Draw(e.tension_gain_error, nominal.tension.gain_error, seed, node, kTensionGain);
    t.slope = nominal.slope;
    t.slope.noise_stddev = Draw(e.slope_noise_rad, nominal.slope.noise_stddev, seed, node, kSlopeNoise);
    t.slope.offset = Draw(e.slope_offset_rad, nominal.slope.offset, seed, node, kSlopeOffset);
    t.encoder_zero_error_m = Draw(e.encoder_zero_m, 0.0, seed, node, kEncoderZero);
    const double nominal_delay_s = static_cast<double>(nominal.tension.delay_ns) * 1e-9;
    const std::int64_t delay_ns = Ns(Draw(e.sensor_delay_s, nominal_delay_s, seed, node, kDelay));
    t.tension.delay_ns = delay_ns;
    t.slope.delay_ns = delay_ns;
  }
  Random restart(StreamSeed(seed, 0, kRestart));
  s.restart_node = DrawEvent(e.restart_probability, cable_count, &restart);
  s.restart_at_fraction = Within(e.event_window, &restart);
  s.restart_down_s = Within(e.restart_down_s, &restart);
  if (s.restart_node == 0) s.restart_at_fraction = s.restart_down_s = 0;
  Random gauge(StreamSeed(seed, 0, kGaugeFailure));
  s.gauge_failure_node = DrawEvent(e.gauge_failure_probability, cable_count, &gauge);
  if (s.gauge_failure_node > 0) {
    const std::size_t n = e.gauge_failure_kinds.size();
    s.gauge_failure_kind = e.gauge_failure_kinds[std::min(n - 1, static_cast<std::size_t>(gauge.Uniform() * n))];
    s.gauge_failure_at_fraction = Within(e.event_window, &gauge);
    s.gauge_noisy_n = Within(e.gauge_noisy_n, &gauge);
    s.gauge_drift_n_per_s = Within(e.gauge_drift_n_per_s, &gauge);
  }
  return s;
}

bool ApplyToleranceSample(const ToleranceSample& sample, double motion_start_s, double motion_end_s, Scenario* scenario,
                          std::string* error) {
  Scenario& s = *scenario;
  const std::string where = "tolerance sample " + std::to_string(sample.seed) + " of '" + sample.envelope + "': ";
  if (s.carried_mass_kg > 0) {
    *error = where + "the scenario's carried_mass_kg = " + Format(s.carried_mass_kg) +
             " kg and the sample's mass_factor would both set the carried mass";
    return false;
  }
  if (s.tolerance_events && sample.restart_node > 0 && s.faults.kill_node > 0) {
    *error = where + "its restart of winch " + std::to_string(sample.restart_node) + " and the killed winch " +
             std::to_string(s.faults.kill_node) + " (--kill-winch) cannot be injected together";
    return false;
  }
  const double control_period_s = 1.0 / s.control_rate_hz;
  for (int i = 0; i < sample.cable_count; ++i) {
    const double delay_s = static_cast<double>(sample.sensors[static_cast<std::size_t>(i)].tension.delay_ns) * 1e-9;
    if (delay_s > control_period_s * (1 + 1e-9)) {
      *error = where + "winch " + std::to_string(i + 1) + "'s sensor delay " + Format(delay_s) +
               " s is more than the control period " + Format(control_period_s) +
               " s, the most the sensor model interpolates";
      return false;
    }
  }
  s.carried_mass_kg = sample.mass_factor * s.mass_kg;
  s.plant_axial_stiffness_factor = sample.axial_stiffness_factor;
  s.per_winch_sensors = true;
  s.winch_sensors = sample.sensors;
  // The fault schedule acts on control ticks: every time is a whole number of control periods.
  const double period_ns = 1e9 / s.control_rate_hz;
  const auto on_tick = [&](double t_s) {
    return static_cast<std::int64_t>(std::llround(std::round(t_s * 1e9 / period_ns) * period_ns));
  };
  const auto at = [&](double fraction) { return on_tick(motion_start_s + fraction * (motion_end_s - motion_start_s)); };
  if (!s.tolerance_events) return true;  // the truth without its restart and gauge failure
  if (sample.restart_node > 0) {
    s.faults.kill_node = sample.restart_node;
    s.faults.kill_at_ns = at(sample.restart_at_fraction);
    s.faults.restart_after_ns = on_tick(sample.restart_down_s);
  }
  if (sample.gauge_failure_node > 0) {
    SensorFault f;
    f.node = sample.gauge_failure_node;
    f.channel = SensorFault::Channel::kTension;
    f.failure.kind = sample.gauge_failure_kind;
    f.failure.from_ns = at(sample.gauge_failure_at_fraction);
    f.failure.noisy_stddev = sample.gauge_noisy_n;
    f.failure.drift_per_s = sample.gauge_drift_n_per_s;
    s.faults.sensors.push_back(f);
  }
  return true;
}

std::string ToleranceSampleJson(const ToleranceSample& sample, const Scenario& applied) {
  Json j;
  j["seed"] = sample.seed;
  j["envelope"] = sample.envelope;
  j["mass_factor"] = sample.mass_factor;
  j["carried_mass_kg"] = applied.carried_mass_kg;
  Json cables = Json::array();
  for (int i = 0; i < sample.cable_count; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const WinchSensorTruth& t = sample.sensors[k];
    cables.push_back({{"axial_stiffness_factor", sample.axial_stiffness_factor[k]},
                      {"tension_noise_n", t.tension.noise_stddev},
                      {"tension_offset_n", t.tension.offset},
                      {"tension_gain_error", t.tension.gain_error},
                      {"slope_noise_rad", t.slope.noise_stddev},
                      {"slope_offset_rad", t.slope.offset},
                      {"encoder_zero_m", t.encoder_zero_error_m},
                      {"sensor_delay_s", static_cast<double>(t.tension.delay_ns) * 1e-9}});
  }
  j["cables"] = cables;
  // Its events as drawn and whether the run injected them (scenario "tolerance_events").
  j["events_injected"] = applied.tolerance_events;
  j["restart"] =
      sample.restart_node == 0
          ? Json(nullptr)
          : Json{{"node", sample.restart_node},
                 {"at_s", applied.tolerance_events ? Json(static_cast<double>(applied.faults.kill_at_ns) * 1e-9)
                                                   : Json(nullptr)},
                 {"down_s", sample.restart_down_s}};
  Json gauge = nullptr;
  if (sample.gauge_failure_node > 0 && !applied.tolerance_events) {
    gauge = Json{{"node", sample.gauge_failure_node}, {"kind", KindName(sample.gauge_failure_kind)}};
  }
  for (const SensorFault& f : applied.faults.sensors) {
    if (sample.gauge_failure_node == 0 || f.node != sample.gauge_failure_node) continue;
    gauge = Json{{"node", f.node},
                 {"kind", KindName(f.failure.kind)},
                 {"at_s", static_cast<double>(f.failure.from_ns) * 1e-9},
                 {"noisy_n", f.failure.noisy_stddev},
                 {"drift_n_per_s", f.failure.drift_per_s}};
  }
  j["gauge_failure"] = gauge;
  return j.dump();
}

}  // namespace cdpr::sim
