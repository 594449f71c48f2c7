#include "robot/robot_model.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string_view>

namespace cdpr::robot {
namespace {

using Json = nlohmann::json;

struct Reader {
  std::string* error;
  Status status = Status::kOk;

  bool Fail(Status s, const std::string& message) {
    if (status == Status::kOk) {
      status = s;
      if (error != nullptr) *error = message;
    }
    return false;
  }

  const Json* Find(const Json& object, const std::string& key, const std::string& where) {
    if (!object.is_object() || !object.contains(key)) {
      Fail(Status::kMissingKey, "missing key '" + where + key + "'");
      return nullptr;
    }
    return &object.at(key);
  }

  bool Number(const Json& object, const std::string& key, const std::string& where, double* out) {
    const Json* v = Find(object, key, where);
    if (v == nullptr) return false;
    if (!v->is_number()) return Fail(Status::kBadValue, "'" + where + key + "' is not a number");
    const double d = v->get<double>();
    if (!std::isfinite(d)) return Fail(Status::kBadValue, "'" + where + key + "' is not finite");
    *out = d;
    return true;
  }

  bool Positive(const Json& object, const std::string& key, const std::string& where, double* out) {
    if (!Number(object, key, where, out)) return false;
    if (!(*out > 0)) {
      return Fail(Status::kBadValue, "'" + where + key + "' = " + std::to_string(*out) + " must be > 0");
    }
    return true;
  }

  bool Point(const Json& v, const std::string& name, Vector3* out) {
    if (!v.is_array() || v.size() != 3) return Fail(Status::kBadValue, "'" + name + "' is not a 3-vector");
    for (int k = 0; k < 3; ++k) {
      if (!v[static_cast<std::size_t>(k)].is_number()) {
        return Fail(Status::kBadValue, "'" + name + "' has a non-number");
      }
      (*out)(k) = v[static_cast<std::size_t>(k)].get<double>();
      if (!std::isfinite((*out)(k))) return Fail(Status::kBadValue, "'" + name + "' is not finite");
    }
    return true;
  }

