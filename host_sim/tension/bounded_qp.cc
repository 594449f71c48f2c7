#include "bounded_qp.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "feasible_region.h"

namespace cdpr::tension {
namespace {

// A primal step direction shorter than this is zero: its entries are products of the orthonormal basis
// (entries <= 1) with G^-1/2, so rounding leaves ~1e-16 where the exact value is 0.
constexpr double kZeroStep = 1e-12;
constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr int kMaxBounds = 2 * kMaxCables;

// Bound c of the 2m: cable c / 2, its lower side for even c (a . l >= b), its upper side for odd c.
struct Bound {
  NullVector normal;
  double rhs = 0;
};

Bound BoundOf(const NullSpaceForm& form, const CableVector& lower, const CableVector& upper, int c) {
  const int i = c / 2;
  Bound b;
  b.normal = form.basis.row(i).transpose();
  if (c % 2 == 0) {
    b.rhs = lower(i) - form.particular(i);
  } else {
    b.normal = -b.normal;
    b.rhs = form.particular(i) - upper(i);
  }
  return b;
}

// Rotates the pair (x, y) onto (hypot, 0): the cosine and sine, identity when both are 0.
void Givens(double x, double y, double* c, double* s) {
  const double h = std::hypot(x, y);
  *c = h > 0 ? x / h : 1.0;
  *s = h > 0 ? y / h : 0.0;
}

// The factors of Goldfarb-Idnani: J = L^-T Q with G = L L^T, and the active normals N_A satisfy
// J^T N_A = [R; 0], R upper triangular (q x q).
class ActiveSet {
 public:
  explicit ActiveSet(const NullMatrix& j) : j_(j), k_(static_cast<int>(j.rows())), r_(NullMatrix::Zero(k_, k_)) {}

  int size() const { return q_; }
  int bound(int j) const { return active_[static_cast<std::size_t>(j)]; }
  double& multiplier(int j) { return u_[static_cast<std::size_t>(j)]; }

  // Primal direction z = J2 J2^T a and dual direction r = R^-1 J1^T a of the bound with normal `a`.
  void Directions(const NullVector& a, NullVector* z, NullVector* r) const {
    const NullVector d = j_.transpose() * a;
    *z = j_.rightCols(k_ - q_) * d.tail(k_ - q_);
    *r = r_.topLeftCorner(q_, q_).triangularView<Eigen::Upper>().solve(d.head(q_));
  }

  void Add(int c, const NullVector& a, double multiplier_value) {
    NullVector d = j_.transpose() * a;
    for (int j = k_ - 1; j > q_; --j) {  // zero d below row q, rotating J's columns alike
      double c_rot = 0, s_rot = 0;
      Givens(d(j - 1), d(j), &c_rot, &s_rot);
      RotateColumns(j - 1, j, c_rot, s_rot);
      d(j - 1) = c_rot * d(j - 1) + s_rot * d(j);
      d(j) = 0;
    }
    r_.col(q_).head(q_ + 1) = d.head(q_ + 1);
    active_[static_cast<std::size_t>(q_)] = c;
    u_[static_cast<std::size_t>(q_)] = multiplier_value;
    ++q_;
  }

  void Drop(int l) {
    for (int j = l; j + 1 < q_; ++j) {
      r_.col(j) = r_.col(j + 1);
      active_[static_cast<std::size_t>(j)] = active_[static_cast<std::size_t>(j) + 1];
      u_[static_cast<std::size_t>(j)] = u_[static_cast<std::size_t>(j) + 1];
    }
    --q_;
    r_.col(q_).setZero();
    for (int j = l; j < q_; ++j) {  // R is upper Hessenberg from column l: restore it row pair by row pair
      double c_rot = 0, s_rot = 0;
      Givens(r_(j, j), r_(j + 1, j), &c_rot, &s_rot);
      for (int col = j; col < q_; ++col) {
        const double x = r_(j, col), y = r_(j + 1, col);
        r_(j, col) = c_rot * x + s_rot * y;
        r_(j + 1, col) = -s_rot * x + c_rot * y;
      }
      r_(j + 1, j) = 0;
      RotateColumns(j, j + 1, c_rot, s_rot);
    }
  }

 private:
  void RotateColumns(int a, int b, double c, double s) {
    for (int row = 0; row < k_; ++row) {
      const double x = j_(row, a), y = j_(row, b);
      j_(row, a) = c * x + s * y;
      j_(row, b) = -s * x + c * y;
    }
  }

