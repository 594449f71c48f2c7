// (c) Newton's method on the optimality system of the fixed point that (b) iterates.
//
// H is a fixed point of (b) when H minimises 1/2 H^T Q H over {J(H) H' = f, bounds} with its own slopes:
// Q = I - 1 1^T / m for (8) (Q = I and no bounds for the literal minimum-norm variant). With the multipliers
// nu of the n equilibrium rows and an active set A of bounds on T (papers/001 (7)), that is the square system
//   (Q H + J(H)^T nu)_i = 0            for i not in A      (stationarity; the bound's multiplier takes row i
//   T_i(H_i) - bound_i = 0             for i in A           when the bound is active)
//   J(H) H - f = 0                                          (papers/001 (4), catenary slopes at H)
// in the m + n unknowns (H, nu). Its Jacobian is analytic: d J_i / d H_i comes from d tan(beta_i) / d H_i.
// Unlike (b) it never solves a frozen-slope problem at an intermediate iterate, so it is not stopped where
// those are infeasible or where the fixed-point map expands. The active set is updated after every step
// (primal-dual: add a violated bound, drop a bound whose multiplier has the wrong sign); a backtracking line
// search on ||residual|| keeps every H_i in the catenary's domain. The result is confirmed with (b)'s own
// stopping test, ||Phi(H) - H|| <= tolerance, and Phi(H) is returned, exactly as (b) returns H^(j).
#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <limits>

#include "catenary_solve.h"
#include "robot/wrench.h"
#include "tension/catenary_distribution.h"
#include "violation_message.h"

namespace cdpr::tension {
namespace {

constexpr int kMaxUnknowns = kMaxCables + robot::kMaxDof;
using KktMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxUnknowns, kMaxUnknowns>;
using KktVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxUnknowns, 1>;
using DofMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, robot::kMaxDof, robot::kMaxDof>;
constexpr int kMaxBacktracks = 40;

enum Side : int { kFree = 0, kAtLower = -1, kAtUpper = 1 };

struct System {
  bool defined = false;
  KktVector residual;
  double norm = std::numeric_limits<double>::infinity();
  KktMatrix jacobian;
  CableVector stationarity;  // (Q H + J^T nu)_i for every cable: minus the bound multipliers on active rows
  CableVector tension;       // T_i(H_i) at B
};

class KktNewton {
 public:
  KktNewton(const TensionProblem& p, InnerSolve inner) : p_(p), m_(p.cable_count), n_(p.dof), inner_(inner) {}

  // Residual (and Jacobian if asked) at (h, nu) with the active set `side`.
  System Evaluate(const CableVector& h, const Wrench& nu, const std::array<int, kMaxCables>& side,
                  bool with_jacobian) const {
    System s;
    CableVector slope, d_slope;
    if (!(h.array() > 0).all() || CatenarySlopesAndDerivatives(p_, h, &slope, &d_slope, nullptr) != Status::kOk) {
      return s;
    }
    WrenchMatrix j(n_, m_), dj(n_, m_);
    for (int i = 0; i < m_; ++i) {
      const robot::CableGeometry& g = p_.cables[i];
      j.col(i) = robot::WrenchOfForce(robot::CableForceOnPlatform(g, 1.0, -slope(i)), g.attachment_offset_m, n_);
      dj.col(i) = robot::WrenchOfForce(robot::Vector3(0, 0, -d_slope(i)), g.attachment_offset_m, n_);
    }
    const CableVector secant = (1.0 + slope.array().square()).sqrt();
    s.tension = h.cwiseProduct(secant);
    s.stationarity = QTimes(h) + j.transpose() * nu;
    s.residual.resize(m_ + n_);
    for (int i = 0; i < m_; ++i) {
      const int side_i = side[static_cast<std::size_t>(i)];
      s.residual(i) = side_i == kFree ? s.stationarity(i)
                                      : s.tension(i) - (side_i == kAtUpper ? p_.tension_max_n : p_.tension_min_n);
    }
    s.residual.tail(n_) = j * h - p_.required_wrench_n;
    s.norm = s.residual.norm();
    s.defined = std::isfinite(s.norm);
    if (!with_jacobian) return s;
    s.jacobian = KktMatrix::Zero(m_ + n_, m_ + n_);
    for (int i = 0; i < m_; ++i) {
      if (side[static_cast<std::size_t>(i)] == kFree) {
        for (int k = 0; k < m_; ++k) s.jacobian(i, k) = QEntry(i, k);
        s.jacobian(i, i) += dj.col(i).dot(nu);
        s.jacobian.block(i, m_, 1, n_) = j.col(i).transpose();
      } else {  // d T / d H = sec + H tan dtan / sec
        s.jacobian(i, i) = secant(i) + h(i) * slope(i) * d_slope(i) / secant(i);
      }
      s.jacobian.block(m_, i, n_, 1) = j.col(i) + h(i) * dj.col(i);
    }
    return s;
  }

