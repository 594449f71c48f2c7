#include "scenario_self_calibration.h"

#include <cmath>
#include <limits>

namespace cdpr::sim {
namespace {

constexpr const char* kPrefix = "scenario: self_calibration: ";

// `count` numbers in [lo, hi] (whole numbers when `whole`), or false naming the key.
bool NumberList(const Object& o, const char* key, int count, double lo, double hi, bool whole, double* out,
                std::string* error) {
  const Json* v = o.Get(key);
  if (v == nullptr) return true;
  bool ok = v->is_array() && static_cast<int>(v->size()) == count;
  for (int k = 0; ok && k < count; ++k) {
    const Json& x = (*v)[static_cast<std::size_t>(k)];
    ok = x.is_number() && std::isfinite(x.get<double>()) && x.get<double>() >= lo && x.get<double>() <= hi &&
         (!whole || x.get<double>() == std::floor(x.get<double>()));
    if (ok) out[k] = x.get<double>();
  }
  if (!ok) {
    *error = std::string(kPrefix) + "'" + key + "' must be " + std::to_string(count) + (whole ? " whole" : "") +
             " numbers in [" + Format(lo) + ", " + Format(hi) + "], not " + v->dump().substr(0, 60);
  }
  return ok;
}

bool Whole(double v) { return v == std::floor(v); }

bool ReadBox(const Object& o, const char* key, robot::Vector3* lo, robot::Vector3* hi, std::string* error) {
  double b[6] = {lo->x(), lo->y(), lo->z(), hi->x(), hi->y(), hi->z()};
  if (!NumberList(o, key, 6, -1000, 1000, false, b, error)) return false;
  if (!(b[0] < b[3] && b[1] < b[4] && b[2] < b[5])) {
    *error = std::string(kPrefix) + "'" + key + "' = [x0, y0, z0, x1, y1, z1] needs x0 < x1, y0 < y1, z0 < z1";
    return false;
  }
  *lo = robot::Vector3(b[0], b[1], b[2]);
  *hi = robot::Vector3(b[3], b[4], b[5]);
  return true;
}

bool ReadGaugeOffsets(const Object& o, SelfCalibrationConfig* c, std::string* error) {
  const Json* g = o.Get("plant_gauge_offsets");
  if (g == nullptr) return true;
  if (!g->is_object()) {
    *error = std::string(kPrefix) + "'plant_gauge_offsets' must be an object";
    return false;
  }
  const Object go(*g, std::string(kPrefix) + "plant_gauge_offsets: ",
                  {"seed", "tension_max_n", "slope_max_rad", "tension_gain_max"});
  double seed = static_cast<double>(c->offset_seed);
  if (!go.RefuseUnknownKeys(error) ||
      !Numbers(go,
               {{"seed", &seed, 0, 1e15, false},
                // The envelope's are 30 N and 2 mrad; a gauge offset beyond 1 kN or 0.1 rad is a broken gauge.
                {"tension_max_n", &c->tension_offset_max_n, 0, 1000, false},
                {"slope_max_rad", &c->slope_offset_max_rad, 0, 0.1, false},
                // The envelope's is 1 %; beyond 50 % a gauge measures something else.
                {"tension_gain_max", &c->tension_gain_max, 0, 0.5, false}},
               error)) {
    return false;
  }
  if (!Whole(seed)) {
    *error = std::string(kPrefix) + "plant_gauge_offsets: 'seed' = " + Format(seed) + " must be a whole number";
    return false;
  }
  c->offset_seed = static_cast<std::uint64_t>(seed);
  return true;
}

}  // namespace

bool ReadSelfCalibration(const Json& j, SelfCalibrationConfig* out, std::string* error) {
  if (!j.is_object()) {
    *error = "scenario: 'self_calibration' must be an object";
    return false;
  }
  const Object o(j, kPrefix,
                 {"poses", "candidate_box_m", "candidate_grid", "candidate_tilt_deg", "tension_margin_n",
                  "candidate_mass_factor_max", "hold_s", "settle_s", "speed_m_per_s", "held_out", "held_out_box_m",
                  "held_out_tilt_deg", "held_out_seed", "solve_sensor_offsets", "solve_gauge_gains",
                  "design_for_static_error", "max_iterations", "plant_gauge_offsets"});
  if (!o.RefuseUnknownKeys(error)) return false;
  SelfCalibrationConfig c;
  double poses = c.poses, held_out = c.held_out, seed = static_cast<double>(c.held_out_seed);
  double iterations = c.max_iterations;
  double grid[3] = {static_cast<double>(c.candidate_grid(0)), static_cast<double>(c.candidate_grid(1)),
                    static_cast<double>(c.candidate_grid(2))};
  const double big = std::numeric_limits<double>::infinity();
  if (!Numbers(o,
               {// The solver refuses too few poses itself, naming the count (calibration/solver.h).
                {"poses", &poses, 1, 10000, false},
                {"candidate_tilt_deg", &c.candidate_tilt_deg, 0, 30, false},
                {"tension_margin_n", &c.tension_margin_n, 0, 1e5, false},
                {"candidate_mass_factor_max", &c.candidate_mass_factor_max, 1, 2, false},
                {"hold_s", &c.hold_s, 0, big, true},
                {"settle_s", &c.settle_s, 0, big, false},
                // Above the winches' 2 m/s drum speed no CDPR moves between calibration poses.
                {"speed_m_per_s", &c.speed_m_per_s, 0, 2, true},
                {"held_out", &held_out, 1, 1000, false},
                {"held_out_tilt_deg", &c.held_out_tilt_deg, 0, 30, false},
                {"held_out_seed", &seed, 0, 1e15, false},
                {"max_iterations", &iterations, 1, 10000, false}},
               error) ||
      !NumberList(o, "candidate_grid", 3, 2, 100, true, grid, error) ||
      !ReadBox(o, "candidate_box_m", &c.candidate_box_lo, &c.candidate_box_hi, error) ||
      !ReadBox(o, "held_out_box_m", &c.held_out_box_lo, &c.held_out_box_hi, error) || !ReadGaugeOffsets(o, &c, error)) {
    return false;
  }
  for (auto [name, v] : {std::pair<const char*, double>{"poses", poses},
                         {"held_out", held_out},
                         {"held_out_seed", seed},
                         {"max_iterations", iterations}}) {
    if (!Whole(v)) {
      *error = std::string(kPrefix) + "'" + name + "' = " + Format(v) + " must be a whole number";
      return false;
    }
  }
  if (!(c.settle_s < c.hold_s)) {
    *error = std::string(kPrefix) + "settle_s = " + Format(c.settle_s) +
             " s must be shorter than hold_s = " + Format(c.hold_s) + " s (no part of the hold would be averaged)";
    return false;
  }
  for (auto [name, flag] : {std::pair<const char*, bool*>{"solve_sensor_offsets", &c.solve_sensor_offsets},
                            {"solve_gauge_gains", &c.solve_gauge_gains},
                            {"design_for_static_error", &c.design_for_static_error}}) {
    if (const Json* b = o.Get(name)) {
      if (!b->is_boolean()) {
        *error = std::string(kPrefix) + "'" + name + "' must be true or false, not " + b->dump().substr(0, 60);
        return false;
      }
      *flag = b->get<bool>();
    }
  }
  c.poses = static_cast<int>(poses);
  c.held_out = static_cast<int>(held_out);
  c.held_out_seed = static_cast<std::uint64_t>(seed);
  c.max_iterations = static_cast<int>(iterations);
  c.candidate_grid = Eigen::Vector3i(static_cast<int>(grid[0]), static_cast<int>(grid[1]), static_cast<int>(grid[2]));
  c.enabled = true;
  *out = c;
  return true;
}

}  // namespace cdpr::sim
