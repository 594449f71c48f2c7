#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "protocol/frames.h"
#include "sim/simulation.h"

namespace cdpr::sim {
namespace {

std::string Format(const char* fmt, double v) {
  char b[64];
  std::snprintf(b, sizeof b, fmt, v);
  return b;
}

// "T s", or `absent` in parentheses.
std::string Seconds(const std::optional<double>& v, const char* absent) {
  return v ? Format("%.3f", *v) + " s" : "(" + std::string(absent) + ")";
}

// A figure the run did not reach is null, not a number.
nlohmann::ordered_json OrNull(const std::optional<double>& v) { return v ? nlohmann::ordered_json(*v) : nullptr; }

const char* StateName(int s) {
  if (s < 0) return "dead";
  return protocol::Name(static_cast<protocol::WinchState>(s));
}

}  // namespace

std::string SummaryText(const Summary& s) {
  std::ostringstream o;
  o << "scenario " << s.scenario << " (" << s.mass_kg << " kg, model " << s.model << ", feedback " << s.feedback
    << ", platform " << s.platform << ")\n";
  if (!s.model_robot.empty()) o << "model: robot file " << s.model_robot << " (the plant: the scenario's robot)\n";
  o << DampingText(s.damping) << "\n";
  o << "bus " << s.bus << ", winches " << s.mode << ": " << Format("%.2f", s.simulated_s) << " s simulated in "
    << Format("%.2f", s.wall_s) << " s (" << Format("%.1f", s.realtime_factor) << "x real time)\n";
  for (const std::string& w : s.warnings) o << "warning: " << w << "\n";
  if (!s.tolerance_sample_json.empty()) o << "plant: tolerance sample " << s.tolerance_sample_json << "\n";
  o << s.self_calibration_text;
  o << "trajectory " << (s.completed ? "completed" : "NOT completed") << "\n";
  o << "tracking error of Pc: max " << Format("%.3f", s.tracking_max_mm) << " mm, rms "
    << Format("%.3f", s.tracking_rms_mm) << " mm; dX at the end " << Format("%.3f", s.final_dx_mm) << " mm\n";
  if (s.has_orientation) {
    o << "tracking error of the orientation: max " << Format("%.4f", s.orientation_max_deg) << " deg, rms "
      << Format("%.4f", s.orientation_rms_deg) << " deg\n";
  }
  const std::string rest = Format("%.0f", kRestAfterMoveS) + " s";
  const std::string no_rest =
      s.completed ? "no rest of at least " + rest + " after the last move" : "the trajectory did not complete";
  o << "residual motion " << rest << " after the last move: "
    << (s.residual_motion_mm ? Format("%.3f", *s.residual_motion_mm) + " mm" : "not measured (" + no_rest + ")")
    << "\n";
  if (s.motion_after_hold_mm && s.dx_at_hold_mm) {
    o << "at the coordinator's hold: dX " << Format("%.3f", *s.dx_at_hold_mm) << " mm, residual motion before it "
      << (s.residual_motion_under_feedback_mm
              ? Format("%.3f", *s.residual_motion_under_feedback_mm) + " mm"
              : "not measured (no rest of at least " + rest + " after the last move before the hold)")
      << ", motion after it " << Format("%.3f", *s.motion_after_hold_mm) << " mm"
      << (s.hold_settle_s ? ", every drum braked " + Format("%.3f", *s.hold_settle_s) + " s after it" : "") << "\n";
  }
  if (s.feedback_damping_ratio) {
    o << "feedback margin: least damping ratio " << Format("%.4f", *s.feedback_damping_ratio)
      << " (linearised at the start pose)";
    if (s.robust_feedback_damping_ratio) {
      o << "; over the robot's tolerances " << Format("%.4f", *s.robust_feedback_damping_ratio) << " at "
        << s.robust_feedback_corner;
    }
    o << "\n";
  }
  if (!s.stiffness_status.empty()) {
    o << "EA0 calibration: " << s.stiffness_status << ", EA0 factor " << Format("%.5f", s.stiffness_factor) << " +- "
      << Format("%.5f", s.stiffness_factor_sigma) << " (1 sigma), residual rms "
      << Format("%.3f", s.stiffness_residual_rms) << ", " << s.stiffness_samples << " samples"
      << (s.stiffness_message.empty() ? "" : ": " + s.stiffness_message) << "\n";
  }
  o << "tensions at the exit points (bounds " << Format("%.0f", s.tension_bound_min_n) << ".."
    << Format("%.0f", s.tension_bound_max_n) << " N):\n";
  for (int i = 0; i < s.cable_count; ++i) {
    const double lo = s.tension_min_n[static_cast<std::size_t>(i)], hi = s.tension_max_n[static_cast<std::size_t>(i)];
    o << "  cable " << i + 1 << ": " << Format("%8.1f", lo) << " .. " << Format("%8.1f", hi) << " N"
      << ((lo < s.tension_bound_min_n || hi > s.tension_bound_max_n) ? "  OUT OF BOUNDS" : "") << "\n";
  }
  o << "nu_max " << Format("%.5f", s.nu_max) << ", eta_max " << Format("%.6f", s.eta_max) << "\n";
  o << "bus load " << Format("%.1f", s.bus_load_percent) << " % of 1 Mbit/s (" << s.bus_frames << " frames, "
    << s.bus_dropped << " dropped, " << s.bus_duplicated << " duplicated by fault injection)\n";
  o << "control deadline misses " << s.deadline_misses << "\n";
  if (s.stiffness_written) {
    o << "EA0 written to the winches: " << *s.stiffness_written << " of " << s.cable_count;
    for (const std::string& r : s.stiffness_write_refusals) o << "; REFUSED by " << r;
    o << "\n";
  }
  if (!s.calibration_refused.empty()) {
    o << "calibration: REFUSED (" << s.calibration_refused << "); the run went on with the configured EA0\n";
  }
  if (s.faults.empty()) {
    o << "faults: none\n";
  } else {
    o << "faults:\n";
    for (const FaultRecord& f : s.faults) {
      o << "  t = " << Format("%.3f", f.time_s) << " s: node " << f.node << ": " << f.code;
      if (!f.winch_code.empty()) o << " (winch reports " << f.winch_code << ")";
      o << "\n";
    }
  }
  for (const GaugeFallbackRecord& f : s.gauge_fallbacks) {
    const bool lost = f.code == "tension_gauge_lost";
    const std::string why = !lost                  ? "named (" + f.code + ", " + Format("%.1f", f.detail) + " N)"
                            : std::isnan(f.detail) ? std::string("lost (an invalid reading or a sensor error)")
                                                   : "lost (silent for " + Format("%.3f", f.detail) + " s)";
    o << "DEGRADED: t = " << Format("%.3f", f.time_s) << " s: node " << f.node << "'s gauge " << why
      << (!lost && f.gauge_lost ? ", then lost by its winch" : "") << "; "
      << (f.in_force_s ? "on planned tension from " + Format("%.3f", *f.in_force_s) + " s"
                       : std::string("the fallback was not taken"));
    if (f.statics_tension_min_n) {
      o << "; its tension from the statics " << Format("%.0f", *f.statics_tension_min_n) << " to "
        << Format("%.0f", *f.statics_tension_max_n) << " N (+-" << Format("%.0f", *f.statics_tension_bound_n) << " N)";
    }
    o << "\n";
  }
  if (s.fallback_mass_kg) {
    o << "DEGRADED: the plan's carried mass faded to " << Format("%.1f", *s.fallback_mass_kg)
      << " kg, the other gauges' statics\n";
  }
  if (s.injected_at_s) {
    o << "injected fault at " << Format("%.3f", *s.injected_at_s) << " s; detected after "
      << Seconds(s.detection_latency_s, "not detected") << "; platform motion after detection "
      << (s.motion_after_detection_mm ? Format("%.3f", *s.motion_after_detection_mm) + " mm"
                                      : std::string("none (no fault reported)"))
      << "\n";
    o << "first winch in hold/fault after " << Seconds(s.first_hold_latency_s, "none did") << ", all after "
      << Seconds(s.all_hold_latency_s, "not all did") << "\n";
  }
  if (s.bus_off_node > 0) {
    o << "bus off: winch " << s.bus_off_node << "'s CAN controller from " << Format("%.3f", s.bus_off_at_s) << " s for "
      << Format("%.3f", s.bus_off_length_s) << " s, then back\n";
  }
  if (s.restart_length_jump_mm) {
    o << "restarted winch resynchronised: |reference - measured length| " << Format("%.4f", *s.restart_length_jump_mm)
      << " mm\n";
  }
  if (s.motion_after_restart_mm) {
    o << "platform motion after the " << (s.bus_off_node > 0 ? "bus came back" : "restart") << ": "
      << Format("%.4f", *s.motion_after_restart_mm) << " mm\n";
  }
  if (s.motion_after_rejoin_mm) {
    o << "platform motion after the coordinator restarted every winch in place: "
      << Format("%.4f", *s.motion_after_rejoin_mm) << " mm" << (s.resumed_at_s ? " (until the resume)" : "") << "\n";
  }
  if (s.resumed_at_s) {
    o << "trajectory resumed at " << Format("%.3f", *s.resumed_at_s)
      << " s; max tracking error since: " << Format("%.3f", s.tracking_after_resume_max_mm.value_or(0.0)) << " mm\n";
  }
  o << "winch states at the end:";
  for (std::size_t i = 0; i < s.final_winch_states.size(); ++i) {
    o << " " << i + 1 << "=" << StateName(s.final_winch_states[i]);
    if (i < s.final_winch_faults.size() && s.final_winch_faults[i] != "none")
      o << "(" << s.final_winch_faults[i] << ")";
  }
  o << "\n";
  std::string bus_offs;
  for (std::size_t i = 0; i < s.bus_off_counts.size(); ++i) {
    if (s.bus_off_counts[i] > 0) bus_offs += " " + std::to_string(i + 1) + "=" + std::to_string(s.bus_off_counts[i]);
  }
  if (!bus_offs.empty()) o << "bus-off counts in the winches' heartbeats:" << bus_offs << "\n";
  o << "wall time: plant " << Format("%.2f", s.plant_s) << " s, coordinator + bus " << Format("%.2f", s.coordinator_s)
    << " s, winches " << Format("%.2f", s.winches_s) << " s\n";
  if (!s.error.empty()) o << "ERROR: " << s.error << "\n";
  return o.str();
}

std::string SummaryJson(const Summary& s) {
  nlohmann::ordered_json j;
  j["scenario"] = s.scenario;
  j["mass_kg"] = s.mass_kg;
  j["model"] = s.model;
  j["feedback"] = s.feedback;
  j["platform"] = s.platform;
  j["model_robot"] = s.model_robot.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(s.model_robot);
  j["plant_cables"] = s.damping.plant_cables;
  nlohmann::ordered_json damping = {{"platform", s.damping.platform.empty()
                                                     ? nlohmann::ordered_json(nullptr)
                                                     : nlohmann::ordered_json(s.damping.platform)}};
  for (const auto& [name, value] : s.damping.figures) damping[name] = value;
  j["damping"] = damping;
  j["bus"] = s.bus;
  j["winches"] = s.mode;
  j["simulated_s"] = s.simulated_s;
  j["wall_s"] = s.wall_s;
  j["realtime_factor"] = s.realtime_factor;
  j["completed"] = s.completed;
  j["tracking_error_max_mm"] = s.tracking_max_mm;
  j["tracking_error_rms_mm"] = s.tracking_rms_mm;
  j["orientation_error_max_deg"] = s.orientation_max_deg;
  j["orientation_error_rms_deg"] = s.orientation_rms_deg;
  j["dX_end_mm"] = s.final_dx_mm;
  j["residual_motion_mm"] = OrNull(s.residual_motion_mm);
  j["residual_motion_under_feedback_mm"] = OrNull(s.residual_motion_under_feedback_mm);
  j["motion_after_hold_mm"] = OrNull(s.motion_after_hold_mm);
  j["dX_at_hold_mm"] = OrNull(s.dx_at_hold_mm);
  j["hold_settle_s"] = OrNull(s.hold_settle_s);
  j["feedback_damping_ratio"] = OrNull(s.feedback_damping_ratio);
  j["robust_feedback_damping_ratio"] = OrNull(s.robust_feedback_damping_ratio);
  j["robust_feedback_corner"] = s.robust_feedback_corner.empty() ? nlohmann::ordered_json(nullptr)
                                                                 : nlohmann::ordered_json(s.robust_feedback_corner);
  if (!s.stiffness_status.empty()) {
    j["stiffness_calibration"] = {{"status", s.stiffness_status},
                                  {"message", s.stiffness_message},
                                  {"factor", s.stiffness_factor},
                                  {"factor_sigma", s.stiffness_factor_sigma},
                                  {"residual_rms", s.stiffness_residual_rms},
                                  {"samples", s.stiffness_samples}};
  }
  j["stiffness_written_to_winches"] =
      s.stiffness_written ? nlohmann::ordered_json(*s.stiffness_written) : nlohmann::ordered_json(nullptr);
  j["calibration_refused"] =
      s.calibration_refused.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(s.calibration_refused);
  nlohmann::ordered_json failures = nlohmann::ordered_json::array();
  for (const std::string& r : s.stiffness_write_refusals) {
    failures.push_back({{"kind", "stiffness_write_refused"}, {"detail", r}});
  }
  if (!s.calibration_refused.empty()) {
    failures.push_back({{"kind", "calibration_refused"}, {"detail", s.calibration_refused}});
  }
  for (const GaugeFallbackRecord& f : s.gauge_fallbacks) {
    failures.push_back({{"kind", "gauge_fallback"}, {"detail", "winch " + std::to_string(f.node) + ": " + f.code}});
  }
  j["failures"] = failures;
  if (!s.self_calibration_json.empty()) j["calibration"] = nlohmann::ordered_json::parse(s.self_calibration_json);
  j["tension_bounds_n"] = {s.tension_bound_min_n, s.tension_bound_max_n};
  nlohmann::ordered_json cables = nlohmann::ordered_json::array();
  for (int i = 0; i < s.cable_count; ++i) {
    cables.push_back({{"cable", i + 1},
                      {"min_n", s.tension_min_n[static_cast<std::size_t>(i)]},
                      {"max_n", s.tension_max_n[static_cast<std::size_t>(i)]}});
  }
  j["tensions"] = cables;
  j["nu_max"] = s.nu_max;
  j["eta_max"] = s.eta_max;
  j["bus_load_percent"] = s.bus_load_percent;
  j["bus_frames"] = s.bus_frames;
  j["can_log_frames"] = s.can_log_frames;
  j["bus_dropped"] = s.bus_dropped;
  j["bus_duplicated"] = s.bus_duplicated;
  j["deadline_misses"] = s.deadline_misses;
  nlohmann::ordered_json faults = nlohmann::ordered_json::array();
  for (const FaultRecord& f : s.faults) {
    faults.push_back({{"time_s", f.time_s}, {"node", f.node}, {"code", f.code}, {"winch_code", f.winch_code}});
  }
  j["faults"] = faults;
  nlohmann::ordered_json fallbacks = nlohmann::ordered_json::array();
  for (const GaugeFallbackRecord& f : s.gauge_fallbacks) {
    fallbacks.push_back({{"time_s", f.time_s},
                         {"node", f.node},
                         {"code", f.code},
                         {"detail", OrNull(std::isnan(f.detail) ? std::optional<double>() : f.detail)},
                         {"gauge_lost", f.gauge_lost},
                         {"in_force_s", OrNull(f.in_force_s)},
                         {"statics_tension_min_n", OrNull(f.statics_tension_min_n)},
                         {"statics_tension_max_n", OrNull(f.statics_tension_max_n)},
                         {"statics_tension_bound_n", OrNull(f.statics_tension_bound_n)}});
  }
  j["gauge_fallbacks"] = fallbacks;
  j["fallback_mass_kg"] = OrNull(s.fallback_mass_kg);
  j["injected_at_s"] = OrNull(s.injected_at_s);
  j["detection_latency_s"] = OrNull(s.detection_latency_s);
  j["motion_after_detection_mm"] = OrNull(s.motion_after_detection_mm);
  j["speed_at_detection_m_per_s"] = OrNull(s.speed_at_detection_m_per_s);
  j["first_hold_latency_s"] = OrNull(s.first_hold_latency_s);
  j["all_hold_latency_s"] = OrNull(s.all_hold_latency_s);
  j["restart_length_jump_mm"] = OrNull(s.restart_length_jump_mm);
  j["motion_after_restart_mm"] = OrNull(s.motion_after_restart_mm);
  j["motion_after_rejoin_mm"] = OrNull(s.motion_after_rejoin_mm);
  j["resumed_at_s"] = OrNull(s.resumed_at_s);
  j["tracking_after_resume_max_mm"] = OrNull(s.tracking_after_resume_max_mm);
  if (s.bus_off_node > 0) {
    j["bus_off"] = {{"node", s.bus_off_node}, {"at_s", s.bus_off_at_s}, {"length_s", s.bus_off_length_s}};
  }
  nlohmann::ordered_json states = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < s.final_winch_states.size(); ++i) {
    states.push_back({{"node", i + 1},
                      {"state", StateName(s.final_winch_states[i])},
                      {"fault", i < s.final_winch_faults.size() ? s.final_winch_faults[i] : ""},
                      {"bus_off_count", i < s.bus_off_counts.size() ? s.bus_off_counts[i] : 0}});
  }
  j["final_winch_states"] = states;
  j["time_split_s"] = {{"plant", s.plant_s}, {"coordinator_and_bus", s.coordinator_s}, {"winches", s.winches_s}};
  j["warnings"] = s.warnings;
  j["tolerance_sample"] = s.tolerance_sample_json.empty() ? nlohmann::ordered_json(nullptr)
                                                          : nlohmann::ordered_json::parse(s.tolerance_sample_json);
  j["error"] = s.error;
  return j.dump(2);
}

}  // namespace cdpr::sim
