#include "sim/plant_errors.h"

#include <cmath>

#include "json_object.h"
#include "sim/random.h"

namespace cdpr::sim {

namespace {

// The ranges, and why: a pulley misplaced by more than 1 m, or a drum homed 1 m off, is a wrong robot file
// rather than a tolerance (the tolerance envelope bounds encoder_zero_m alike); EA0 as the scenario's
// model_axial_stiffness_factor; a cable weighing half or twice its datasheet value is another cable.
constexpr double kOffsetMaxM = 1.0;
constexpr double kFactorMin = 0.1, kFactorMax = 10.0;
constexpr double kWeightFactorMin = 0.5, kWeightFactorMax = 2.0;
// Sigmas: a draw stays inside the ranges above to 5 sigma.
constexpr double kSigmaMaxM = 0.2;
constexpr double kWeightSigmaMax = 0.1;

enum Stream : std::uint64_t { kOffsetX = 1, kOffsetY, kOffsetZ, kZero, kStiffness, kWeight };

bool ReadExplicit(const Json& cables, PlantErrors* out, std::string* error) {
  if (!cables.is_array() || cables.empty() || cables.size() > static_cast<std::size_t>(kMaxPlantErrorCables)) {
    *error = "scenario: plant_errors: 'cables' must be a list of 1 to " + std::to_string(kMaxPlantErrorCables) +
             " objects, one per cable";
    return false;
  }
  for (std::size_t k = 0; k < cables.size(); ++k) {
    const std::string prefix = "scenario: plant_errors: cable " + std::to_string(k + 1) + ": ";
    if (!cables[k].is_object()) {
      *error = prefix + "must be an object";
      return false;
    }
    const Object o(cables[k], prefix,
                   {"exit_point_offset_m", "encoder_zero_m", "axial_stiffness_factor", "weight_per_length_factor"});
    if (!o.RefuseUnknownKeys(error)) return false;
    CableError& c = out->cable[k];
    if (const Json* a = o.Get("exit_point_offset_m")) {
      if (!a->is_array() || a->size() != 3) {
        *error = prefix + "'exit_point_offset_m' must be [x, y, z] in m";
        return false;
      }
      for (int d = 0; d < 3; ++d) {
        const Json& v = (*a)[static_cast<std::size_t>(d)];
        const double x = v.is_number() ? v.get<double>() : std::nan("");
        if (!std::isfinite(x) || std::fabs(x) > kOffsetMaxM) {
          *error = prefix + "'exit_point_offset_m'[" + std::to_string(d) +
                   "] = " + (v.is_number() ? Format(x) : v.dump()) + " is outside [-1, 1] m";
          return false;
        }
        c.exit_point_offset_m(d) = x;
      }
    }
    if (!Numbers(o,
                 {{"encoder_zero_m", &c.encoder_zero_error_m, -kOffsetMaxM, kOffsetMaxM, false},
                  {"axial_stiffness_factor", &c.axial_stiffness_factor, kFactorMin, kFactorMax, false},
                  {"weight_per_length_factor", &c.weight_per_length_factor, kWeightFactorMin, kWeightFactorMax, false}},
                 error)) {
      return false;
    }
  }
  out->explicit_cable_count = static_cast<int>(cables.size());
  out->source = "explicit";
  return true;
}

bool ReadDrawn(const Object& o, PlantErrors* out, std::string* error) {
  const Json* seed = o.Get("seed");
  if (!seed->is_number_unsigned()) {
    *error = o.prefix() + "'seed' = " + seed->dump() + " must be an integer >= 0";
    return false;
  }
  PlantErrorSigmas s;
  if (!Numbers(o,
               {{"exit_point_sigma_m", &s.exit_point_sigma_m, 0, kSigmaMaxM, false},
                {"encoder_zero_sigma_m", &s.encoder_zero_sigma_m, 0, kSigmaMaxM, false},
                {"weight_per_length_factor_sigma", &s.weight_per_length_factor_sigma, 0, kWeightSigmaMax, false}},
               error)) {
    return false;
  }
  if (const Json* r = o.Get("axial_stiffness_factor_range")) {
    const bool pair = r->is_array() && r->size() == 2 && (*r)[0].is_number() && (*r)[1].is_number();
    const double lo = pair ? (*r)[0].get<double>() : 0, hi = pair ? (*r)[1].get<double>() : 0;
    if (!pair || !(lo >= kFactorMin) || !(hi <= kFactorMax) || !(lo <= hi)) {
      *error = o.prefix() + "'axial_stiffness_factor_range' = " + r->dump() +
               " must be [min, max] with 0.1 <= min <= max <= 10";
      return false;
    }
    s.axial_stiffness_factor_min = lo;
    s.axial_stiffness_factor_max = hi;
  }
  *out = DrawPlantErrors(s, seed->get<std::uint64_t>());
  return true;
}

}  // namespace

bool ParsePlantErrors(const std::string& json_text, PlantErrors* out, std::string* error) {
  const Json j = Json::parse(json_text, nullptr, false);
  if (!j.is_object()) {
    *error = "scenario: 'plant_errors' must be an object";
    return false;
  }
  const Object o(j, "scenario: plant_errors: ",
                 {"description", "cables", "seed", "exit_point_sigma_m", "encoder_zero_sigma_m",
                  "axial_stiffness_factor_range", "weight_per_length_factor_sigma"});
  if (!o.RefuseUnknownKeys(error) || !o.RefuseNonStrings({"description"}, error)) return false;
  const bool has_cables = o.Has("cables"), has_seed = o.Has("seed");
  if (has_cables == has_seed) {
    *error = "scenario: plant_errors: give either 'cables' (explicit errors) or 'seed' with sigmas, not " +
             std::string(has_cables ? "both" : "neither");
    return false;
  }
  if (has_cables && (o.Has("exit_point_sigma_m") || o.Has("encoder_zero_sigma_m") ||
                     o.Has("axial_stiffness_factor_range") || o.Has("weight_per_length_factor_sigma"))) {
    *error = "scenario: plant_errors: sigmas are for drawn errors ('seed'), not with explicit 'cables'";
    return false;
  }
  PlantErrors e;
  if (has_cables ? !ReadExplicit(*o.Get("cables"), &e, error) : !ReadDrawn(o, &e, error)) return false;
  e.given = true;
  *out = e;
  return true;
}

PlantErrors DrawPlantErrors(const PlantErrorSigmas& s, std::uint64_t seed) {
  PlantErrors e;
  e.given = true;
  e.source = "seed " + std::to_string(seed);
  for (int i = 0; i < kMaxPlantErrorCables; ++i) {
    const std::uint64_t node = static_cast<std::uint64_t>(i) + 1;
    CableError& c = e.cable[static_cast<std::size_t>(i)];
    for (int d = 0; d < 3; ++d) {
      Random r(StreamSeed(seed, node, kOffsetX + static_cast<std::uint64_t>(d)));
      c.exit_point_offset_m(d) = s.exit_point_sigma_m * r.Normal();
    }
    Random zero(StreamSeed(seed, node, kZero));
    c.encoder_zero_error_m = s.encoder_zero_sigma_m * zero.Normal();
    Random stiffness(StreamSeed(seed, node, kStiffness));
    c.axial_stiffness_factor = s.axial_stiffness_factor_min +
                               (s.axial_stiffness_factor_max - s.axial_stiffness_factor_min) * stiffness.Uniform();
    Random weight(StreamSeed(seed, node, kWeight));
    c.weight_per_length_factor = 1 + s.weight_per_length_factor_sigma * weight.Normal();
  }
  return e;
}

bool ApplyPlantErrors(const PlantErrors& errors, robot::RobotModel* plant, std::string* error) {
  if (!errors.given) return true;
  const int m = plant->cable_count;
  if (errors.explicit_cable_count > 0 && errors.explicit_cable_count != m) {
    *error = "plant_errors: " + std::to_string(errors.explicit_cable_count) + " cables given, the robot '" +
             plant->name + "' has " + std::to_string(m);
    return false;
  }
  for (int i = 0; i < m; ++i) {
    const CableError& c = errors.cable[static_cast<std::size_t>(i)];
    if (!(c.axial_stiffness_factor > 0) || !(c.weight_per_length_factor > 0)) {
      *error = "plant_errors: cable " + std::to_string(i + 1) + ": factors must be > 0 (EA0 " +
               Format(c.axial_stiffness_factor) + ", weight " + Format(c.weight_per_length_factor) + ")";
      return false;
    }
    plant->exit_points_m.col(i) += c.exit_point_offset_m;
    plant->axial_stiffness_factor(i) *= c.axial_stiffness_factor;
    plant->weight_per_length_factor(i) *= c.weight_per_length_factor;
  }
  return true;
}

void ApplyEncoderZeroErrors(const PlantErrors& errors, int cable_count, const WinchSensorTruth& nominal,
                            bool* per_winch_sensors, WinchSensorTruth* sensors) {
  if (!errors.given) return;
  if (!*per_winch_sensors) {
    for (int i = 0; i < cable_count; ++i) sensors[i] = nominal;
    *per_winch_sensors = true;
  }
  for (int i = 0; i < cable_count; ++i) {
    sensors[i].encoder_zero_error_m += errors.cable[static_cast<std::size_t>(i)].encoder_zero_error_m;
  }
}

}  // namespace cdpr::sim
