// The plant's quasi-static platform: the pose where the exact elastic-catenary forces of the cables balance
// gravity, found incrementally from the previous tick's pose (chord Newton: the Jacobian of the wrench
// residual is taken by central differences once and kept while it keeps converging, so a tick with a small
// change of the lengths costs 1-3 residual evaluations of 8 warm-started catenary solves).
//
// ADAPTER NOTE: the general forward-statics solver belongs to host_sim/statics (the physics module); it had
// not landed when the simulator was written. This class is the simulator's own incremental solver of the
// same equations, sized for per-tick use; docs/simulation.md says so.
#pragma once

#include <array>
#include <string>

#include <Eigen/Core>
#include <Eigen/LU>

#include "catenary/catenary.h"
#include "robot/pose.h"
#include "robot/robot_model.h"

namespace cdpr::sim {

class PlatformStatics {
 public:
  // Solves from `start`; false (and `error`) when the residual does not fall below the tolerance.
  bool Solve(const robot::RobotModel& robot, const robot::MassProperties& body, const double* lengths_m,
             const robot::Pose& start, robot::Pose* out, int* iterations, std::string* error);

  // The cable solutions at the pose Solve returned (so the caller need not solve them again).
  const catenary::CatenarySolution<double>& solution(int i) const { return accepted_[static_cast<std::size_t>(i)]; }

  // Force tolerance (N); the moment tolerance is the same number in N m (the platform's stiffness, ~1e5 N/m,
  // turns it into 1e-10 m).
  double tolerance_n = 1e-5;

 private:
  using Vector6 = Eigen::Matrix<double, 6, 1>;
  using Matrix6 = Eigen::Matrix<double, 6, 6>;
  bool Residual(const robot::RobotModel& robot, const robot::MassProperties& body, const double* lengths_m,
                const robot::Pose& pose, Vector6* r, std::string* error);
  bool RefreshJacobian(const robot::RobotModel& robot, const robot::MassProperties& body, const double* lengths_m,
                       const robot::Pose& pose, std::string* error);

  Matrix6 jacobian_ = Matrix6::Zero();
  Eigen::FullPivLU<Matrix6> lu_;
  bool have_jacobian_ = false;
  std::array<catenary::CatenarySolution<double>, 12> warm_{};
  std::array<catenary::CatenarySolution<double>, 12> accepted_{};
};

robot::Pose Perturb(const robot::Pose& pose, const Eigen::Matrix<double, 6, 1>& delta);

}  // namespace cdpr::sim
