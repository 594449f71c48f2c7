// The lumped cable's static equilibrium against the exact elastic catenary (catenary.h, Irvine's closed
// form), as the segment count grows: the error falls as 1/N^2 (each node carries its neighbours' half
// segments, the midpoint rule of the continuous weight).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "cable_dynamics/static_solve.h"
#include "catenary/catenary.h"
#include "exact_catenary_point.h"

namespace cdpr::cable_dynamics {
namespace {

struct Case {
  const char* name;
  CableParameters cable;
  double span_m, height_m, unstrained_length_m;
};

// CoGiRo's cable (host_sim/data/cogiro.json: 0.064 kg/m, EA0 = 35 GPa * 8.2051e-6 m^2) near 2 kN, and a
// camera-robot cable (host_sim/data/camera_robot.json: 0.188 kg/m; EA0 = 2.5 MN assumed, a 7 mm steel rope)
// near 400 N over a 90 m span.
std::vector<Case> Cases() {
  Case cogiro{"cogiro", {}, 14.0, -4.0, 14.4555};
  cogiro.cable.weight_per_length_n_per_m = 0.064 * 9.81;
  cogiro.cable.axial_stiffness_n = 287178.5;
  Case camera{"camera", {}, 90.0, -18.0, 92.4};
  camera.cable.weight_per_length_n_per_m = 0.188 * 9.81;
  camera.cable.axial_stiffness_n = 2.5e6;
  return {cogiro, camera};
}

struct Errors {
  double force;    // largest end-force component error / the exact end tension
  double profile;  // largest node distance to the exact point at its arc length / span
};

Errors Measure(const Case& c, int segment_count) {
  catenary::CatenarySolution<double> exact;
  EXPECT_EQ(
      catenary::SolveForward<double>({c.span_m, c.height_m}, c.unstrained_length_m,
                                     {c.cable.weight_per_length_n_per_m, c.cable.axial_stiffness_n}, nullptr, &exact),
      catenary::Status::kOk);
  const std::vector<double> lengths(segment_count, c.unstrained_length_m / segment_count);
  StaticShape shape;
  EXPECT_EQ(SolveStatic(c.cable, Eigen::Vector3d::Zero(), {c.span_m, 0.0, c.height_m}, lengths, &shape), "");
  Errors e{};
  const double t = std::max(exact.tension_a_n, exact.tension_b_n);
  e.force = std::max({std::abs(shape.force_on_end_a_n.x() - exact.horizontal_force_n),
                      std::abs(shape.force_on_end_a_n.z() - exact.vertical_force_a_n),
                      std::abs(-shape.force_on_end_b_n.x() - exact.horizontal_force_n),
                      std::abs(shape.force_on_end_b_n.z() - exact.vertical_force_b_n)}) /
            t;
  for (int i = 0; i <= segment_count; ++i) {
    const Eigen::Vector2d p = testing::ExactCatenaryPoint(exact, c.cable.weight_per_length_n_per_m,
                                                          c.cable.axial_stiffness_n, i * lengths.front());
    const Eigen::Vector3d& q = shape.node_positions_m[i];
    e.profile = std::max(e.profile, std::hypot(q.x() - p.x(), q.z() - p.y()) / c.span_m);
  }
  return e;
}

TEST(StaticConvergence, ErrorFallsAsOneOverNSquared) {
  for (const Case& c : Cases()) {
    SCOPED_TRACE(c.name);
    Errors previous = Measure(c, 5);
    std::printf("| %s | 5 | %.2e | %.2e |\n", c.name, previous.force, previous.profile);
    for (int n : {10, 20, 40, 80}) {
      const Errors e = Measure(c, n);
      std::printf("| %s | %d | %.2e | %.2e |\n", c.name, n, e.force, e.profile);  // the doc's table
      // Second order: halving the segment length divides the error by 4; the band [3.5, 4.5] leaves room for
      // the next term of the series (the ratio is 4 (1 + O(1/N^2))).
      EXPECT_GT(previous.force / e.force, 3.5) << "N = " << n;
      EXPECT_LT(previous.force / e.force, 4.5) << "N = " << n;
      EXPECT_GT(previous.profile / e.profile, 3.5) << "N = " << n;
      EXPECT_LT(previous.profile / e.profile, 4.5) << "N = " << n;
      previous = e;
    }
  }
}

TEST(StaticConvergence, TwentySegmentsAreWithinTheDocTable) {
  // The N = 20 row of the table in docs/cable_dynamics.md, rounded up by at most 25 %: a regression of the
  // discretisation (a node mass or a stretch off by a term) shows as a larger, first-order error.
  const Errors cogiro = Measure(Cases()[0], 20);
  const Errors camera = Measure(Cases()[1], 20);
  EXPECT_LT(cogiro.force, 3e-7);
  EXPECT_LT(cogiro.profile, 1.75e-10);
  EXPECT_LT(camera.force, 1.4e-3);
  EXPECT_LT(camera.profile, 8e-5);
}

}  // namespace
}  // namespace cdpr::cable_dynamics
