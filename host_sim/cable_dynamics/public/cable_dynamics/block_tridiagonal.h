// Solves a symmetric block-tridiagonal system of 3x3 blocks (the implicit step of a chain of nodes) by block
// Gaussian elimination without pivoting, O(n): safe for the step's matrix, which is symmetric positive
// definite (mass plus positive semi-definite stiffness and damping).
#pragma once

#include <Eigen/Dense>
#include <vector>

namespace cdpr::cable_dynamics {

// diagonal[i], upper[i] couples unknown i with i + 1 (upper has one entry fewer); rhs is overwritten with
// the solution. Returns false if a pivot block is singular.
bool SolveBlockTridiagonal(std::vector<Eigen::Matrix3d> diagonal, std::vector<Eigen::Matrix3d> upper,
                           std::vector<Eigen::Vector3d>* rhs);

}  // namespace cdpr::cable_dynamics
