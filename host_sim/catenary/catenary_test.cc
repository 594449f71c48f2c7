#include "catenary/catenary.h"

#include <gtest/gtest.h>
#include <quadmath.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <tuple>
#include <vector>

namespace cdpr::catenary {
namespace {

using Quad = __float128;

// papers/000 (1a), (1b) evaluated literally at s = 0 in 113-bit precision: x(0) and z(0) must be 0.
// This is independent of profile.h (logarithm form, tension difference as printed).
struct LiteralResidual {
  Quad x_m;
  Quad z_m;
};

LiteralResidual LiteralAtStart(Quad X, Quad Z, Quad W, double ea, Quad tbx, Quad tbz, Quad L0) {
  const Quad compliance = std::isinf(ea) ? Quad(0) : Quad(1) / Quad(ea);
  const Quad tau_b = sqrtq(tbx * tbx + tbz * tbz);      // (3)
  const Quad tbz_s = tbz + W * (Quad(0) - L0);          // tau_bz + w (s - L0) at s = 0
  const Quad tau_s = sqrtq(tbx * tbx + tbz_s * tbz_s);  // (2)
  const Quad x0 = X + tbx * (-L0) * compliance + tbx / W * logq((tau_s + tbz_s) / (tau_b + tbz));     // (1a)
  const Quad z0 = Z + tbz * (-L0) * compliance + W * L0 * L0 / 2 * compliance + (tau_s - tau_b) / W;  // (1b)
  return {x0, z0};
}

// Backward-error check of a double solution (H, FBz, L0): its residual must be within a few times what
// rounding each of the three numbers to double (one ulp each) can cause, measured on the literal equations,
// plus one ulp of the span.
// For well-conditioned cables this is ~1e-16 of the span; near a vertical cable it is larger, because a
// one-ulp change of FBz moves B by ~eps L0 horizontally.
void ExpectIrvineSatisfied(double span, double height, double w, double ea, double h, double fbz, double l0,
                           const std::string& what) {
  const Quad X = span, Z = height, W = w, H = h, V = -static_cast<Quad>(fbz), L = l0;
  const LiteralResidual r = LiteralAtStart(X, Z, W, ea, H, V, L);
  const Quad ulp = Quad(std::numeric_limits<double>::epsilon());
  // Plus one ulp of the lengths themselves (when a level cable's z residual is insensitive to its outputs).
  Quad floor_x = ulp * X, floor_z = ulp * (fabsq(Z) + X);
  for (int k = 0; k < 3; ++k) {
    const LiteralResidual p = LiteralAtStart(X, Z, W, ea, H * (1 + (k == 0 ? ulp : 0)), V * (1 + (k == 1 ? ulp : 0)),
                                             L * (1 + (k == 2 ? ulp : 0)));
    floor_x += fabsq(p.x_m - r.x_m);
    floor_z += fabsq(p.z_m - r.z_m);
  }
  EXPECT_LE(static_cast<double>(fabsq(r.x_m)), static_cast<double>(8 * floor_x)) << what;
  EXPECT_LE(static_cast<double>(fabsq(r.z_m)), static_cast<double>(8 * floor_z)) << what;
  // And in absolute terms never worse than 1e-11 of the span (this fixes the nearly vertical cases' budget), plus
  // the ulp of FBz that moves a nearly vertical B by ~eps L0: at X = 1e-4 m, L0 = 15 m that ulp alone is 3e-11 X.
  EXPECT_LE(static_cast<double>(fabsq(r.x_m)), 1e-11 * span + std::numeric_limits<double>::epsilon() * l0) << what;
  EXPECT_LE(static_cast<double>(fabsq(r.z_m)), 1e-13 * (std::abs(height) + span)) << what;
}

struct Case {
  double span, height, ratio, ea, w;
};

std::string Describe(const Case& c) {
  return "X=" + std::to_string(c.span) + " Z=" + std::to_string(c.height) + " L0/chord=" + std::to_string(c.ratio) +
         " EA=" + std::to_string(c.ea) + " w=" + std::to_string(c.w);
}

// The round trip's relative accuracy of the forces: 1e-10, and 1e-7 for the one ill-conditioned ratio 1 + 1e-7,
// where H depends on L0 - chord (see DoubleAgreesWithLongDoubleToItsConditioning).
double Tolerance(const Case& c) { return c.ratio == 1.0 + 1e-7 ? 1e-7 : 1e-10; }

std::vector<Case> WholeRange() {
  std::vector<Case> cases;
  const double inf = std::numeric_limits<double>::infinity();
  for (double span : {1e-4, 1e-3, 0.05, 1.0, 7.0, 15.0, 30.0}) {
    for (double height : {-15.0, -5.0, -0.3, 0.0, 0.3, 5.0, 15.0}) {
      for (double ratio : {0.9999, 0.99999, 1.0 + 1e-7, 1.0001, 1.001, 1.01, 1.1, 1.5, 2.0, 3.0}) {
        for (double ea : {2.87e5, 1e8, inf}) {
          if (std::isinf(ea) && ratio <= 1) continue;  // an inextensible cable cannot be shorter than the chord
          for (double w : {0.62784, 1.8424}) cases.push_back({span, height, ratio, ea, w});
        }
      }
    }
  }
  return cases;
}

TEST(Catenary, ForwardConvergesOverTheWholeRangeAndSatisfiesIrvine) {
  int worst_iterations = 0;
  for (const Case& c : WholeRange()) {
    const double chord = std::hypot(c.span, c.height);
    const double l0 = c.ratio * chord;
    CatenarySolution<double> s;
    const Status status = SolveForward<double>({c.span, c.height}, l0, {c.w, c.ea}, nullptr, &s);
    ASSERT_EQ(status, Status::kOk) << Describe(c) << " " << Name(status);
    worst_iterations = std::max(worst_iterations, s.iterations);
    EXPECT_GT(s.horizontal_force_n, 0) << Describe(c);
    ExpectIrvineSatisfied(c.span, c.height, c.w, c.ea, s.horizontal_force_n, s.vertical_force_b_n, l0, Describe(c));
    // Vertical balance of the whole cable: the ends carry its weight. One end force is the other plus w L0,
    // rounded once (half an ulp of the larger), and the sum here rounds once more (half an ulp of w L0): on a taut
    // cable the end forces are up to 5e4 times its weight, so a bound relative to w L0 alone is their rounding.
    const double larger_end_force = std::max(std::abs(s.vertical_force_a_n), std::abs(s.vertical_force_b_n));
    EXPECT_NEAR(s.vertical_force_a_n + s.vertical_force_b_n, -c.w * l0,
                0.5 * std::numeric_limits<double>::epsilon() * (larger_end_force + c.w * l0))
        << Describe(c);
  }
  RecordProperty("worst_iterations", worst_iterations);
}

TEST(Catenary, InverseConvergesAndRoundTrips) {
  for (const Case& c : WholeRange()) {
    const double chord = std::hypot(c.span, c.height);
    const double l0 = c.ratio * chord;
    CatenarySolution<double> fwd;
    ASSERT_EQ(SolveForward<double>({c.span, c.height}, l0, {c.w, c.ea}, nullptr, &fwd), Status::kOk) << Describe(c);
    CatenarySolution<double> inv;
    const Status status = SolveInverse<double>({c.span, c.height}, fwd.horizontal_force_n, {c.w, c.ea}, nullptr, &inv);
    ASSERT_EQ(status, Status::kOk) << Describe(c) << " " << Name(status);
    ExpectIrvineSatisfied(c.span, c.height, c.w, c.ea, inv.horizontal_force_n, inv.vertical_force_b_n,
                          inv.unstrained_length_m, Describe(c));
    // Round trip: the L0 found from H is the L0 that gave H. L0 is well conditioned in H (a relative error of
    // H changes L0 far less), so this holds to 1e-12 over the whole range.
    EXPECT_NEAR(inv.unstrained_length_m, l0, 1e-12 * l0) << Describe(c);
    EXPECT_NEAR(inv.vertical_force_b_n, fwd.vertical_force_b_n, Tolerance(c) * fwd.tension_b_n) << Describe(c);
  }
}

TEST(Catenary, DoubleAgreesWithLongDoubleToItsConditioning) {
  // The long double solve sees the same double inputs, so the difference is the double solve's own error. That
  // solve stops at residuals of 4 eps of X and of |Z| + X (internal::Tolerances), evaluated with about as much
  // rounding again (asinh, sqrt: a different libm lands elsewhere within it): its forces put B within 8 eps of
  // those lengths. The end stiffness turns that into force errors, plus one rounding of each force. Relative to
  // H this is 2e-15 on slack cables, 2e-10 at strain 1e-5 and 1e-8 within 1e-7 of the chord, where H depends on
  // L0 - chord: a fixed relative tolerance is either too loose for the first or tighter than the others' rounding.
  const double eps = std::numeric_limits<double>::epsilon();
  for (const Case& c : WholeRange()) {
    const double chord = std::hypot(c.span, c.height);
    const double l0 = c.ratio * chord;
    CatenarySolution<double> d;
    CatenarySolution<long double> q;
    ASSERT_EQ(SolveForward<double>({c.span, c.height}, l0, {c.w, c.ea}, nullptr, &d), Status::kOk);
    ASSERT_EQ(SolveForward<long double>({c.span, c.height}, l0, {c.w, c.ea}, nullptr, &q), Status::kOk) << Describe(c);
    const EndStiffness<long double> k = ComputeEndStiffness(q, CableProperties<long double>{c.w, c.ea});
    const double dx = 8 * eps * c.span, dz = 8 * eps * (std::abs(c.height) + c.span);
    const double tol_h = std::abs(static_cast<double>(k.dh_dspan)) * dx +
                         std::abs(static_cast<double>(k.dh_dheight)) * dz + eps * d.horizontal_force_n;
    const double tol_v = std::abs(static_cast<double>(k.dfbz_dspan)) * dx +
                         std::abs(static_cast<double>(k.dfbz_dheight)) * dz +
                         eps * std::max(d.tension_a_n, d.tension_b_n);
    EXPECT_NEAR(d.horizontal_force_n, static_cast<double>(q.horizontal_force_n), tol_h) << Describe(c);
    EXPECT_NEAR(d.vertical_force_b_n, static_cast<double>(q.vertical_force_b_n), tol_v) << Describe(c);
    EXPECT_NEAR(d.vertical_force_a_n, static_cast<double>(q.vertical_force_a_n), tol_v) << Describe(c);
  }
}

TEST(Catenary, InextensibleSymmetricCableMatchesClosedForm) {
  // Level ends, EA = inf: L0 = (2 H / w) sinh(w X / (2 H)), each end carries half the weight.
  const double w = 0.62784, span = 12.0, h = 40.0;
  const double l0 = 2 * h / w * std::sinh(w * span / (2 * h));
  CatenarySolution<double> s;
  ASSERT_EQ(SolveInverse<double>({span, 0.0}, h, {w, std::numeric_limits<double>::infinity()}, nullptr, &s),
            Status::kOk);
  EXPECT_NEAR(s.unstrained_length_m, l0, 1e-13 * l0);
  EXPECT_NEAR(s.vertical_force_a_n, -0.5 * w * l0, 1e-12);
  EXPECT_NEAR(s.vertical_force_b_n, -0.5 * w * l0, 1e-12);
  ASSERT_EQ(SolveForward<double>({span, 0.0}, l0, {w, std::numeric_limits<double>::infinity()}, nullptr, &s),
            Status::kOk);
  EXPECT_NEAR(s.horizontal_force_n, h, 1e-10 * h);
}

TEST(Catenary, TautStraightLimitIsHookesLaw) {
  // A very stiff-to-weight ratio cable (w tiny) stretched 1e-4 along a 45 degree chord: T = EA (c / L0 - 1).
  const double ea = 2.87e5, w = 1e-9, span = 10, height = 10;
  const double chord = std::hypot(span, height);
  const double l0 = chord / (1 + 1e-4);
  CatenarySolution<double> s;
  ASSERT_EQ(SolveForward<double>({span, height}, l0, {w, ea}, nullptr, &s), Status::kOk);
  EXPECT_NEAR(s.tension_b_n, ea * 1e-4, 1e-6 * ea * 1e-4);
  EXPECT_NEAR(s.horizontal_force_n, ea * 1e-4 * span / chord, 1e-6 * ea * 1e-4);
}

TEST(Catenary, WarmStartTakesFewIterations) {
  const CableProperties<double> cable{0.62784, 2.87e5};
  CatenarySolution<double> a, b;
  ASSERT_EQ(SolveForward<double>({10.0, -4.0}, 10.8, cable, nullptr, &a), Status::kOk);
  ASSERT_EQ(SolveForward<double>({10.001, -4.0}, 10.8, cable, &a, &b), Status::kOk);
  // Newton takes the 1 mm move to the rounding floor in three steps; there the stop test compares the residual's
  // rounding with 4 eps X, and a libm whose asinh or log1p rounds otherwise may need a fourth (1 in 50 runs with
  // random one-ulp changes of their results).
  EXPECT_LE(b.iterations, 4);
  ASSERT_EQ(SolveInverse<double>({10.0, -4.0}, 500.0, cable, nullptr, &a), Status::kOk);
  ASSERT_EQ(SolveInverse<double>({10.001, -4.0}, 500.0, cable, &a, &b), Status::kOk);
  EXPECT_LE(b.iterations, 3);
}

TEST(Catenary, EndStiffnessMatchesFiniteDifferences) {
  const CableProperties<double> cable{0.62784, 2.87e5};
  const double l0 = 12.5, span = 9.0, height = -7.0, step = 1e-6;
  CatenarySolution<double> s, px, pz;
  ASSERT_EQ(SolveForward<double>({span, height}, l0, cable, nullptr, &s), Status::kOk);
  ASSERT_EQ(SolveForward<double>({span + step, height}, l0, cable, &s, &px), Status::kOk);
  ASSERT_EQ(SolveForward<double>({span, height + step}, l0, cable, &s, &pz), Status::kOk);
  const EndStiffness<double> k = ComputeEndStiffness(s, cable);
  const double scale = std::abs(k.dh_dspan) + std::abs(k.dh_dheight);
  EXPECT_NEAR(k.dh_dspan, (px.horizontal_force_n - s.horizontal_force_n) / step, 1e-4 * scale);
  EXPECT_NEAR(k.dh_dheight, (pz.horizontal_force_n - s.horizontal_force_n) / step, 1e-4 * scale);
  EXPECT_NEAR(k.dfbz_dspan, (px.vertical_force_b_n - s.vertical_force_b_n) / step, 1e-4 * scale);
  EXPECT_NEAR(k.dfbz_dheight, (pz.vertical_force_b_n - s.vertical_force_b_n) / step, 1e-4 * scale);
}

TEST(Catenary, BadInputIsRejectedAndOutputUntouched) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const CableProperties<double> cable{0.62784, 2.87e5};
  CatenarySolution<double> s;
  s.horizontal_force_n = 123.0;
  EXPECT_EQ(SolveForward<double>({0.0, 1.0}, 2.0, cable, nullptr, &s), Status::kSpanNotPositive);
  EXPECT_EQ(SolveForward<double>({-1.0, 1.0}, 2.0, cable, nullptr, &s), Status::kSpanNotPositive);
  EXPECT_EQ(SolveForward<double>({1.0, nan}, 2.0, cable, nullptr, &s), Status::kNotFinite);
  EXPECT_EQ(SolveForward<double>({1.0, 1.0}, 0.0, cable, nullptr, &s), Status::kLengthNotPositive);
  EXPECT_EQ(SolveForward<double>({1.0, 1.0}, inf, cable, nullptr, &s), Status::kNotFinite);
  EXPECT_EQ(SolveForward<double>({1.0, 1.0}, 2.0, {0.0, 2.87e5}, nullptr, &s), Status::kWeightNotPositive);
  EXPECT_EQ(SolveForward<double>({1.0, 1.0}, 2.0, {0.6, -1.0}, nullptr, &s), Status::kStiffnessNotPositive);
  EXPECT_EQ(SolveForward<double>({1.0, 1.0}, 2.0, {0.6, nan}, nullptr, &s), Status::kNotFinite);
  EXPECT_EQ(SolveForward<double>({3.0, 4.0}, 4.999, {0.6, inf}, nullptr, &s), Status::kNoSolution);
  EXPECT_EQ(SolveForward<double>({1.0, 1.0}, 2.0, cable, nullptr, nullptr), Status::kNullOutput);
  EXPECT_EQ(SolveInverse<double>({1.0, 1.0}, 0.0, cable, nullptr, &s), Status::kHorizontalForceNotPositive);
  EXPECT_EQ(SolveInverse<double>({1.0, 1.0}, -5.0, cable, nullptr, &s), Status::kHorizontalForceNotPositive);
  EXPECT_EQ(SolveInverse<double>({1.0, 1.0}, nan, cable, nullptr, &s), Status::kNotFinite);
  EXPECT_EQ(SolveInverse<double>({1000.0, 1.0}, 1e-3, cable, nullptr, &s), Status::kNoSolution);
  EXPECT_EQ(s.horizontal_force_n, 123.0);
}

}  // namespace
}  // namespace cdpr::catenary