  NullMatrix j_;
  int k_;
  NullMatrix r_;
  int q_ = 0;
  std::array<int, kMaxBounds> active_{};
  std::array<double, kMaxBounds> u_{};
};

double Slack(const Bound& b, const NullVector& x) { return b.normal.dot(x) - b.rhs; }

}  // namespace

CableVector PointOfNull(const NullSpaceForm& form, const NullVector& lambda) {
  CableVector t = form.particular;
  for (int j = 0; j < form.redundancy; ++j) t += lambda(j) * form.basis.col(j);
  return t;
}

Status MinimizeQuadraticOnBounds(const NullSpaceForm& form, const CableVector& lower, const CableVector& upper,
                                 const NullMatrix& g_matrix, const NullVector& g_vector, NullVector* lambda,
                                 std::string* error) {
  const int k = form.redundancy;
  const int bound_count = 2 * static_cast<int>(form.particular.size());
  const auto fail = [error](Status s, const std::string& what) {
    if (error != nullptr) *error = what;
    return s;
  };
  const Eigen::LLT<NullMatrix> llt(g_matrix);
  if (llt.info() != Eigen::Success) return fail(Status::kBadInput, "objective matrix not positive definite");
  // J = L^-T: solve L^T J = I.
  const NullMatrix j = llt.matrixU().solve(NullMatrix::Identity(k, k));
  NullVector x = -llt.solve(g_vector);
  ActiveSet active(j);
  const int step_limit = 10 * (bound_count + k) + 100;
  for (int step = 0; step < step_limit;) {
    // Step 1: the most violated bound; none (within the slack) means x is optimal.
    int p = -1;
    double worst = -kBoundSlackN;
    for (int c = 0; c < bound_count; ++c) {
      const double s = Slack(BoundOf(form, lower, upper, c), x);
      if (s < worst) {
        worst = s;
        p = c;
      }
    }
    if (p < 0) {
      *lambda = x;
      return Status::kOk;
    }
    const Bound bp = BoundOf(form, lower, upper, p);
    double up = 0;  // the multiplier of bound p
    // Step 2: move x and the multipliers until p is active, dropping bounds whose multiplier reaches 0.
    for (; step < step_limit; ++step) {
      NullVector z, r;
      active.Directions(bp.normal, &z, &r);
      double t1 = kInfinity;  // partial step: the first active multiplier to reach 0
      int l = -1;
      for (int jj = 0; jj < active.size(); ++jj) {
        if (r(jj) > 0 && active.multiplier(jj) / r(jj) < t1) {
          t1 = active.multiplier(jj) / r(jj);
          l = jj;
        }
      }
      const double sp = Slack(bp, x);
      const double t2 = z.norm() > kZeroStep ? -sp / z.dot(bp.normal) : kInfinity;  // full step
      const double t = std::min(t1, t2);
      if (t == kInfinity) {
        return fail(Status::kInfeasible, "cable " + std::to_string(p / 2) + "'s " + (p % 2 == 0 ? "lower" : "upper") +
                                             " bound cannot be met with the bounds already active");
      }
      if (t2 != kInfinity) x += t * z;
      for (int jj = 0; jj < active.size(); ++jj) active.multiplier(jj) -= t * r(jj);
      up += t;
      if (t2 <= t1) {
        active.Add(p, bp.normal, up);
        ++step;
        break;
      }
      active.Drop(l);
    }
  }
  return fail(Status::kNotConverged, "active set not settled after " + std::to_string(step_limit) + " steps");
}

void FindLeastViolationOnBounds(const NullSpaceForm& form, const CableVector& lower, const CableVector& upper,
                                Distribution* out) {
  const int k = form.redundancy;
  const NullMatrix identity = NullMatrix::Identity(k, k);
  const NullVector zero = NullVector::Zero(k);
  NullVector lambda = zero;
  const auto feasible_at = [&](double widening, NullVector* at) {
    const CableVector lo = lower.array() - widening, hi = upper.array() + widening;
    return MinimizeQuadraticOnBounds(form, lo, hi, identity, zero, at, nullptr) == Status::kOk;
  };
  // The particular solution (lambda = 0) violates the bounds by at most t_hi, so widening by t_hi is feasible.
  double largest_excess = 0;
  for (int i = 0; i < form.particular.size(); ++i) {
    largest_excess = std::max({largest_excess, lower(i) - form.particular(i), form.particular(i) - upper(i)});
  }
  double t_lo = 0, t_hi = largest_excess + kBoundSlackN;
  NullVector at = zero;
  for (int iteration = 0; iteration < 200 && t_hi - t_lo > 1e-9 * (1.0 + t_hi); ++iteration) {
    const double t = 0.5 * (t_lo + t_hi);
    (feasible_at(t, &at) ? t_hi : t_lo) = t;
  }
  if (feasible_at(t_hi, &at)) lambda = at;
  WriteLeastViolation(PointOfNull(form, lambda), lower, upper, out);
}

}  // namespace cdpr::tension