  bool Points(const Json& object, const std::string& key, int* count, Eigen::Matrix<double, 3, kMaxCables>* out) {
    const Json* v = Find(object, key, "");
    if (v == nullptr) return false;
    if (!v->is_array() || v->empty()) return Fail(Status::kBadValue, "'" + key + "' is not a non-empty array");
    if (v->size() > static_cast<std::size_t>(kMaxCables)) {
      return Fail(Status::kTooManyCables, "'" + key + "' has " + std::to_string(v->size()) + " points, more than " +
                                              std::to_string(kMaxCables));
    }
    for (std::size_t i = 0; i < v->size(); ++i) {
      Vector3 p;
      if (!Point((*v)[i], key + "[" + std::to_string(i) + "]", &p)) return false;
      out->col(static_cast<Eigen::Index>(i)) = p;
    }
    *count = static_cast<int>(v->size());
    return true;
  }
};

bool ReadPlatform(Reader& r, const Json& j, RobotModel* m) {
  if (j.contains("platform")) {  // rigid platform (CoGiRo)
    const Json& p = j.at("platform");
    if (!r.Positive(p, "mass_cad", "platform.", &m->platform.mass_kg)) return false;
    const Json* com = r.Find(p, "center_of_mass_in_platform_frame", "platform.");
    if (com == nullptr || !r.Point(*com, "platform.center_of_mass_in_platform_frame", &m->platform.center_of_mass_m)) {
      return false;
    }
    const Json* inertia = r.Find(p, "inertia_at_com_products_convention", "platform.");
    if (inertia == nullptr) return false;
    if (!inertia->is_array() || inertia->size() != 3) {
      return r.Fail(Status::kBadValue, "'platform.inertia_at_com_products_convention' is not 3x3");
    }
    for (int row = 0; row < 3; ++row) {
      Vector3 line;
      if (!r.Point((*inertia)[static_cast<std::size_t>(row)], "platform.inertia_at_com_products_convention", &line)) {
        return false;
      }
      for (int col = 0; col < 3; ++col) {
        // Off-diagonals are products of inertia (+integral of xy dm): the tensor has them negated.
        m->platform.inertia_at_com_kg_m2(row, col) = row == col ? line(col) : -line(col);
      }
    }
    return true;
  }
  if (!r.Positive(j, "end_effector_mass", "", &m->platform.mass_kg)) return false;  // point mass (camera)
  m->platform.center_of_mass_m.setZero();
  m->platform.inertia_at_com_kg_m2.setZero();
  return true;
}

bool ReadCable(Reader& r, const Json& j, RobotModel* m) {
  const Json* c = r.Find(j, "cable", "");
  if (c == nullptr) return false;
  CableSpec& s = m->cable;
  if (!r.Positive(*c, "linear_density", "cable.", &s.linear_density_kg_per_m)) return false;
  if (c->contains("weight_per_length_w")) {
    if (!r.Positive(*c, "weight_per_length_w", "cable.", &s.weight_per_length_n_per_m)) return false;
    m->gravity_m_per_s2 = s.weight_per_length_n_per_m / s.linear_density_kg_per_m;
  } else {
    if (!r.Positive(*c, "gravity", "cable.", &m->gravity_m_per_s2)) return false;
    s.weight_per_length_n_per_m = s.linear_density_kg_per_m * m->gravity_m_per_s2;
  }
  if (c->contains("young_modulus_E")) {
    if (!r.Positive(*c, "young_modulus_E", "cable.", &s.young_modulus_pa)) return false;
    if (!r.Positive(*c, "cross_section_A0", "cable.", &s.cross_section_m2)) return false;
    s.axial_stiffness_n = s.young_modulus_pa * s.cross_section_m2;
    if (!std::isfinite(s.axial_stiffness_n)) {
      return r.Fail(Status::kBadValue, "cable.young_modulus_E * cable.cross_section_A0 overflows");
    }
  } else {  // described as inextensible
    s.young_modulus_pa = std::numeric_limits<double>::infinity();
    s.cross_section_m2 = 0;
    s.axial_stiffness_n = std::numeric_limits<double>::infinity();
  }
  // A quotient or product of two finite positive numbers can still overflow (or underflow to 0).
  if (!std::isfinite(m->gravity_m_per_s2) || !(m->gravity_m_per_s2 > 0) ||
      !std::isfinite(s.weight_per_length_n_per_m) || !(s.weight_per_length_n_per_m > 0)) {
    return r.Fail(Status::kBadValue, "cable weight per length / linear density (the gravity) = " +
                                         std::to_string(m->gravity_m_per_s2) + " is not a finite positive number");
  }
  // Bounds: CoGiRo keeps them in "cable", the camera robot at the top level.
  const Json& bounds = c->contains("tension_max") ? *c : j;
  if (!r.Positive(bounds, "tension_max", bounds.contains("tension_min_used_in_caspr") ? "cable." : "",
                  &s.tension_max_n)) {
    return false;
  }
  const char* min_key = bounds.contains("tension_min_used_in_caspr") ? "tension_min_used_in_caspr" : "tension_min";
  if (!r.Positive(bounds, min_key, &bounds == c ? "cable." : "", &s.tension_min_n)) return false;
  if (!(s.tension_min_n < s.tension_max_n)) return r.Fail(Status::kBadValue, "tension_min >= tension_max");
  return true;
}

bool ReadWinch(Reader& r, const Json& j, RobotModel* m) {
  if (!j.contains("winch")) return true;
  const Json& w = j.at("winch");
  WinchSpec& s = m->winch;
  if (!r.Positive(w, "drum_radius", "winch.", &s.drum_radius_m)) return false;
  if (!r.Positive(w, "belt_ratio", "winch.", &s.belt_ratio)) return false;
  if (!r.Positive(w, "inertia_at_drum_axis", "winch.", &s.inertia_at_drum_axis_kg_m2)) return false;
  if (!r.Positive(w, "inertia_at_motor_axis", "winch.", &s.inertia_at_motor_axis_kg_m2)) return false;
  s.present = true;
  return true;
}

// The optional "damping" object (DampingSpec): every key optional, each a finite number in its range.
bool ReadDamping(Reader& r, const Json& j, RobotModel* m) {
  DampingSpec& d = m->damping;
  if (j.contains("cable") && j.at("cable").contains("diameter") &&
      !r.Positive(j.at("cable"), "diameter", "cable.", &d.cable_diameter_m)) {
    return false;
  }
  if (!j.contains("damping")) return true;
  const Json& o = j.at("damping");
  if (!o.is_object()) return r.Fail(Status::kBadValue, "'damping' is not an object");
  struct Key {
    const char* name;
    double* value;
    double max;  // beyond it the value is a unit mistake (1 kg/m^3 is air; a 100 m^2 platform is a hall)
  };
  const Key keys[] = {{"air_density", &d.air_density_kg_per_m3, 10},
                      {"cable_diameter", &d.cable_diameter_m, 0.2},
                      {"cable_drag_coefficient", &d.cable_drag_coefficient, 5},
                      {"cable_damping_ratio", &d.cable_damping_ratio, 1},
                      {"cable_damping_frequency_hz", &d.cable_damping_frequency_hz, 1000},
                      {"platform_drag_area", &d.platform_drag_area_m2, 100},
                      {"platform_drag_coefficient", &d.platform_drag_coefficient, 5}};
  for (const auto& item : o.items()) {
    const bool known = item.key() == "source" || std::any_of(std::begin(keys), std::end(keys),
                                                             [&](const Key& k) { return item.key() == k.name; });
    if (!known) return r.Fail(Status::kBadValue, "unknown key 'damping." + item.key() + "'");
  }
  for (const Key& k : keys) {
    if (!o.contains(k.name)) continue;
    if (!r.Number(o, k.name, "damping.", k.value)) return false;
    const bool zero_ok = std::string_view(k.name) != "cable_damping_frequency_hz";
    if (!(*k.value >= 0) || (!zero_ok && !(*k.value > 0)) || *k.value > k.max) {
      return r.Fail(Status::kBadValue, "'damping." + std::string(k.name) + "' = " + std::to_string(*k.value) +
                                           (zero_ok ? " must be in [0, " : " must be in (0, ") + std::to_string(k.max) +
                                           "]");
    }
  }
  return true;
}

}  // namespace

Status LoadRobotModel(const std::string& json_path, RobotModel* out, std::string* error) {
  std::ifstream in(json_path, std::ios::binary);
  std::ostringstream text;
  if (!in || !(text << in.rdbuf())) {
    if (error != nullptr) *error = "cannot read '" + json_path + "'";
    return Status::kFileNotReadable;
  }
  const Status status = ParseRobotModel(text.str(), "'" + json_path + "'", out, error);
  if (status != Status::kOk) return status;
  // The damping's assumed values live beside a robot file that has none of its own (a data file copied from
  // its source stays as the source gives it): <name>_damping.json, {"damping": {...}}.
  const std::size_t dot = json_path.rfind('.');
  const std::string damping_path = (dot == std::string::npos ? json_path : json_path.substr(0, dot)) + "_damping.json";
  std::ifstream damping_in(damping_path, std::ios::binary);
  if (!damping_in || Json::parse(text.str(), nullptr, false).contains("damping")) return Status::kOk;
  std::ostringstream damping_text;
  damping_text << damping_in.rdbuf();
  const Json d = Json::parse(damping_text.str(), nullptr, /*allow_exceptions=*/false);
  Reader r{error};
  if (d.is_discarded() || !d.is_object() || !d.contains("damping") || d.size() != 1) {
    r.Fail(Status::kParseError, "'" + damping_path + "' must be a JSON object with the one key 'damping'");
    return r.status;
  }
  if (!ReadDamping(r, d, out)) {
    if (error != nullptr) error->insert(0, "'" + damping_path + "': ");
    return r.status;
  }
  return Status::kOk;
}

namespace {

// A calibrated file's lists with one number per cable (`name` in messages, `unit` after a value): each must
// pass `accepted`, whose rule `requirement` states. false with the list or the first value refused named.
template <typename Accepted>
bool ReadPerCable(Reader& r, const Json& list, const std::string& name, const char* what, const char* unit,
                  Accepted accepted, const char* requirement, Eigen::Array<double, kMaxCables, 1>* out, int count) {
  if (!list.is_array() || list.size() != static_cast<std::size_t>(count)) {
    return r.Fail(Status::kSizeMismatch,
                  name + " must list one " + what + " per cable (" + std::to_string(count) + ")");
  }
  for (int i = 0; i < count; ++i) {
    const Json& v = list[static_cast<std::size_t>(i)];
    const double x = v.is_number() ? v.get<double>() : std::nan("");
    if (!std::isfinite(x) || !accepted(x)) {
      return r.Fail(Status::kBadValue,
                    name + "[" + std::to_string(i) + "] = " + v.dump() + unit + " must be " + requirement);
    }
    (*out)(i) = x;
  }
  return true;
}

// A calibrated file's "calibration" object (calibration/robot_file.h writes it): its method and note are prose;
// each list has one value per cable, each bounded where a winch can take it (winch/config.cc: a gain error
// within +-0.5, a slope offset within +-0.5 rad) or where a value is no calibration but a wrong file (a metre
// of encoder zero, 1e6 N of gauge offset).
bool ReadCalibration(Reader& r, const Json& c, RobotModel* m) {
  struct PerCable {
    const char* key;
    const char* what;
    bool signed_value;  // within +-bound, else (a sigma) in 0..bound
    double bound;
    const char* unit;
    const char* requirement;
    Eigen::Array<double, kMaxCables, 1>* out;
  };
  const PerCable lists[] = {
      {"encoder_zero_m", "length", true, 1.0, " m", "a finite length within +-1 m", &m->encoder_zero_m},
      {"tension_offset_n", "force", true, 1e6, " N", "a finite force within +-1e6 N", &m->tension_offset_n},
      {"tension_gain_error", "gain error", true, 0.5, "", "a finite gain error within +-0.5", &m->tension_gain_error},
      {"slope_offset_rad", "angle", true, 0.5, " rad", "a finite angle within +-0.5 rad", &m->slope_offset_rad},
      // The sigmas: bounded like the values they are of, and not negative.
      {"tension_offset_sigma_n", "force", false, 1e6, " N", "a finite force in 0..1e6 N", &m->tension_offset_sigma_n},
      {"tension_gain_sigma", "gain error", false, 0.5, "", "a finite gain error in 0..0.5", &m->tension_gain_sigma},
      {"slope_offset_sigma_rad", "angle", false, 0.5, " rad", "a finite angle in 0..0.5 rad",
       &m->slope_offset_sigma_rad}};
  if (!c.is_object()) return r.Fail(Status::kBadValue, "'calibration' is not an object");
  for (const auto& item : c.items()) {
    bool known = item.key() == "method" || item.key() == "note";
    for (const PerCable& l : lists) known = known || item.key() == l.key;
    if (!known) return r.Fail(Status::kBadValue, "unknown key 'calibration." + item.key() + "'");
  }
  for (const PerCable& l : lists) {
    if (!c.contains(l.key)) continue;
    const double bound = l.bound;
    const double lowest = l.signed_value ? -bound : 0.0;
    if (!ReadPerCable(
            r, c.at(l.key), std::string("'calibration.") + l.key + "'", l.what, l.unit,
            [bound, lowest](double x) { return x >= lowest && x <= bound; }, l.requirement, l.out, m->cable_count)) {
      return false;
    }
  }
  return true;
}

}  // namespace

Status ParseRobotModel(std::string_view json_text, const std::string& source_name, RobotModel* out,
                       std::string* error) {
  Json j = Json::parse(json_text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) {
    if (error != nullptr) *error = source_name + " is not valid JSON";
    return Status::kParseError;
  }
  Reader r{error};
  RobotModel m;
  if (j.contains("name") && j.at("name").is_string()) m.name = j.at("name").get<std::string>();
  if (!r.Points(j, "exit_points_A", &m.cable_count, &m.exit_points_m)) return r.status;
  if (j.contains("platform_attachment_points_B")) {
    int count = 0;
    if (!r.Points(j, "platform_attachment_points_B", &count, &m.attachment_points_m)) return r.status;
    if (count != m.cable_count) {
      r.Fail(Status::kSizeMismatch, "platform_attachment_points_B has " + std::to_string(count) +
                                        " points, exit_points_A " + std::to_string(m.cable_count));
      return r.status;
    }
    m.point_mass = false;
  } else {
    m.point_mass = true;  // every cable ends at the point mass
  }
  if (j.contains("base_frame_on_ground")) {
    if (!j.at("base_frame_on_ground").is_boolean()) {
      r.Fail(Status::kBadValue, "'base_frame_on_ground' is not true or false");
      return r.status;
    }
    m.base_frame_on_ground = j.at("base_frame_on_ground").get<bool>();
  }
  if (!ReadPlatform(r, j, &m) || !ReadCable(r, j, &m) || !ReadWinch(r, j, &m) || !ReadDamping(r, j, &m)) {
    return r.status;
  }
  // A calibrated robot file's per-cable EA0 (docs/calibration.md): a factor on cable E A0 per cable.
  if (j.contains("cable_axial_stiffness_factor") &&
      !ReadPerCable(
          r, j.at("cable_axial_stiffness_factor"), "'cable_axial_stiffness_factor'", "factor", "",
          [](double factor) { return factor > 0; }, "a finite number > 0", &m.axial_stiffness_factor, m.cable_count)) {
    return r.status;
  }
  if (j.contains("calibration") && !ReadCalibration(r, j.at("calibration"), &m)) return r.status;
  *out = m;
  return Status::kOk;
}

std::string SharedDataPath(const std::string& file_name) { return std::string(CDPR_SHARED_DATA_DIR) + "/" + file_name; }

}  // namespace cdpr::robot