#include "catenary/inverse_from_tension.h"

namespace cdpr::catenary {
namespace {

// The oracle is a cable chosen by its forces, not a solve: H, the vertical force V0 the cable pulls A with
// (upward positive) and L0 give B by Irvine's elastic catenary written out here in long double, with s the
// unstrained arc length from A and V(s) = V0 + w s:
//   x(L0) = H L0 / EA + (H / w) (asinh(V(L0) / H) - asinh(V0 / H))
//   z(L0) = (V0 L0 + w L0^2 / 2) / EA + (H / w) (sqrt(1 + (V(L0) / H)^2) - sqrt(1 + (V0 / H)^2))
// and the end tensions hypot(H, V0) at A, hypot(H, V(L0)) at B. From either tension and B the solver must give
// back the chosen H and L0.
TEST(CatenaryFromTension, RecoversTheTautCableFromEitherEnd) {
  const CableProperties<double> cable{0.62784, 2.87e5};
  const long double w = cable.weight_per_length_n_per_m, ea = cable.axial_stiffness_n;
  struct Chosen {
    double h, v0, l0;
  };
  // B below A, B above A, nearly vertical down, level span, lowest point between the ends.
  for (const Chosen& c : {Chosen{2000, -1000, 10}, Chosen{1500, 400, 12.5}, Chosen{5, -3000, 5}, Chosen{3000, -9.4, 30},
                          Chosen{800, -3, 12}}) {
    const long double h = c.h, v0 = c.v0, l0 = c.l0, v1 = v0 + w * l0;
    const double span = static_cast<double>(h * l0 / ea + h / w * (std::asinh(v1 / h) - std::asinh(v0 / h)));
    const double height =
        static_cast<double>((v0 * l0 + w * l0 * l0 / 2) / ea +
                            h / w * (std::sqrt(1 + (v1 / h) * (v1 / h)) - std::sqrt(1 + (v0 / h) * (v0 / h))));
    const std::string where =
        "H " + std::to_string(c.h) + " V0 " + std::to_string(c.v0) + " L0 " + std::to_string(c.l0);
    for (CableEnd which : {CableEnd::kA, CableEnd::kB}) {
      const double t = static_cast<double>(which == CableEnd::kA ? std::hypot(h, v0) : std::hypot(h, v1));
      CatenarySolution<double> back;
      ASSERT_EQ(SolveInverseFromTension<double>({span, height}, t, which, cable, &back), Status::kOk) << where;
      EXPECT_NEAR(back.unstrained_length_m, c.l0, 1e-10 * c.l0) << where;
      EXPECT_NEAR(back.horizontal_force_n, c.h, 1e-8 * t) << where;
      EXPECT_NEAR(back.vertical_force_a_n, c.v0, 1e-8 * t) << where;
    }
  }
}

TEST(CatenaryFromTension, TensionBelowTheLeastPossibleHasNoSolution) {
  // A 10 m level span of inextensible cable with w = 1: every catenary there has end tension >= ~ w X / 1.33
  // (the minimum over H of H cosh(w X / 2H)); 1 N is far below it.
  CatenarySolution<double> s;
  EXPECT_EQ(SolveInverseFromTension<double>({10.0, 0.0}, 1.0, CableEnd::kB,
                                            {1.0, std::numeric_limits<double>::infinity()}, &s),
            Status::kNoSolution);
  EXPECT_EQ(SolveInverseFromTension<double>({10.0, 0.0}, -1.0, CableEnd::kB, {1.0, 2.87e5}, &s),
            Status::kTensionNotPositive);
  EXPECT_EQ(SolveInverseFromTension<double>({10.0, 0.0}, 0.0, CableEnd::kB, {1.0, 2.87e5}, &s),
            Status::kTensionNotPositive);  // the edge: zero is not a tension either
}

// The end tensions are the magnitudes of the end forces: |tau_A|^2 = H^2 + FAz^2, |tau_B|^2 = H^2 + FBz^2
// (std::hypot, not the solver's own magnitude), and FBz - FAz is the cable's weight w L0 (papers/000 (2)).
TEST(Catenary, EndTensionsAreTheMagnitudesOfTheEndForces) {
  const CableProperties<double> cable{0.62784, 2.87e5};
  for (const auto& [span, height, ratio] : {std::tuple{9.0, -4.4, 1.001}, std::tuple{12.0, 3.0, 1.05},
                                            std::tuple{30.0, 0.0, 1.0001}, std::tuple{2.0, 8.0, 1.2}}) {
    const double l0 = ratio * std::hypot(span, height);
    CatenarySolution<double> s;
    ASSERT_EQ(SolveForward<double>({span, height}, l0, cable, nullptr, &s), Status::kOk);
    EXPECT_NEAR(s.tension_a_n, std::hypot(s.horizontal_force_n, s.vertical_force_a_n), 1e-12 * s.tension_a_n);
    EXPECT_NEAR(s.tension_b_n, std::hypot(s.horizontal_force_n, s.vertical_force_b_n), 1e-12 * s.tension_b_n);
    // Forces on the cable: -FBz at B (the platform pulls up) and FAz at A; their sum holds the weight.
    EXPECT_NEAR(-s.vertical_force_b_n - s.vertical_force_a_n, cable.weight_per_length_n_per_m * l0,
                1e-9 * s.tension_b_n);
  }
}

// An inextensible cable exactly as long as its chord would have to be straight with infinite tension: no
// solution at the edge, a (very taut) one just above it.
TEST(Catenary, InextensibleCableAsLongAsItsChordHasNoSolution) {
  const CableProperties<double> inextensible{1.0, std::numeric_limits<double>::infinity()};
  CatenarySolution<double> s;
  EXPECT_EQ(SolveForward<double>({3.0, 4.0}, 5.0, inextensible, nullptr, &s), Status::kNoSolution);
  EXPECT_EQ(SolveForward<double>({3.0, 4.0}, 5.0 * (1 + 1e-6), inextensible, nullptr, &s), Status::kOk);
}

}  // namespace
}  // namespace cdpr::catenary
