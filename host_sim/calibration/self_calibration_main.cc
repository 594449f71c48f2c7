// self_calibration: one calibration of a robot whose plant truth is drawn from a seed (exit points, encoder
// zeros, EA0), from its own sensors at the observability poses, solved with the elastic catenary and with
// straight cables, and verified at held-out poses (docs/calibration.md). The plant is host_sim/statics on the
// truth and the sensors' white noise, averaged over each hold: the calibration's data without the CAN bus.
//
//   self_calibration [--robot cogiro.json] [--seed N] [--json] [--write-robot FILE] [--tension-noise-n S]
//                    [--slope-noise-rad S] [--hold-samples N] [--exit-sigma-mm S] [--zero-sigma-mm S]
//                    [--ea-min F] [--ea-max F] [--mass-kg M] [--held-out N] [--box x0,y0,z0,x1,y1,z1]
//                    [--grid nx,ny,nz] [--tilt-deg D] [--internal-force-levels-n a,b,...]
//                    [--tension-offset-n MAX] [--tension-gain-error MAX] [--slope-offset-rad MAX]
//                    [--solve-sensor-offsets] [--solve-gauge-gains] [--select K] [--held-out-box x0,y0,z0,x1,y1,z1]
//                    [--axial-stiffness-n EA0] [--fixed-axial-stiffness] [--design-for-static-error]
// --axial-stiffness-n gives a robot file without EA0 (the camera robot's inextensible cables) one, as a
// scenario's "axial_stiffness_n" does; --fixed-axial-stiffness leaves EA0 out of the unknowns.
// --select K holds at K poses chosen from the candidates of --box, --grid and --tilt-deg (each position level
// and tilted about x, y, z; those outside the tension bounds dropped) by the greedy design of pose_selection.h;
// without it, the grid itself (tilts alternating) is held. The held-out poses lie in --held-out-box (default:
// --box), which must be inside the workspace.
// The three bias options draw each gauge's offset, gain error and slope offset uniform in [-MAX, MAX] (the
// robustness envelope's: 30 N, 0.01, 0.002 rad); --solve-sensor-offsets makes the offsets unknowns,
// --solve-gauge-gains the gains (with the platform's statics at every hold and the carried mass, given by
// --mass-kg, as a factor to find).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "calibration/pose_selection.h"
#include "calibration/robot_file.h"
#include "calibration/solver.h"
#include "calibration/synthetic_holds.h"
#include "sim/plant_errors.h"
#include "sim/random.h"

namespace {

using cdpr::robot::Vector3;
namespace cal = cdpr::calibration;

struct Options {
  std::string robot = "cogiro.json";
  std::uint64_t seed = 1;
  bool json = false;
  std::string write_robot;
  // The robustness envelope's worst noise (host_sim/data/cogiro_tolerances.json: 10 N, 1 mrad).
  double tension_noise_n = 10, slope_noise_rad = 1e-3;
  // One hold: 1 s of feedback at the 250 Hz exchange rate, averaged.
  double hold_samples = 250;
  // The error sizes.
  double exit_sigma_mm = 10, zero_sigma_mm = 5, ea_min = 0.85, ea_max = 1.15;
  double mass_kg = 500;
  double axial_stiffness_n = 0;  // > 0: replaces the robot file's EA0
  int held_out = 20;
  // CoGiRo's workspace (the box of cogiro-trajectory's waypoints), a 3 x 3 x 2 grid, 5 degree tilts.
  Vector3 lo{-2.5, -1.5, 1.0}, hi{2.5, 1.5, 2.5};
  bool held_out_box_given = false;
  Vector3 held_out_lo = Vector3::Zero(), held_out_hi = Vector3::Zero();
  Eigen::Vector3i grid{3, 3, 2};
  double tilt_deg = 5;
  // Holds per pose, one per internal-force level (synthetic_holds.h); {0}: one hold at the planned forces.
  std::vector<double> internal_force_levels_n{0.0};
  // The gauges' systematic errors, none by default.
  double tension_offset_n = 0, tension_gain_error = 0, slope_offset_rad = 0;
  bool solve_sensor_offsets = false;
  bool solve_gauge_gains = false;
  bool design_for_static_error = false;  // --select's design adds the static error over the held-out box
  bool fixed_axial_stiffness = false;
  int select = 0;  // > 0: that many poses chosen from the candidates
};

bool ParseNumber(const char* text, double lo, double hi, double* out) {
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || !std::isfinite(v) || v < lo || v > hi) return false;
  *out = v;
  return true;
}

