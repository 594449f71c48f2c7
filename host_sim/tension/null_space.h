// The affine solution set of W t = y (W n x m of full row rank n <= m): t = particular + basis lambda, with
// `particular` the minimum-norm solution (orthogonal to the null space) and `basis` an orthonormal m x (m - n)
// basis of ker W. Orthonormality makes ||t - particular|| = ||lambda||, which the polygon's bounding box and
// the minimum-norm objective rely on.
#pragma once

#include <Eigen/Core>
#include <string>

#include "tension/problem.h"

namespace cdpr::tension {

using NullBasis = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxCables, kMaxCables>;

struct NullSpaceForm {
  int redundancy = 0;  // k = m - n
  CableVector particular;
  NullBasis basis;  // m x k
};

// kSingularWrenchMatrix (message with the pivot ratio) when rank W < n.
Status DecomposeWrenchEquation(const WrenchMatrix& w, const Wrench& rhs, NullSpaceForm* out, std::string* error);

}  // namespace cdpr::tension
