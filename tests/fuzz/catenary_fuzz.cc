// Fuzzes the exact elastic catenary solvers (host_sim/catenary: SolveForward, SolveInverse,
// SolveInverseFromTension) with any doubles for the cable end, the length/force/tension, the cable and a
// warm start. Properties:
//  - no crash, no UB (ASan + UBSan);
//  - a bad input gets the status that names a bad input it really has (kNotFinite, k...NotPositive), a good
//    input one of kOk, kNoSolution, kNotConverged; the output is untouched unless kOk;
//  - kOk: every output finite, H > 0, L0 > 0, the end tensions >= H, FAz + FBz = -w L0, the given L0 (forward)
//    or H (inverse) returned unchanged, and the cable really ends at (X, Z): Irvine's equations (papers/000
//    (1a), (1b) at s = L0), evaluated here independently in long double in a cancellation-free form, give X
//    and Z within 1e-8 of X + |Z| + L0 plus what the rounding of the returned doubles explains, wherever every
//    nonzero input and output is within 1e-100..1e100 (beyond, double intermediates under/overflow);
//  - from tension: the tension at the requested end equals the given one to 1e-9.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <utility>

#include "catenary/catenary.h"
#include "catenary/inverse_from_tension.h"
#include "fuzz_input.h"

namespace {

using namespace cdpr::catenary;
using LD = long double;

// asinh(b) - asinh(a) divided by (b - a), for b > a, without cancellation.
LD AsinhSlope(LD a, LD b) {
  if (a < 0 && b > 0) return (std::asinh(b) - std::asinh(a)) / (b - a);
  if (b <= 0) {  // asinh is odd
    const LD p = -b;
    a = -a;
    b = p;
    std::swap(a, b);
  }
  // 0 <= a < b: asinh(b) - asinh(a) = asinh((b - a)(b + a) / (b sqrt(1 + a^2) + a sqrt(1 + b^2))).
  const LD den = b * std::sqrt(1 + a * a) + a * std::sqrt(1 + b * b);
  const LD q = (a + b) / den;  // = u / (b - a)
  const LD u = (b - a) * q;
  const LD asinh_over_u = u == 0 ? LD(1) : std::asinh(u) / u;
  return asinh_over_u * q;
}

// Where a cable of unstrained length L0, horizontal force H and vertical force Va at A (the force on A,
// upward positive) ends, from A at the origin: Irvine's elastic catenary, papers/000 (1a), (1b).
void IrvineCableEnd(LD h, LD va, LD l0, LD w, LD compliance, LD* x, LD* z) {
  const LD a = va / h;
  const LD delta = w * l0 / h;
  const LD b = a + delta;
  *x = h * l0 * compliance + l0 * AsinhSlope(a, b);
  *z = compliance * (w * l0 * l0 / 2 + va * l0) + l0 * (a + b) / (std::sqrt(1 + a * a) + std::sqrt(1 + b * b));
}

bool Finite(double v) { return std::isfinite(v); }

void CheckSolution(const CatenarySolution<double>& s, const PlaneEndpoint<double>& end,
                   const CableProperties<double>& cable) {
  CDPR_FUZZ_REQUIRE(Finite(s.horizontal_force_n) && Finite(s.vertical_force_a_n) && Finite(s.vertical_force_b_n) &&
                    Finite(s.unstrained_length_m) && Finite(s.tension_a_n) && Finite(s.tension_b_n));
  CDPR_FUZZ_REQUIRE(s.horizontal_force_n > 0 && s.unstrained_length_m > 0);
  CDPR_FUZZ_REQUIRE(s.tension_a_n >= s.horizontal_force_n && s.tension_b_n >= s.horizontal_force_n);
  CDPR_FUZZ_REQUIRE(s.iterations >= 0);
  const double w = cable.weight_per_length_n_per_m;
  const double weight = w * s.unstrained_length_m;
  CDPR_FUZZ_REQUIRE(std::fabs(s.vertical_force_a_n + s.vertical_force_b_n + weight) <=
                    1e-12 * (std::fabs(s.vertical_force_a_n) + std::fabs(s.vertical_force_b_n) + weight));
  // The accuracy check below needs every product of up to three of the values in double's normal range, as
  // the solver computes in double: it applies when every nonzero input and output is within 1e-100..1e100.
  const double magnitudes[] = {end.span_m,
                               end.height_m,
                               w,
                               cable.axial_stiffness_n,
                               s.horizontal_force_n,
                               s.vertical_force_a_n,
                               s.vertical_force_b_n,
                               s.unstrained_length_m};
  for (double v : magnitudes) {
    const double a = std::fabs(v);
    if (a != 0 && !std::isinf(a) && (a < 1e-100 || a > 1e100)) return;
  }
  // The returned H, Va and L0 are doubles: their rounding alone moves the end, by as much as the equations'
  // sensitivity allows (huge for, e.g., a cable stretched by orders of magnitude, where the terms of (1b)
  // cancel). That uncertainty is measured by evaluating at the neighbouring doubles; the check allows 64 times
  // it, plus 1e-8 of X + |Z| + L0.
  const LD h = s.horizontal_force_n, va = s.vertical_force_a_n, l0 = s.unstrained_length_m;
  const LD compliance = LD(1) / LD(cable.axial_stiffness_n);
  LD x = 0, z = 0;
  IrvineCableEnd(h, va, l0, w, compliance, &x, &z);
  LD dev_x = 0, dev_z = 0;
  const double next_h[2] = {std::nextafter(s.horizontal_force_n, 0.0), std::nextafter(s.horizontal_force_n, 1e308)};
  const double next_va[2] = {std::nextafter(s.vertical_force_a_n, -1e308), std::nextafter(s.vertical_force_a_n, 1e308)};
  const double next_l0[2] = {std::nextafter(s.unstrained_length_m, 0.0), std::nextafter(s.unstrained_length_m, 1e308)};
  for (int k = 0; k < 6; ++k) {
    const LD hk = k / 2 == 0 ? LD(next_h[k % 2]) : h;
    const LD vk = k / 2 == 1 ? LD(next_va[k % 2]) : va;
    const LD lk = k / 2 == 2 ? LD(next_l0[k % 2]) : l0;
    if (!(hk > 0) || !(lk > 0) || !std::isfinite(static_cast<double>(vk)) || !std::isfinite(static_cast<double>(lk))) {
      continue;
    }
    LD xk = 0, zk = 0;
    IrvineCableEnd(hk, vk, lk, w, compliance, &xk, &zk);
    dev_x = std::fmax(dev_x, std::fabs(xk - x));
    dev_z = std::fmax(dev_z, std::fabs(zk - z));
  }
  const LD scale = LD(end.span_m) + std::fabs(LD(end.height_m)) + l0;
  CDPR_FUZZ_REQUIRE(std::fabs(x - LD(end.span_m)) <= 1e-8L * scale + 64 * dev_x);
  CDPR_FUZZ_REQUIRE(std::fabs(z - LD(end.height_m)) <= 1e-8L * scale + 64 * dev_z);
}

bool IsInputStatus(Status s) {
  return s == Status::kNotFinite || s == Status::kSpanNotPositive || s == Status::kLengthNotPositive ||
         s == Status::kWeightNotPositive || s == Status::kStiffnessNotPositive ||
         s == Status::kHorizontalForceNotPositive || s == Status::kTensionNotPositive;
}

// The bad-input statuses the end, the cable and the third value `v` justify (a bit per Status).
unsigned BadInputs(const PlaneEndpoint<double>& end, const CableProperties<double>& cable, double v, Status v_status) {
  unsigned bad = 0;
  auto mark = [&](Status s) { bad |= 1u << static_cast<unsigned>(s); };
  if (!Finite(end.span_m) || !Finite(end.height_m) || !Finite(cable.weight_per_length_n_per_m) ||
      std::isnan(cable.axial_stiffness_n) || !Finite(v)) {
    mark(Status::kNotFinite);
  }
  if (!(end.span_m > 0)) mark(Status::kSpanNotPositive);
  if (!(cable.weight_per_length_n_per_m > 0)) mark(Status::kWeightNotPositive);
  if (!(cable.axial_stiffness_n > 0)) mark(Status::kStiffnessNotPositive);
  if (!(v > 0)) mark(v_status);
  return bad;
}

template <typename Solve>
Status CheckCall(const PlaneEndpoint<double>& end, const CableProperties<double>& cable, double v, Status v_status,
                 CatenarySolution<double>* out, Solve solve) {
  CatenarySolution<double> before;
  std::memset(static_cast<void*>(&before), 0x33, sizeof before);
  std::memcpy(static_cast<void*>(out), &before, sizeof before);
  const Status s = solve(out);
  const unsigned bad = BadInputs(end, cable, v, v_status);
  if (bad != 0) {
    CDPR_FUZZ_REQUIRE(IsInputStatus(s) && (bad & (1u << static_cast<unsigned>(s))) != 0);
  } else {
    CDPR_FUZZ_REQUIRE(s == Status::kOk || s == Status::kNoSolution || s == Status::kNotConverged);
  }
  if (s != Status::kOk) CDPR_FUZZ_REQUIRE(std::memcmp(out, &before, sizeof before) == 0);
  return s;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  cdpr::fuzz::FuzzInput in(data, size);
  const std::uint8_t mode = in.Take<std::uint8_t>();
  const PlaneEndpoint<double> end{in.Take<double>(), in.Take<double>()};
  const double value = in.Take<double>();  // L0, H or the end tension, by mode
  CableProperties<double> cable{in.Take<double>(), in.Take<double>()};
  if (mode & 0x10) cable.axial_stiffness_n = std::numeric_limits<double>::infinity();
  CatenarySolution<double> warm;
  warm.horizontal_force_n = in.Take<double>();
  warm.vertical_force_b_n = in.Take<double>();
  warm.unstrained_length_m = in.Take<double>();
  const CatenarySolution<double>* warm_start = (mode & 0x20) ? &warm : nullptr;

  CatenarySolution<double> out;
  switch (mode % 3) {
    case 0: {
      const Status s = CheckCall(end, cable, value, Status::kLengthNotPositive, &out, [&](CatenarySolution<double>* o) {
        return SolveForward<double>(end, value, cable, warm_start, o);
      });
      if (s == Status::kOk) {
        CheckSolution(out, end, cable);
        CDPR_FUZZ_REQUIRE(out.unstrained_length_m == value);
      }
      break;
    }
    case 1: {
      const Status s = CheckCall(
          end, cable, value, Status::kHorizontalForceNotPositive, &out,
          [&](CatenarySolution<double>* o) { return SolveInverse<double>(end, value, cable, warm_start, o); });
      if (s == Status::kOk) {
        CheckSolution(out, end, cable);
        CDPR_FUZZ_REQUIRE(out.horizontal_force_n == value);
      }
      break;
    }
    default: {
      const CableEnd which = (mode & 0x40) ? CableEnd::kA : CableEnd::kB;
      const Status s = CheckCall(
          end, cable, value, Status::kTensionNotPositive, &out,
          [&](CatenarySolution<double>* o) { return SolveInverseFromTension<double>(end, value, which, cable, o); });
      if (s == Status::kOk) {
        CheckSolution(out, end, cable);
        const double tension = which == CableEnd::kA ? out.tension_a_n : out.tension_b_n;
        CDPR_FUZZ_REQUIRE(std::fabs(tension - value) <= 1e-9 * value);
      }
      break;
    }
  }
  return 0;
}