bool ParseOptions(int argc, char** argv, Options* o) {
  const std::map<std::string, std::tuple<double*, double, double>> numbers = {
      {"--tension-noise-n", {&o->tension_noise_n, 1e-6, 1000}},
      {"--slope-noise-rad", {&o->slope_noise_rad, 1e-9, 0.1}},
      {"--hold-samples", {&o->hold_samples, 1, 1e6}},
      {"--exit-sigma-mm", {&o->exit_sigma_mm, 0, 200}},
      {"--zero-sigma-mm", {&o->zero_sigma_mm, 0, 200}},
      {"--ea-min", {&o->ea_min, 0.1, 10}},
      {"--ea-max", {&o->ea_max, 0.1, 10}},
      {"--mass-kg", {&o->mass_kg, 1, 1e4}},
      {"--axial-stiffness-n", {&o->axial_stiffness_n, 1, 1e12}},
      {"--tilt-deg", {&o->tilt_deg, 0, 30}},
      {"--tension-offset-n", {&o->tension_offset_n, 0, 1000}},
      {"--tension-gain-error", {&o->tension_gain_error, 0, 0.5}},
      {"--slope-offset-rad", {&o->slope_offset_rad, 0, 0.1}}};
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    const bool has_value = a + 1 < argc;
    if (arg == "--json") {
      o->json = true;
    } else if (arg == "--fixed-axial-stiffness") {
      o->fixed_axial_stiffness = true;
    } else if (arg == "--solve-sensor-offsets") {
      o->solve_sensor_offsets = true;
    } else if (arg == "--solve-gauge-gains") {
      o->solve_gauge_gains = true;
    } else if (arg == "--design-for-static-error") {
      o->design_for_static_error = true;
    } else if (arg == "--internal-force-levels-n" && has_value) {
      o->internal_force_levels_n.clear();
      const std::string text = argv[++a];
      for (std::size_t start = 0; start <= text.size();) {
        const std::size_t comma = std::min(text.find(',', start), text.size());
        double v = 0;
        if (o->internal_force_levels_n.size() == 20 ||
            !ParseNumber(text.substr(start, comma - start).c_str(), -5000, 5000, &v)) {
          std::fprintf(stderr,
                       "self_calibration: --internal-force-levels-n '%s' must be 1 to 20 numbers in [-5000, 5000] N\n",
                       text.c_str());
          return false;
        }
        o->internal_force_levels_n.push_back(v);
        start = comma + 1;
      }
    } else if (arg == "--robot" && has_value) {
      o->robot = argv[++a];
    } else if (arg == "--write-robot" && has_value) {
      o->write_robot = argv[++a];
    } else if (arg == "--seed" && has_value) {
      double s = 0;
      if (!ParseNumber(argv[++a], 0, 1e15, &s) || s != std::floor(s)) {
        std::fprintf(stderr, "self_calibration: --seed '%s' must be an integer >= 0\n", argv[a]);
        return false;
      }
      o->seed = static_cast<std::uint64_t>(s);
    } else if ((arg == "--box" || arg == "--held-out-box" || arg == "--grid") && has_value) {
      double v[6];
      const bool box = arg != "--grid";
      const int want = box ? 6 : 3;
      int got = 0;
      std::string text = argv[++a];
      for (std::size_t start = 0; got < 6 && start <= text.size(); ++got) {
        const std::size_t comma = std::min(text.find(',', start), text.size());
        if (!ParseNumber(text.substr(start, comma - start).c_str(), box ? -100 : 2, 100, &v[got])) break;
        start = comma + 1;
      }
      if (got != want) {
        std::fprintf(stderr, "self_calibration: %s '%s' must be %s\n", arg.c_str(), argv[a],
                     box ? "x0,y0,z0,x1,y1,z1 in m" : "nx,ny,nz, each an integer in [2, 100]");
        return false;
      }
      if (arg == "--box") {
        o->lo = Vector3(v[0], v[1], v[2]);
        o->hi = Vector3(v[3], v[4], v[5]);
      } else if (arg == "--held-out-box") {
        o->held_out_box_given = true;
        o->held_out_lo = Vector3(v[0], v[1], v[2]);
        o->held_out_hi = Vector3(v[3], v[4], v[5]);
      } else {
        o->grid = Eigen::Vector3i(static_cast<int>(v[0]), static_cast<int>(v[1]), static_cast<int>(v[2]));
      }
    } else if (arg == "--held-out" && has_value) {
      double n = 0;
      if (!ParseNumber(argv[++a], 1, 1000, &n) || n != std::floor(n)) {
        std::fprintf(stderr, "self_calibration: --held-out '%s' must be an integer in [1, 1000]\n", argv[a]);
        return false;
      }
      o->held_out = static_cast<int>(n);
    } else if (arg == "--select" && has_value) {
      double n = 0;
      if (!ParseNumber(argv[++a], 1, 10000, &n) || n != std::floor(n)) {
        std::fprintf(stderr, "self_calibration: --select '%s' must be an integer in [1, 10000]\n", argv[a]);
        return false;
      }
      o->select = static_cast<int>(n);
    } else if (numbers.count(arg) != 0 && has_value) {
      const auto& [out, lo, hi] = numbers.at(arg);
      if (!ParseNumber(argv[++a], lo, hi, out)) {
        std::fprintf(stderr, "self_calibration: %s '%s' must be a number in [%g, %g]\n", arg.c_str(), argv[a], lo, hi);
        return false;
      }
    } else {
      std::fprintf(stderr, "self_calibration: unknown option or missing value '%s' (see the file's header)\n",
                   arg.c_str());
      return false;
    }
  }
  if (o->ea_min > o->ea_max) {
    std::fprintf(stderr, "self_calibration: --ea-min %g > --ea-max %g\n", o->ea_min, o->ea_max);
    return false;
  }
  return true;
}

