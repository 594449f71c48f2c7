// Shared fixed-capacity Eigen types of the host robot model: sized at run time (m cables, n = 3 or 6 DOF),
// stored inline (no heap), so per-pose code (IK, wrench matrices, tension distribution) never allocates.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace cdpr::robot {

inline constexpr int kMaxCables = 12;
inline constexpr int kMaxDof = 6;

using Vector3 = Eigen::Vector3d;
using Matrix3 = Eigen::Matrix3d;

// n x m: one column per cable, rows (force; moment about the platform origin P) or (force) for a point mass.
using WrenchMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxDof, kMaxCables>;
// n x 1 wrench at P: (fx, fy, fz, mx, my, mz) or (fx, fy, fz).
using Wrench = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxDof, 1>;
// m x 1: one value per cable (horizontal forces, tensions, lengths).
using CableVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxCables, 1>;

}  // namespace cdpr::robot
