// The lumped cable against MoorDyn v2.7.1 (docs/results/moordyn: its inputs, outputs and the commands that
// made them) and against the exact catenary and Irvine's frequencies, for a CoGiRo-like and a camera-robot-
// like cable in air. MoorDyn's numbers are only read from the committed files here.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <string>

#include "cable_dynamics/lumped_cable.h"
#include "cable_dynamics/natural_frequencies.h"
#include "catenary/catenary.h"
#include "csv_table.h"
#include "exact_catenary_point.h"
#include "irvine.h"
#include "signal_analysis.h"

namespace cdpr::cable_dynamics {
namespace {

using testing::CsvTable;

// MoorDyn's frame: end A at (0, 0, -100) (below its "water" surface, the air here), end B at A + (span, 0,
// height); the project's: A at the origin.
const Eigen::Vector3d kMoorDynA(0.0, 0.0, -100.0);

struct Case {
  const char* name;
  double mass_kg_per_m, axial_stiffness_n, diameter_m;
  double span_m, height_m, unstrained_length_m;
  int segments;
  int quarter_node, middle_node, three_quarter_node;  // the nodes MoorDyn's pluck runs record
  double pluck_skip_s;                                // the pulse's time, left out of the spectrum

  CableParameters Parameters() const {
    CableParameters c;
    c.weight_per_length_n_per_m = mass_kg_per_m * 9.81;
    c.axial_stiffness_n = axial_stiffness_n;
    c.diameter_m = diameter_m;
    c.drag_coefficient = 1.2;
    c.air_density_kg_per_m3 = 1.2;
    // MoorDyn's BA = -0.8: a damping ratio of 0.8 of each segment's axial mode.
    c.internal_damping_n_s = InternalDampingFromSegmentRatio(0.8, unstrained_length_m / segments, c);
    return c;
  }
  Eigen::Vector3d EndB() const { return {span_m, 0.0, height_m}; }
  Eigen::Vector3d Chord() const { return EndB().normalized(); }
  Eigen::Vector3d AcrossChord() const { return Eigen::Vector3d(-height_m, 0.0, span_m).normalized(); }
};

// As in docs/results/moordyn/run_all.sh.
const Case kCogiro{"cogiro", 0.064, 287178.5, 0.004, 14.0, -4.0, 14.4555, 20, 5, 10, 15, 0.1};
const Case kCamera{"camera", 0.188, 2.5e6, 0.007, 90.0, -18.0, 92.4, 30, 8, 15, 22, 2.0};

CsvTable Read(const std::string& name) {
  CsvTable table = testing::ReadCsv(std::string(CDPR_MOORDYN_DATA_DIR) + "/" + name + ".csv");
  EXPECT_FALSE(table.empty()) << name;
  return table;
}

LumpedCable Make(const Case& c) {
  LumpedCable cable;
  EXPECT_EQ(
      LumpedCable::Create(c.Parameters(), Eigen::Vector3d::Zero(), c.EndB(), c.unstrained_length_m, c.segments, &cable),
      "");
  return cable;
}

Eigen::Vector3d Row(const CsvTable& t, const std::string& prefix, const char* suffix[3], size_t row) {
  return {t.at(prefix + suffix[0]).at(row), t.at(prefix + suffix[1]).at(row), t.at(prefix + suffix[2]).at(row)};
}
const char* kForce[3] = {"_x_n", "_y_n", "_z_n"};
const char* kPosition[3] = {"_x_m", "_y_m", "_z_m"};

// (a) Both ends fixed: end forces and profile. exact_bound, profile_bound: the lumped discretisation's error at
// this N against the exact catenary (force over tension, node distance over span).
void CheckStatics(const Case& c, double exact_bound, double profile_bound) {
  SCOPED_TRACE(c.name);
  const CsvTable md = Read(std::string(c.name) + "_static");
  const size_t last = md.at("t_s").size() - 1;
  const Eigen::Vector3d md_a = Row(md, "fa", kForce, last), md_b = Row(md, "fb", kForce, last);
  const LumpedCable cable = Make(c);
  const double tension = md_b.norm();
  // Both are the same lumped model at rest: they differ by MoorDyn's static-solve residual (its log: 2e-5
  // m/s^2 of node acceleration, a few 1e-7 of the tension) and by its buoyancy in 1.2 kg/m^3 "water",
  // cancelled in its mass input to 1e-9 of the weight. 1e-4 of the tension is the bound.
  EXPECT_LT((cable.ForceOnEndA() - md_a).norm(), 1e-4 * tension);
  EXPECT_LT((cable.ForceOnEndB() - md_b).norm(), 1e-4 * tension);
  for (int i = 0; i <= c.segments; ++i) {
    const Eigen::Vector3d p = Row(md, "n" + std::to_string(i), kPosition, last) - kMoorDynA;
    // 1e-6 of the span (14 um, 90 um): the same static solution, up to MoorDyn's residual (3e-7 in force).
    EXPECT_LT((cable.node_positions_m()[i] - p).norm(), 1e-6 * c.span_m) << "node " << i;
  }
  // MoorDyn against the exact elastic catenary (an independent check of both): they differ by the lumped
  // discretisation's error at this N, which the convergence table bounds (exact_bound).
  catenary::CatenarySolution<double> exact;
  ASSERT_EQ(catenary::SolveForward<double>({c.span_m, c.height_m}, c.unstrained_length_m,
                                           {c.mass_kg_per_m * 9.81, c.axial_stiffness_n}, nullptr, &exact),
            catenary::Status::kOk);
  const Eigen::Vector3d exact_b(-exact.horizontal_force_n, 0.0, exact.vertical_force_b_n);
  const Eigen::Vector3d exact_a(exact.horizontal_force_n, 0.0, exact.vertical_force_a_n);
  EXPECT_LT((md_b - exact_b).norm(), exact_bound * exact.tension_b_n);
  EXPECT_LT((md_a - exact_a).norm(), exact_bound * exact.tension_a_n);
  for (int i = 0; i <= c.segments; ++i) {
    const Eigen::Vector3d p = Row(md, "n" + std::to_string(i), kPosition, last) - kMoorDynA;
    const Eigen::Vector2d q = testing::ExactCatenaryPoint(exact, c.mass_kg_per_m * 9.81, c.axial_stiffness_n,
                                                          i * c.unstrained_length_m / c.segments);
    // Plus 1e-6 m: MoorDyn's positions are printed to 9 digits of ~100 m coordinates (rounding 5e-7 m).
    EXPECT_LT(std::hypot(p.x() - q.x(), p.z() - q.y()), profile_bound * c.span_m + 1e-6) << "node " << i;
  }
  std::printf(
      "%s statics: |F_B| project %.6f MoorDyn %.6f exact %.6f N; |F_A| project %.6f MoorDyn %.6f exact %.6f N\n",
      c.name, cable.ForceOnEndB().norm(), md_b.norm(), exact.tension_b_n, cable.ForceOnEndA().norm(), md_a.norm(),
      exact.tension_a_n);
}

// The convergence table's errors at N (C / N^2 from its N = 20 row, docs/cable_dynamics.md), 1.25 x.
TEST(MoorDynStatics, CoGiRo) { CheckStatics(kCogiro, 1.25 * 2.43e-7, 1.25 * 1.40e-10); }
TEST(MoorDynStatics, CameraRobot) {
  const double at_30 = std::pow(20.0 / 30.0, 2);
  CheckStatics(kCamera, 1.25 * 1.12e-3 * at_30, 1.25 * 6.42e-5 * at_30);
}

// (b) Natural frequencies: the project's modal analysis, MoorDyn's free vibration after a pulse of end B,
// Irvine's theory.
struct MeasuredFrequencies {
  double out_of_plane_hz, symmetric_hz, antisymmetric_hz;
};

// Each family's first mode is sought within 25 % of Irvine's value: a band that holds it and none of the
// other families' or the higher modes' peaks (the nearest, the camera cable's symmetric and antisymmetric
// pair, are 35 % apart).
double Peak(const std::vector<double>& t, const std::vector<double>& y, double theory_hz, size_t first) {
  return testing::PeakFrequency(t, y, 0.75 * theory_hz, 1.25 * theory_hz, first);
}

MeasuredFrequencies FromMoorDyn(const Case& c, const testing::IrvineFrequencies& theory) {
  const CsvTable in_plane = Read(std::string(c.name) + "_pluck_in_plane");
  const CsvTable out_of_plane = Read(std::string(c.name) + "_pluck_out_of_plane");
  const std::vector<double>& t = in_plane.at("t_s");
  size_t first = 0;
  while (t[first] < c.pluck_skip_s) ++first;
  const Eigen::Vector3d n = c.AcrossChord();
  auto across = [&](int node) {
    std::vector<double> u(t.size());
    // The in-plane records hold x and z only (the plane is y = 0, so n has no y component).
    const std::string prefix = "n" + std::to_string(node);
    for (size_t k = 0; k < t.size(); ++k) {
      u[k] = in_plane.at(prefix + "_x_m").at(k) * n.x() + in_plane.at(prefix + "_z_m").at(k) * n.z();
    }
    return u;
  };
  // Mid-span moves in the symmetric modes only; the quarter points' difference in the antisymmetric ones.
  const std::vector<double> middle = across(c.middle_node), quarter = across(c.quarter_node),
                            three_quarter = across(c.three_quarter_node);
  std::vector<double> difference(t.size());
  for (size_t k = 0; k < t.size(); ++k) difference[k] = quarter[k] - three_quarter[k];
  MeasuredFrequencies f{};
  f.symmetric_hz = Peak(t, middle, theory.symmetric_hz, first);
  f.antisymmetric_hz = Peak(t, difference, theory.antisymmetric_hz, first);
  f.out_of_plane_hz = Peak(out_of_plane.at("t_s"), out_of_plane.at("n" + std::to_string(c.middle_node) + "_y_m"),
                           theory.out_of_plane_hz, first);
  return f;
}

void CheckFrequencies(const Case& c, double irvine_tolerance) {
  SCOPED_TRACE(c.name);
  const LumpedCable cable = Make(c);
  NaturalFrequencies project;
  ASSERT_EQ(ComputeNaturalFrequencies(cable, &project), "");
  catenary::CatenarySolution<double> exact;
  ASSERT_EQ(catenary::SolveForward<double>({c.span_m, c.height_m}, c.unstrained_length_m,
                                           {c.mass_kg_per_m * 9.81, c.axial_stiffness_n}, nullptr, &exact),
            catenary::Status::kOk);
  const testing::IrvineFrequencies theory =
      testing::Irvine(c.span_m, c.height_m, exact.horizontal_force_n, c.mass_kg_per_m, 9.81, c.axial_stiffness_n);
  const MeasuredFrequencies md = FromMoorDyn(c, theory);
  std::printf(
      "%s lambda^2 %.4g | out-of-plane project %.4f MoorDyn %.4f Irvine %.4f | in-plane symmetric %.4f %.4f "
      "%.4f | antisymmetric %.4f %.4f %.4f Hz\n",
      c.name, theory.lambda_squared, project.out_of_plane_hz, md.out_of_plane_hz, theory.out_of_plane_hz,
      project.in_plane_symmetric_hz, md.symmetric_hz, theory.symmetric_hz, project.in_plane_antisymmetric_hz,
      md.antisymmetric_hz, theory.antisymmetric_hz);
  // Against MoorDyn, the same discrete model (measured within 0.13 %): 0.5 %, tighter than the 2 %,
  // bounds the peak search on MoorDyn's records, a tenth of the spectral resolution 1 / record (8 s: 0.2 % of
  // 6.2 Hz; 120 s: 0.33 % of 0.25 Hz).
  EXPECT_NEAR(project.out_of_plane_hz / md.out_of_plane_hz, 1.0, 0.005);
  EXPECT_NEAR(project.in_plane_symmetric_hz / md.symmetric_hz, 1.0, 0.005);
  EXPECT_NEAR(project.in_plane_antisymmetric_hz / md.antisymmetric_hz, 1.0, 0.005);
  // Against Irvine's continuous flat-sag theory (the 2 %): the theory uses the unstretched mass per
  // length (the stretch raises the wave speed by strain / 2: +0.36 % for CoGiRo's cable), neglects the sag's
  // second order ((d/L)^2 terms, d/L = 0.05 for the camera cable: its antisymmetric mode differs by 1.5 %) and
  // the tension's variation along an inclined chord; the lumped model's dispersion is (pi / 2N)^2 / 6 = 0.1 %.
  EXPECT_NEAR(project.out_of_plane_hz / theory.out_of_plane_hz, 1.0, irvine_tolerance);
  EXPECT_NEAR(project.in_plane_symmetric_hz / theory.symmetric_hz, 1.0, irvine_tolerance);
  EXPECT_NEAR(project.in_plane_antisymmetric_hz / theory.antisymmetric_hz, 1.0, irvine_tolerance);
}

// The reference itself, at Irvine's landmarks: a taut string (lambda^2 -> 0) has b = pi; at lambda^2 =
// 4 pi^2 the symmetric mode crosses the antisymmetric one (b = 2 pi); for lambda^2 -> inf, tan x = x
// (x = 4.4934, the first positive root).
TEST(IrvineReference, Landmarks) {
  EXPECT_NEAR(testing::SymmetricHalfRoot(1e-12), 0.5 * M_PI, 1e-9);  // x - pi/2 = 2 lambda^2 / pi^3
  EXPECT_NEAR(testing::SymmetricHalfRoot(4.0 * M_PI * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(testing::SymmetricHalfRoot(1e12), 4.493409457909064, 1e-9);
}

TEST(MoorDynFrequencies, CoGiRo) { CheckFrequencies(kCogiro, 0.02); }
TEST(MoorDynFrequencies, CameraRobot) { CheckFrequencies(kCamera, 0.02); }

// (c) End B moved 5 mm sinusoidally, ramped up over 2 periods as in MoorDyn's runs: the tension at B over
// the next 10 periods, its first harmonic's amplitude and phase (relative to the motion's sine).
struct Response {
  double amplitude_n, phase_deg;
};

Response Harmonic(const std::vector<double>& t, const std::vector<double>& tension, double f) {
  const double period = 1.0 / f;
  size_t first = 0;
  while (t[first] < 2.0 * period - 1e-9) ++first;
  std::vector<double> window_t(t.begin(), t.end()), window_y(tension.begin(), tension.end());
  // Whole periods: drop the sample at the end of the last one (it repeats the first's phase).
  while (!window_t.empty() && window_t.back() > 12.0 * period - 0.5 * (t[1] - t[0])) {
    window_t.pop_back();
    window_y.pop_back();
  }
  const std::complex<double> c = testing::Harmonic(window_t, window_y, f, first);
  // The motion amplitude * sin(w t) is Re(-i amplitude exp(i w t)): phase relative to it.
  const std::complex<double> relative = c / std::complex<double>(0.0, -1.0);
  return {std::abs(c), std::arg(relative) * 180.0 / M_PI};
}

Response Simulate(const Case& c, const Eigen::Vector3d& direction, double f, double dt_s) {
  LumpedCable cable = Make(c);
  const double amplitude = 0.005, period = 1.0 / f, ramp = 2.0 * period, w = 2.0 * M_PI * f;
  std::vector<double> t{0.0}, tension{cable.ForceOnEndB().norm()};
  const int steps = static_cast<int>(std::lround(12.0 * period / dt_s));
  const int every = static_cast<int>(std::lround(period / 50.0 / dt_s));
  for (int k = 1; k <= steps; ++k) {
    const double time = k * dt_s;
    double r = 1.0, dr = 0.0;
    if (time < ramp) {
      r = 0.5 * (1.0 - std::cos(M_PI * time / ramp));
      dr = 0.5 * M_PI / ramp * std::sin(M_PI * time / ramp);
    }
    EndState b;
    b.position_m = c.EndB() + amplitude * r * std::sin(w * time) * direction;
    b.velocity_m_per_s = amplitude * (dr * std::sin(w * time) + r * w * std::cos(w * time)) * direction;
    EXPECT_EQ(cable.Step(dt_s, b), "");
    if (k % every == 0) {
      t.push_back(time);
      tension.push_back(cable.ForceOnEndB().norm());
    }
  }
  return Harmonic(t, tension, f);
}

void CheckMotion(const Case& c, const char* direction_name, const Eigen::Vector3d& direction, double f,
                 double amplitude_tolerance, double phase_tolerance_deg) {
  char name[64];
  std::snprintf(name, sizeof name, "%s_sine_%s_%g", c.name, direction_name, f);
  SCOPED_TRACE(name);
  const CsvTable md = Read(name);
  const std::vector<double>& t = md.at("t_s");
  std::vector<double> tension(t.size());
  for (size_t k = 0; k < t.size(); ++k) tension[k] = Row(md, "fb", kForce, k).norm();
  const Response expected = Harmonic(t, tension, f);
  const Response project = Simulate(c, direction, f, 1e-3);  // the step lumped_cable.h states
  std::printf("%s: tension amplitude project %.4f MoorDyn %.4f N, phase project %.2f MoorDyn %.2f deg\n", name,
              project.amplitude_n, expected.amplitude_n, project.phase_deg, expected.phase_deg);
  EXPECT_NEAR(project.amplitude_n / expected.amplitude_n, 1.0, amplitude_tolerance);
  EXPECT_NEAR(std::remainder(project.phase_deg - expected.phase_deg, 360.0), 0.0, phase_tolerance_deg);
}

// 5 % and 5 deg (the bounds) hold the two models' differences: the theta step's numerical damping at
// 1 ms near the camera cable's lightly damped modes around 2 Hz (measured 3.0 % and 1.3 deg; 0.2 % and 0.4 deg
// with a 0.25 ms step), the drag's placement (per segment here, per node in MoorDyn) and MoorDyn's RK2 error.
// Across the chord CoGiRo's cable barely sags, so its tension moves by < 0.02 N: both still agree on it.
TEST(MoorDynMotion, CoGiRo) {
  for (double f : {0.2, 0.5, 2.0}) {
    CheckMotion(kCogiro, "chord", kCogiro.Chord(), f, 0.05, 5.0);
    CheckMotion(kCogiro, "across", kCogiro.AcrossChord(), f, 0.05, 5.0);
  }
}

TEST(MoorDynMotion, CameraRobot) {
  for (double f : {0.2, 0.5, 2.0}) {
    CheckMotion(kCamera, "chord", kCamera.Chord(), f, 0.05, 5.0);
    CheckMotion(kCamera, "across", kCamera.AcrossChord(), f, 0.05, 5.0);
  }
}

}  // namespace
}  // namespace cdpr::cable_dynamics