std::string Format3(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", v);
  return text;
}

double Max(const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); }

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (!ParseOptions(argc, argv, &o)) return 2;
  cdpr::robot::RobotModel file;
  std::string error;
  const std::string robot_path =
      o.robot.find('/') == std::string::npos ? cdpr::robot::SharedDataPath(o.robot) : o.robot;
  if (cdpr::robot::LoadRobotModel(robot_path, &file, &error) != cdpr::robot::Status::kOk) {
    std::fprintf(stderr, "self_calibration: %s\n", error.c_str());
    return 2;
  }
  if (o.axial_stiffness_n > 0) file.cable.axial_stiffness_n = o.axial_stiffness_n;
  // The plant's truth.
  cdpr::sim::PlantErrorSigmas sigmas;
  sigmas.exit_point_sigma_m = o.exit_sigma_mm * 1e-3;
  sigmas.encoder_zero_sigma_m = o.zero_sigma_mm * 1e-3;
  sigmas.axial_stiffness_factor_min = o.ea_min;
  sigmas.axial_stiffness_factor_max = o.ea_max;
  const cdpr::sim::PlantErrors errors = cdpr::sim::DrawPlantErrors(sigmas, o.seed);
  cal::PlantTruth truth;
  truth.robot = file;
  if (!cdpr::sim::ApplyPlantErrors(errors, &truth.robot, &error)) {
    std::fprintf(stderr, "self_calibration: %s\n", error.c_str());
    return 2;
  }
  for (int i = 0; i < file.cable_count; ++i) {
    truth.encoder_zero_m[static_cast<std::size_t>(i)] = errors.cable[static_cast<std::size_t>(i)].encoder_zero_error_m;
  }
  truth.body = file.platform;
  truth.body.mass_kg = o.mass_kg;
  {
    // Its own stream, so that drawing biases changes no other draw.
    cdpr::sim::Random random(cdpr::sim::StreamSeed(o.seed, 0, 77));
    for (int i = 0; i < file.cable_count; ++i) {
      cal::SensorBias& b = truth.sensor_bias[static_cast<std::size_t>(i)];
      b.tension_offset_n = o.tension_offset_n * (2 * random.Uniform() - 1);
      b.tension_gain_error = o.tension_gain_error * (2 * random.Uniform() - 1);
      b.slope_offset_rad = o.slope_offset_rad * (2 * random.Uniform() - 1);
    }
  }
  // The sensors over one hold: the mean of hold_samples readings; the encoder's quantum (65536 counts a turn).
  // A robot file without winches (the camera robot) gets CoGiRo's 67.5 mm drum, as its scenarios do.
  const double quantum_m = 2 * M_PI * (file.winch.present ? file.winch.drum_radius_m : 0.0675) / 65536;
  const double averaging = std::sqrt(o.hold_samples);
  const cal::SensorNoise noise{o.tension_noise_n / averaging, o.slope_noise_rad / averaging,
                               quantum_m / std::sqrt(12.0)};
  const Vector3 lo = o.lo, hi = o.hi;
  cal::CalibrationOptions catenary_options;
  catenary_options.solve_sensor_offsets = o.solve_sensor_offsets;
  catenary_options.solve_axial_stiffness = !o.fixed_axial_stiffness;
  catenary_options.solve_gauge_gains = o.solve_gauge_gains;
  // What the fit is told the cables carry: the planned mass (the plant's here; the fit solves its factor).
  catenary_options.carried_body = file.platform;
  catenary_options.carried_body.mass_kg = o.mass_kg;
  std::vector<cdpr::robot::Pose> poses;
  std::size_t candidates = 0;
  if (o.select > 0) {
    // The design sees the robot file and the planned mass only, never the truth.
    cdpr::robot::MassProperties planned = file.platform;
    planned.mass_kg = o.mass_kg;
    const std::vector<cdpr::robot::Pose> feasible =
        cal::FeasibleCandidates(file, planned, {lo, hi, o.grid, o.tilt_deg * M_PI / 180});
    candidates = feasible.size();
    cal::PoseSelection selection;
    cal::StaticErrorDesign static_error;
    if (o.design_for_static_error) {
      // Where the robot will work: a level 3 x 3 x 2 grid over the held-out box (never the held-out poses).
      static_error.working_poses = cal::ObservabilityPoses(file, o.held_out_box_given ? o.held_out_lo : lo,
                                                           o.held_out_box_given ? o.held_out_hi : hi, 0.0);
    }
    if (!cal::SelectPoses(file, planned, feasible, o.select, noise, catenary_options, &selection, &error,
                          static_error)) {
      std::fprintf(stderr, "self_calibration: pose selection: %s\n", error.c_str());
      return 1;
    }
    poses = selection.poses;
  } else {
    poses = cal::ObservabilityPoses(file, lo, hi, o.tilt_deg * M_PI / 180, o.grid);
  }
  std::vector<cal::Hold> holds;
  std::vector<std::string> skipped;
  if (!cal::SimulateHolds(file, truth, poses, o.internal_force_levels_n, noise, o.seed, &holds, &error, &skipped)) {
    std::fprintf(stderr, "self_calibration: holds: %s\n", error.c_str());
    return 1;
  }
  const std::vector<cal::PoseSamples> samples = cal::SamplesOf(holds);
  const cal::CalibrationResult catenary = cal::Calibrate(file, samples, noise, catenary_options);
  cal::CalibrationOptions straight_options;
  straight_options.model = cal::CableModel::kStraight;
  straight_options.max_outliers = 0;  // its misfit is the model's, not the data's
  straight_options.solve_axial_stiffness = !o.fixed_axial_stiffness;
  const cal::CalibrationResult straight = cal::Calibrate(file, samples, noise, straight_options);

  // Everything in the frame the calibration fixes (gauge.h).
  cal::CalibrationParameters truth_parameters;
  truth_parameters.cable_count = file.cable_count;
  for (int i = 0; i < file.cable_count; ++i)
    truth_parameters.cable[static_cast<std::size_t>(i)].exit_point_m = truth.robot.exit_point(i);
  const cal::PlantTruth framed =
      cal::TruthInFrame(truth, cal::CatenaryGaugeTransform(file, cal::MakeGaugeFrame(file), truth_parameters));
  const std::vector<cdpr::robot::Pose> held_out =
      cal::HeldOutPoses(file, o.held_out_box_given ? o.held_out_lo : lo, o.held_out_box_given ? o.held_out_hi : hi,
                        3 * M_PI / 180, o.held_out, o.seed + 1000);
  std::vector<double> before, after, straight_after, floor;
  cal::CoordinatorModel file_model{file, {}};
  cal::CoordinatorModel perfect{framed.robot, framed.encoder_zero_m};
  bool ok = cal::StaticPositionErrors(file_model, framed, held_out, &before, &error) &&
            cal::StaticPositionErrors(perfect, framed, held_out, &floor, &error);
  if (ok && catenary.status == cal::Status::kOk) {
    ok =
        cal::StaticPositionErrors(cal::CoordinatorModelOf(file, catenary.parameters), framed, held_out, &after, &error);
  }
  if (ok && straight.status == cal::Status::kOk) {
    ok = cal::StaticPositionErrors(cal::CoordinatorModelOf(file, straight.parameters), framed, held_out,
                                   &straight_after, &error);
  }
  if (!ok) {
    std::fprintf(stderr, "self_calibration: verification: %s\n", error.c_str());
    return 1;
  }
  const cal::ParameterErrors e = cal::CompareWithTruth(catenary.parameters, framed);
  const cal::ParameterErrors es = cal::CompareWithTruth(straight.parameters, framed);
  const bool targets = catenary.status == cal::Status::kOk && e.exit_point_max_m <= 1e-3 &&
                       e.encoder_zero_max_m <= 2e-4 && e.axial_stiffness_max <= 0.01 && Max(after) <= 5e-4;
  nlohmann::ordered_json j;
  j["robot"] = file.name;
  j["seed"] = o.seed;
  j["poses"] = poses.size();
  j["holds"] = samples.size();
  j["feasible_candidates"] = candidates;  // 0 without --select
  j["holds_skipped"] = skipped;  // where the plant found no equilibrium  // one per pose and internal-force level
  j["internal_force_levels_n"] = o.internal_force_levels_n;
  j["hold_samples"] = o.hold_samples;
  j["held_out_poses"] = held_out.size();
  j["noise_per_hold"] = {
      {"tension_n", noise.tension_n}, {"slope_rad", noise.slope_rad}, {"encoder_m", noise.encoder_m}};
  nlohmann::ordered_json c;
  c["status"] = cal::Name(catenary.status);
  c["message"] = catenary.message;
  c["iterations"] = catenary.iterations;
  c["chi_square_per_dof"] = catenary.degrees_of_freedom > 0 ? catenary.chi_square / catenary.degrees_of_freedom : 0.0;
  c["condition_number"] = catenary.identifiability.condition_number;
  double sigma_exit = 0, sigma_zero = 0, sigma_ea = 0, sigma_offset = 0, sigma_slope_offset = 0;
  double sigma_gain = 0;
  for (int i = 0; i < file.cable_count; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    sigma_exit = std::max(sigma_exit, catenary.identifiability.exit_point_sigma_m[k].norm());
    sigma_zero = std::max(sigma_zero, catenary.identifiability.encoder_zero_sigma_m[k]);
    sigma_ea = std::max(sigma_ea, catenary.identifiability.axial_stiffness_factor_sigma[k]);
    sigma_offset = std::max(sigma_offset, catenary.identifiability.tension_offset_sigma_n[k]);
    sigma_slope_offset = std::max(sigma_slope_offset, catenary.identifiability.slope_offset_sigma_rad[k]);
    sigma_gain = std::max(sigma_gain, catenary.identifiability.tension_gain_sigma[k]);
  }
  c["exit_point_sigma_max_mm"] = sigma_exit * 1e3;
  c["encoder_zero_sigma_max_mm"] = sigma_zero * 1e3;
  c["axial_stiffness_sigma_max"] = sigma_ea;
  if (o.solve_sensor_offsets) {
    c["tension_offset_sigma_max_n"] = sigma_offset;
    c["slope_offset_sigma_max_mrad"] = sigma_slope_offset * 1e3;
    c["tension_offset_error_max_n"] = e.tension_offset_max_n;
    c["slope_offset_error_max_mrad"] = e.slope_offset_max_rad * 1e3;
  }
  if (o.solve_gauge_gains) {
    c["tension_gain_sigma_max"] = sigma_gain;
    c["tension_gain_error_max"] = e.tension_gain_max;
    c["carried_mass_factor"] = catenary.carried_mass_factor;
    c["carried_mass_factor_sigma"] = catenary.identifiability.carried_mass_factor_sigma;
  }
  nlohmann::ordered_json corr = nlohmann::ordered_json::array();
  for (const auto& k : catenary.identifiability.largest_correlations)
    corr.push_back({k.first, k.second, k.coefficient});
  c["largest_correlations"] = corr;
  nlohmann::ordered_json outliers = nlohmann::ordered_json::array();
  for (const auto& k : catenary.outliers) outliers.push_back(k.Describe());
  c["outliers"] = outliers;
  c["exit_point_error_max_mm"] = e.exit_point_max_m * 1e3;
  c["encoder_zero_error_max_mm"] = e.encoder_zero_max_m * 1e3;
  c["axial_stiffness_error_max"] = e.axial_stiffness_max;
  c["verification_dX_max_mm_before"] = Max(before) * 1e3;
  c["verification_dX_max_mm_after"] = Max(after) * 1e3;
  c["verification_dX_max_mm_true_parameters"] = Max(floor) * 1e3;
  c["straight_cable_status"] = cal::Name(straight.status);
  // null when the straight fit did not converge: its parameters are then no result.
  const bool straight_ok = straight.status == cal::Status::kOk;
  c["straight_cable_exit_point_error_max_mm"] =
      straight_ok ? nlohmann::ordered_json(es.exit_point_max_m * 1e3) : nullptr;
  c["straight_cable_encoder_zero_error_max_mm"] =
      straight_ok ? nlohmann::ordered_json(es.encoder_zero_max_m * 1e3) : nullptr;
  c["straight_cable_verification_dX_max_mm"] =
      straight_ok ? nlohmann::ordered_json(Max(straight_after) * 1e3) : nullptr;
  c["targets_met"] = targets;
  j["calibration"] = c;
  if (!o.write_robot.empty() && catenary.status == cal::Status::kOk &&
      !cal::WriteCalibratedRobotFile(robot_path, o.write_robot, catenary.parameters, &error,
                                     &catenary.identifiability)) {
    std::fprintf(stderr, "self_calibration: %s\n", error.c_str());
    return 1;
  }
  if (o.json) {
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    std::printf("%s, seed %llu: %zu holds, catenary fit %s in %d iterations (chi2/dof %.3g, cond %.3g)\n",
                file.name.c_str(), static_cast<unsigned long long>(o.seed), samples.size(), cal::Name(catenary.status),
                catenary.iterations, c["chi_square_per_dof"].get<double>(), catenary.identifiability.condition_number);
    std::printf("  exit points %.3f mm, encoder zeros %.3f mm, EA0 %.3f %% (max errors)\n", e.exit_point_max_m * 1e3,
                e.encoder_zero_max_m * 1e3, e.axial_stiffness_max * 100);
    std::printf("  predicted sigmas (max): exit points %.3f mm, encoder zeros %.3f mm, EA0 %.3f %%\n", sigma_exit * 1e3,
                sigma_zero * 1e3, sigma_ea * 100);
    if (o.solve_sensor_offsets) {
      std::printf("  sensor offsets: tension %.2f N (sigma %.2f), slope %.4f mrad (sigma %.4f) (max errors)\n",
                  e.tension_offset_max_n, sigma_offset, e.slope_offset_max_rad * 1e3, sigma_slope_offset * 1e3);
    }
    if (o.solve_gauge_gains) {
      std::printf("  gauge gains: %.4f %% (sigma %.4f %%) (max error); carried mass factor %.5f (sigma %.5f)\n",
                  e.tension_gain_max * 100, sigma_gain * 100, catenary.carried_mass_factor,
                  catenary.identifiability.carried_mass_factor_sigma);
    }
    std::printf("  held-out dX max: before %.3f mm, after %.3f mm, straight-cable fit %s mm, true parameters %.3f mm\n",
                Max(before) * 1e3, Max(after) * 1e3,
                straight_ok ? Format3(Max(straight_after) * 1e3).c_str() : "(not converged)", Max(floor) * 1e3);
    if (straight.status != cal::Status::kOk) {
      std::printf("  straight-cable fit: %s: %s\n", cal::Name(straight.status), straight.message.c_str());
    }
    for (const auto& k : catenary.outliers) std::printf("  outlier: %s\n", k.Describe().c_str());
    for (const auto& k : skipped) std::printf("  hold skipped: %s\n", k.c_str());
    if (!catenary.message.empty()) std::printf("  %s\n", catenary.message.c_str());
  }
  return catenary.status == cal::Status::kOk ? 0 : 1;
}
