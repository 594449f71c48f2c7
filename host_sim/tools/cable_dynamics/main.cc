// cable_dynamics: one lumped-mass cable from the command line (options.h for the arguments), so that its
// end tensions can be compared with another code. End A fixed at the origin, end B at (X, 0, Z) plus an
// optional sinusoidal motion along one axis; the cable starts at rest in its own static equilibrium (the
// lumped form of the exact catenary, no transient). CSV on stdout; bad arguments: exit 2 with a message
// naming the value; a failed step: exit 1.
#include <cmath>
#include <cstdio>
#include <string>

#include "cable_dynamics/lumped_cable.h"
#include "options.h"

namespace {

constexpr int kBadArguments = 2;
constexpr double kLargestStepS = 1e-3;  // the step lumped_cable.h states and checks against MoorDyn

int Fail(int code, const std::string& message) {
  std::fprintf(stderr, "cable_dynamics: %s\n", message.c_str());
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  using cdpr::cable_dynamics::CableParameters;
  using cdpr::cable_dynamics::EndState;
  using cdpr::cable_dynamics::LumpedCable;
  cdpr::cable_dynamics::tool::Options o;
  if (std::string bad = cdpr::cable_dynamics::tool::ParseOptions(argc, argv, &o); !bad.empty()) {
    std::fputs(cdpr::cable_dynamics::tool::Usage(), stderr);
    return Fail(kBadArguments, bad);
  }
  if (o.help) {
    std::fputs(cdpr::cable_dynamics::tool::Usage(), stdout);
    return 0;
  }
  CableParameters cable;
  cable.weight_per_length_n_per_m = o.weight_per_length_n_per_m;
  cable.axial_stiffness_n = o.axial_stiffness_n;
  cable.diameter_m = o.diameter_m;
  cable.drag_coefficient = o.drag_coefficient;
  const int segments = o.nodes - 1;
  cable.internal_damping_n_s =
      cdpr::cable_dynamics::InternalDampingFromSegmentRatio(o.damping_ratio, o.unstrained_length_m / segments, cable);
  const Eigen::Vector3d end_b(o.span_m, 0.0, o.height_m);
  LumpedCable c;
  if (std::string bad = LumpedCable::Create(cable, Eigen::Vector3d::Zero(), end_b, o.unstrained_length_m, segments, &c);
      !bad.empty()) {
    return Fail(kBadArguments, bad);
  }
  // Steps of at most 1 ms that divide the output step, so that every row falls on a step.
  const long substeps = static_cast<long>(std::ceil(o.output_step_s / kLargestStepS - 1e-9));
  const double dt_s = o.output_step_s / static_cast<double>(substeps);
  const long rows = static_cast<long>(std::floor(o.duration_s / o.output_step_s + 1e-9));
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();
  if (o.motion_axis != '\0') axis(o.motion_axis - 'x') = 1.0;
  const double omega = 2.0 * M_PI * o.motion_frequency_hz;
  auto print = [&](double t) {
    const Eigen::Vector3d b = c.node_positions_m().back();
    std::printf("%.6f,%.9g,%.9g,%.9g,%.9g,%.9g\n", t, c.ForceOnEndA().norm(), c.ForceOnEndB().norm(), b.x(), b.y(),
                b.z());
  };
  std::printf("t_s,tension_a_n,tension_b_n,b_x_m,b_y_m,b_z_m\n");
  print(0.0);
  for (long row = 1; row <= rows; ++row) {
    for (long k = 1; k <= substeps; ++k) {
      const double t = ((row - 1) * substeps + k) * dt_s;
      EndState b;
      b.position_m = end_b + o.motion_amplitude_m * std::sin(omega * t) * axis;
      b.velocity_m_per_s = o.motion_amplitude_m * omega * std::cos(omega * t) * axis;
      if (std::string bad = c.Step(dt_s, b); !bad.empty()) return Fail(1, "t = " + std::to_string(t) + " s: " + bad);
    }
    print(row * o.output_step_s);
  }
  return 0;
}
