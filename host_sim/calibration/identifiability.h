// What the weighted Jacobian of a calibration says about its unknowns: the direction the data cannot see, if
// any (refused), and at the solution the singular values, each cable parameter's sigma and the largest
// correlations. Private to the calibration module.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "calibration/solver.h"

namespace cdpr::calibration::internal {

// "" when every direction is seen; else why not, naming the unknowns of the unseen direction.
std::string UnseenDirection(const Eigen::MatrixXd& weighted_jacobian, const std::vector<std::string>& names,
                            double min_singular_value_ratio);

// Each row's leverage, the diagonal of J (J^T J)^-1 J^T (0 for a zero row).
Eigen::VectorXd Leverages(const Eigen::MatrixXd& weighted_jacobian);

// The unknowns of one cable: its exit point along the gauge basis d, p, z; its encoder zero; its EA0 factor;
// its tension gauge's and slope sensor's offsets; its tension gauge's gain error.
inline constexpr int kCableSlots = 8;

// columns[i][slot]: cable i's unknown of `slot`, -1 when fixed or not solved for.
// mass_column: the carried mass factor's unknown, -1 when not solved for.
Identifiability Analyse(const Eigen::MatrixXd& weighted_jacobian, const std::vector<std::string>& names,
                        int cable_unknowns, int cable_count, const int (*columns)[kCableSlots],
                        const robot::Matrix3& basis, int mass_column);

}  // namespace cdpr::calibration::internal
