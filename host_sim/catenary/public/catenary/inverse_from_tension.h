// Inverse from a measured tension: the cable between A and B whose tension magnitude at one end is T -> H, L0
// and the end forces. For fixed ends, the end tension as a function of H has a minimum (a very slack cable
// is as tense as a taut one), so two cables fit a T above that minimum: this returns the taut one (the
// larger H), which is the one a winch holds. T below the minimum: kNoSolution.
//
// Outer safeguarded Newton on H (bracketed, bisection in log H when a step leaves the bracket), each step an
// inverse solve from H (warm-started), with dT/dH from the inner Jacobian by implicit differentiation.
#pragma once

#include "catenary/catenary.h"

namespace cdpr::catenary {

enum class CableEnd { kA, kB };

namespace internal {
// sqrt(lo hi), also where the product under- or overflows.
template <typename T>
T GeometricMean(T lo, T hi) {
  using M = cable::ScalarMath<T>;
  const T product = lo * hi;
  if (product > T(0) && M::IsFinite(product)) return M::Sqrt(product);
  return M::Sqrt(lo) * M::Sqrt(hi);
}
}  // namespace internal

template <typename T>
Status SolveInverseFromTension(const PlaneEndpoint<T>& end, T tension_n, CableEnd which,
                               const CableProperties<T>& cable, CatenarySolution<T>* out) {
  using M = cable::ScalarMath<T>;
  if (out == nullptr) return Status::kNullOutput;
  if (Status s = internal::ValidateCommon(end, cable); s != Status::kOk) return s;
  if (!M::IsFinite(tension_n)) return Status::kNotFinite;
  if (!(tension_n > T(0))) return Status::kTensionNotPositive;
  const T w = cable.weight_per_length_n_per_m;
  const T compliance = internal::Compliance(cable);
  const T chord = M::Sqrt(end.span_m * end.span_m + end.height_m * end.height_m);
  const T eps = std::numeric_limits<T>::epsilon();

  T h = tension_n * end.span_m / chord;  // the straight cable's H
  T lo = T(0), hi = T(-1);               // taut-branch bracket: tension(lo) < T or lo left of the minimum
  CatenarySolution<T> s, prev;
  bool have_prev = false;
  for (int it = 0; it < 200; ++it) {
    // Extreme inputs (spans or tensions near the ends of the exponent range) can drive H to 0 or infinity;
    // the inner solve would then report a bad H the caller never gave.
    if (!(h > T(0)) || !M::IsFinite(h)) return Status::kNotConverged;
    Status st = SolveInverse<T>(end, h, cable, have_prev ? &prev : nullptr, &s);
    if (st == Status::kNotConverged && have_prev) st = SolveInverse<T>(end, h, cable, nullptr, &s);  // far jump
    if (st == Status::kNoSolution) {  // far too slack: go up
      lo = h;
      h = hi > T(0) ? internal::GeometricMean(lo, hi) : T(4) * h;
      continue;
    }
    if (st != Status::kOk) return st;
    prev = s;
    have_prev = true;
    // d(L0, Vb)/dH at fixed ends, from the inner Jacobian at fixed Vb.
    const T vb = -s.vertical_force_b_n, va = s.vertical_force_a_n, l0 = s.unstrained_length_m;
    const Profile<T> p = EvaluateProfile(h, va, vb, l0, w, compliance);
    const T det = p.dspan_dl0 * p.dheight_dvb - p.dspan_dvb * p.dheight_dl0;
    const T dl0_dh = -(p.dheight_dvb * p.dspan_dh - p.dspan_dvb * p.dheight_dh) / det;
    const T dvb_dh = -(p.dspan_dl0 * p.dheight_dh - p.dheight_dl0 * p.dspan_dh) / det;
    T tension, slope;
    if (which == CableEnd::kB) {
      tension = s.tension_b_n;
      slope = (h + vb * dvb_dh) / tension;
    } else {
      tension = s.tension_a_n;
      slope = (h + va * (dvb_dh - w * dl0_dh)) / tension;
    }
    const T error = tension - tension_n;
    if (internal::Abs(error) <= T(8) * eps * tension_n) {
      *out = s;
      out->iterations = it;
      return Status::kOk;
    }
    if (slope > T(0) && error > T(0)) {
      hi = h;
    } else {
      lo = h;  // tension too low on the taut branch, or left of the minimum
    }
    if (hi > T(0) && (hi - lo) <= T(1e-9) * hi) {
      // The bracket closed around the minimum of the tension without reaching T: T is below the least
      // tension any cable between A and B can have (or within 1e-9 of it, where H is ill-defined anyway).
      if (internal::Abs(error) <= T(1e-9) * tension_n) {
        *out = s;
        out->iterations = it;
        return Status::kOk;
      }
      return Status::kNoSolution;
    }
    T next = slope > T(0) ? h - error / slope : T(-1);
    const bool inside = next > lo && (hi < T(0) || next < hi) && next < T(16) * h && next > h / T(16);
    if (!inside) next = hi > T(0) ? (lo > T(0) ? internal::GeometricMean(lo, hi) : T(0.5) * hi) : T(4) * h;
    h = next;
  }
  return Status::kNotConverged;
}

}  // namespace cdpr::catenary
