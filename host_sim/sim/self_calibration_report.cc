// The self-calibration run's summary: the "calibration" object of cdpr_sim --json and its text lines.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "sim/self_calibration_run.h"

namespace cdpr::sim {
namespace {

namespace cal = calibration;
using Json = nlohmann::ordered_json;

double Max(const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); }
Json MaxOrNull(const std::vector<double>& v, double scale) { return v.empty() ? Json(nullptr) : Json(Max(v) * scale); }

struct Sigmas {
  double exit_point_m = 0, encoder_zero_m = 0, axial_stiffness = 0, tension_gain = 0, tension_offset_n = 0,
         slope_offset_rad = 0;
};

Sigmas LargestSigmas(const cal::Identifiability& id, int m) {
  Sigmas s;
  for (int i = 0; i < m; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    s.exit_point_m = std::max(s.exit_point_m, id.exit_point_sigma_m[k].norm());
    s.encoder_zero_m = std::max(s.encoder_zero_m, id.encoder_zero_sigma_m[k]);
    s.axial_stiffness = std::max(s.axial_stiffness, id.axial_stiffness_factor_sigma[k]);
    s.tension_gain = std::max(s.tension_gain, id.tension_gain_sigma[k]);
    s.tension_offset_n = std::max(s.tension_offset_n, id.tension_offset_sigma_n[k]);
    s.slope_offset_rad = std::max(s.slope_offset_rad, id.slope_offset_sigma_rad[k]);
  }
  return s;
}

std::string Mm(const std::vector<double>& v) {
  if (v.empty()) return "(not measured)";
  char t[32];
  std::snprintf(t, sizeof t, "%.3f mm", Max(v) * 1e3);
  return t;
}

}  // namespace

std::string SelfCalibrationRun::ReportJson() const {
  const bool solved = catenary_.status == cal::Status::kOk;
  const bool straight_ok = straight_.status == cal::Status::kOk;
  const Sigmas sigma = LargestSigmas(catenary_.identifiability, m_);
  auto solved_or_null = [&](double v) { return solved ? Json(v) : Json(); };
  nlohmann::ordered_json j;
  j["status"] = ok() ? "ok" : refusal_.empty() ? "not finished" : "refused";
  j["message"] = refusal_;
  j["solver_status"] = cal::Name(catenary_.status);
  j["poses"] = holds_.size();
  j["feasible_candidates"] = feasible_candidates_;
  j["holds_used"] = holds_.size() - skipped_holds_.size();
  j["holds_skipped"] = skipped_holds_;
  j["hold_s"] = config_.hold_s;
  j["settle_s"] = config_.settle_s;
  j["feedback_samples_per_hold_min"] = samples_per_hold_min_;
  j["noise_per_hold"] = {
      {"tension_n", noise_.tension_n}, {"slope_rad", noise_.slope_rad}, {"encoder_m", noise_.encoder_m}};
  j["held_out_poses"] = held_out_before_.size();
  j["iterations"] = catenary_.iterations;
  j["chi_square_per_dof"] =
      catenary_.degrees_of_freedom > 0 ? catenary_.chi_square / catenary_.degrees_of_freedom : 0.0;
  j["condition_number"] = catenary_.identifiability.condition_number;
  j["exit_point_sigma_max_mm"] = solved_or_null(sigma.exit_point_m * 1e3);
  j["encoder_zero_sigma_max_mm"] = solved_or_null(sigma.encoder_zero_m * 1e3);
  j["axial_stiffness_sigma_max"] = solved_or_null(sigma.axial_stiffness);
  j["exit_point_error_max_mm"] = solved_or_null(errors_.exit_point_max_m * 1e3);
  j["encoder_zero_error_max_mm"] = solved_or_null(errors_.encoder_zero_max_m * 1e3);
  j["axial_stiffness_error_max"] = solved_or_null(errors_.axial_stiffness_max);
  if (config_.solve_sensor_offsets) {
    j["tension_offset_sigma_max_n"] = solved_or_null(sigma.tension_offset_n);
    j["tension_offset_error_max_n"] = solved_or_null(errors_.tension_offset_max_n);
    j["slope_offset_sigma_max_mrad"] = solved_or_null(sigma.slope_offset_rad * 1e3);
    j["slope_offset_error_max_mrad"] = solved_or_null(errors_.slope_offset_max_rad * 1e3);
  }
  if (config_.solve_gauge_gains) {
    j["tension_gain_sigma_max"] = solved_or_null(sigma.tension_gain);
    j["tension_gain_error_max"] = solved_or_null(errors_.tension_gain_max);
    j["carried_mass_factor"] = solved_or_null(catenary_.carried_mass_factor);
    j["carried_mass_factor_sigma"] = solved_or_null(catenary_.identifiability.carried_mass_factor_sigma);
  }
  Json outliers = Json::array();
  for (const cal::Outlier& o : catenary_.outliers) outliers.push_back(o.Describe());
  j["outliers"] = outliers;
  j["verification_dX_max_mm_before"] = MaxOrNull(before_m_, 1e3);
  j["verification_dX_max_mm_after"] = MaxOrNull(after_m_, 1e3);
  // The same held-out poses, the calibrated model, the plant's truth, by the forward statics instead of the run.
  j["verification_dX_max_mm_after_statics"] = MaxOrNull(after_statics_m_, 1e3);
  j["straight_cable_status"] = cal::Name(straight_.status);
  j["straight_cable_exit_point_error_max_mm"] = straight_ok ? Json(straight_errors_.exit_point_max_m * 1e3) : Json();
  // Not run on the bus: the straight fit's model verified by the forward statics on the same truth.
  j["straight_cable_verification_dX_max_mm"] = straight_ok ? MaxOrNull(straight_after_m_, 1e3) : Json();
  j["parameters_written"] = writes_ok_;
  Json winches = Json::array();
  for (int i = 0; writes_ok_ + static_cast<int>(write_refusals_.size()) > 0 && i < m_; ++i) {
    const auto& asked = asked_[static_cast<std::size_t>(i)];
    const auto& in_force = in_force_[static_cast<std::size_t>(i)];
    auto value = [](double v) { return std::isfinite(v) ? Json(v) : Json(); };
    Json w = {{"node", i + 1}};
    for (int k = 0; k < write_count_; ++k) {
      const std::size_t kk = static_cast<std::size_t>(k);
      w[protocol::Name(writes_[kk])] = {{"asked", asked[kk]}, {"in_force", value(in_force[kk])}};
    }
    winches.push_back(w);
  }
  j["winch_parameters"] = winches;
  j["write_refusals"] = write_refusals_;
  j["robot_file"] = robot_file_written_;
  return j.dump();
}