  // Least-squares multipliers of the stationarity rows: argmin ||Q H + J^T nu||.
  Wrench InitialMultipliers(const CableVector& h) const {
    CableVector slope;
    if (CatenarySlopes(p_, h, &slope, nullptr) != Status::kOk) return Wrench::Zero(n_);
    WrenchMatrix j(n_, m_);
    for (int i = 0; i < m_; ++i) {
      const robot::CableGeometry& g = p_.cables[i];
      j.col(i) = robot::WrenchOfForce(robot::CableForceOnPlatform(g, 1.0, -slope(i)), g.attachment_offset_m, n_);
    }
    const DofMatrix normal = j * j.transpose();
    return -normal.ldlt().solve(j * QTimes(h));
  }

  bool bounded() const { return inner_ == InnerSolve::kMinimumVariance; }

 private:
  CableVector QTimes(const CableVector& h) const {
    return inner_ == InnerSolve::kMinimumVariance ? CableVector(h.array() - h.mean()) : h;
  }
  double QEntry(int i, int k) const {
    const double identity = i == k ? 1.0 : 0.0;
    return inner_ == InnerSolve::kMinimumVariance ? identity - 1.0 / m_ : identity;
  }

  const TensionProblem& p_;
  int m_, n_;
  InnerSolve inner_;
};

// Primal-dual active-set update of each cable's side from the tensions and stationarity `at` the new
// iterate; true when a side changed.
bool UpdateActiveSet(const TensionProblem& p, const System& at, std::array<int, kMaxCables>* sides) {
  bool changed = false;
  for (int i = 0; i < p.cable_count; ++i) {
    int& s = (*sides)[static_cast<std::size_t>(i)];
    const int before = s;
    if (s == kFree && at.tension(i) > p.tension_max_n) s = kAtUpper;
    if (s == kFree && at.tension(i) < p.tension_min_n) s = kAtLower;
    // A bound's multiplier is -stationarity (upper) or +stationarity (lower), and must be >= 0; only a
    // bound that was active in the step has one. A row that was free has stationarity ~0 of either sign:
    // testing it would drop a bound in the update that activates it, and Newton would converge on a point
    // that violates it (caught only by the final ||Phi(H) - H|| test, as kNotConverged).
    if (before == kAtUpper && at.stationarity(i) > 0) s = kFree;
    if (before == kAtLower && at.stationarity(i) < 0) s = kFree;
    changed |= s != before;
  }
  return changed;
}

// The start of (b), step 2 (massless slopes), so that the iteration counts compare like with like; if that
// frozen problem has no solution within the bounds, its minimum-norm solution lifted to tension_min.
Status StartOfB(const TensionProblem& p, const IterationOptions& options, CableVector* h, Distribution* d) {
  ++d->inner_solves;
  if (FrozenSlopeSolve(p, ChordSlopes(p), options.inner, h, d) == Status::kOk) return Status::kOk;
  ++d->inner_solves;
  if (Status s = FrozenSlopeSolve(p, ChordSlopes(p), InnerSolve::kMinimumNormThenOptimize, h, d); s != Status::kOk) {
    return s;
  }
  *h = h->cwiseMax(p.tension_min_n);
  return Status::kOk;
}

// (b)'s stopping test at the Newton result `h`, and its returned value Phi(H) into d; then step 6 for the
// literal variant. On failure `why` says what failed.
Status FixedPointResult(const TensionProblem& p, const IterationOptions& options, CableVector h, Distribution* out,
                        std::string* why) {
  Distribution& d = *out;
  const auto fail = [&](Status s, const std::string& what) {
    *why = what;
    return s;
  };
  CableVector slopes, phi;
  if (Status s = CatenarySlopes(p, h, &slopes, &d.message); s != Status::kOk) return fail(s, d.message);
  ++d.inner_solves;
  if (Status s = FrozenSlopeSolve(p, slopes, options.inner, &phi, &d); s != Status::kOk) {
    return fail(s, s == Status::kInfeasible ? ViolationMessage(p, d, "tension T") : d.message);
  }
  const double fixed_point_gap = (phi - h).norm();
  if (!(fixed_point_gap <= std::max(options.tolerance_n, 1e-9 * h.norm()))) {
    return fail(Status::kNotConverged, "||Phi(H) - H|| = " + Num(fixed_point_gap) + " N at the end");
  }
  d.horizontal_force_n = phi;
  if (options.inner == InnerSolve::kMinimumNormThenOptimize) {
    if (Status s = CatenarySlopes(p, phi, &slopes, &d.message); s != Status::kOk) return fail(s, d.message);
    ++d.inner_solves;
    if (Status s = FrozenSlopeSolve(p, slopes, InnerSolve::kMinimumVariance, &h, &d); s != Status::kOk) {
      return fail(s, s == Status::kInfeasible ? ViolationMessage(p, d, "tension T") : d.message);
    }
    d.horizontal_force_n = h;
  }
  return Status::kOk;
}

}  // namespace

Status DistributeNewton(const TensionProblem& p, const IterationOptions& options, Distribution* out) {
  return DistributeOnBranch(p, options, &NewtonFrom, out);
}

Status NewtonFrom(const TensionProblem& p, const IterationOptions& options, const CableVector* start,
                  Distribution* out) {
  Distribution& d = *out;
  d = Distribution{};
  if ((d.status = ValidateCatenaryProblem(p, &d.message)) != Status::kOk) return d.status;
  const int m = p.cable_count, n = p.dof;
  const auto fail = [&](Status s, const std::string& what) {
    d.status = s;
    d.message = "Newton step " + std::to_string(d.iterations) + ": " + what;
    FillCatenaryForces(p, &d);
    return s;
  };
  CableVector h;
  if (start != nullptr) {
    h = *start;
  } else if (Status s = StartOfB(p, options, &h, &d); s != Status::kOk) {
    d.horizontal_force_n = CableVector::Zero(m);
    return fail(s, d.message);
  }
  d.horizontal_force_n = h;
  const KktNewton newton(p, options.inner);
  Wrench nu = newton.InitialMultipliers(h);
  std::array<int, kMaxCables> side{};
  System current = newton.Evaluate(h, nu, side, true);
  if (!current.defined) return fail(Status::kSlopeUndefined, "start outside the catenary's domain");
  bool converged = false;
  while (d.iterations < options.max_iterations) {
    ++d.iterations;
    const KktVector step = -current.jacobian.fullPivLu().solve(current.residual);
    if (!step.allFinite()) return fail(Status::kNotConverged, "singular Newton matrix");
    double length = 1.0;
    System trial;
    CableVector trial_h;
    Wrench trial_nu;
    int backtracks = 0;
    for (; backtracks < kMaxBacktracks; ++backtracks) {
      length = std::ldexp(1.0, -backtracks);  // halved per backtrack, exactly (no float loop counter)
      trial_h = h + length * step.head(m);
      trial_nu = nu + length * step.tail(n);
      trial = newton.Evaluate(trial_h, trial_nu, side, false);
      if (trial.defined && trial.norm <= (1.0 - 1e-4 * length) * current.norm) break;
    }
    if (backtracks == kMaxBacktracks) {
      // No decrease along the Newton direction: at a residual at rounding level that is convergence.
      if (current.norm <= 1e-9 * (1.0 + p.required_wrench_n.norm())) {
        converged = true;
        break;
      }
      return fail(Status::kNotConverged, "line search stalled at residual " + Num(current.norm));
    }
    d.last_step_n = length * step.head(m).norm();
    h = trial_h;
    nu = trial_nu;
    const bool changed = newton.bounded() && UpdateActiveSet(p, newton.Evaluate(h, nu, side, false), &side);
    current = newton.Evaluate(h, nu, side, true);
    if (!current.defined) return fail(Status::kSlopeUndefined, "iterate outside the catenary's domain");
    if (!changed && d.last_step_n <= options.tolerance_n) {
      converged = true;
      break;
    }
  }
  d.horizontal_force_n = h;
  if (!converged) {
    return fail(Status::kNotConverged, "limit reached, last step " + Num(d.last_step_n) + " N");
  }
  std::string why;
  if (Status s = FixedPointResult(p, options, h, &d, &why); s != Status::kOk) return fail(s, why);
  FillCatenaryForces(p, &d);
  d.status = Status::kOk;
  d.message.clear();
  return d.status;
}

}  // namespace cdpr::tension