std::string SelfCalibrationRun::ReportText() const {
  std::ostringstream o;
  char line[400];
  std::snprintf(line, sizeof line,
                "self-calibration: %s; %zu poses held %.1f s (first %.1f s discarded), >= %d feedback samples each; "
                "solver %s in %d iterations (chi2/dof %.3g)\n",
                ok()               ? "ok"
                : refusal_.empty() ? "not finished"
                                   : ("refused: " + refusal_).c_str(),
                holds_.size(), config_.hold_s, config_.settle_s, samples_per_hold_min_, cal::Name(catenary_.status),
                catenary_.iterations,
                catenary_.degrees_of_freedom > 0 ? catenary_.chi_square / catenary_.degrees_of_freedom : 0.0);
  o << line;
  if (catenary_.status == cal::Status::kOk) {
    const Sigmas sigma = LargestSigmas(catenary_.identifiability, m_);
    std::snprintf(line, sizeof line,
                  "  against the plant's truth: exit points %.3f mm, encoder zeros %.3f mm, EA0 %.3f %% (max errors; "
                  "predicted sigmas %.3f mm, %.3f mm, %.3f %%)\n",
                  errors_.exit_point_max_m * 1e3, errors_.encoder_zero_max_m * 1e3, errors_.axial_stiffness_max * 100,
                  sigma.exit_point_m * 1e3, sigma.encoder_zero_m * 1e3, sigma.axial_stiffness * 100);
    o << line;
    if (config_.solve_gauge_gains) {
      std::snprintf(line, sizeof line,
                    "  gauge gains from the platform's statics: %.3f %% (max error; predicted sigma %.3f %%); "
                    "carried mass factor %.5f (sigma %.5f)\n",
                    errors_.tension_gain_max * 100, sigma.tension_gain * 100, catenary_.carried_mass_factor,
                    catenary_.identifiability.carried_mass_factor_sigma);
      o << line;
    }
  }
  o << "  static error at " << held_out_before_.size() << " held-out poses: before " << Mm(before_m_) << ", after "
    << Mm(after_m_) << " (forward statics: " << Mm(after_statics_m_) << "); straight-cable fit "
    << cal::Name(straight_.status) << ", "
    << (straight_.status == cal::Status::kOk ? Mm(straight_after_m_) + " (forward statics)" : "no verification")
    << "\n";
  o << "  written to the winches: " << writes_ok_ << " parameters";
  if (!robot_file_written_.empty()) o << "; corrected robot file " << robot_file_written_;
  o << "\n";
  for (const std::string& w : write_refusals_) o << "  write refused: " << w << "\n";
  for (const std::string& s : skipped_holds_) o << "  " << s << "\n";
  for (const cal::Outlier& k : catenary_.outliers) o << "  outlier: " << k.Describe() << "\n";
  return o.str();
}

}  // namespace cdpr::sim
