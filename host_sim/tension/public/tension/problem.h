// One tension-distribution problem (a pose of a robot with its load) and the result every method returns.
//
// Assumptions (the papers leave them open; every method here makes the same ones):
//  - Wrenches are taken at the platform origin P (world axes), with gravity applied at the centre of mass
//    Pc: f = -(gravity wrench at P) - (external wrench at P). papers/000 writes the equilibrium at Pc; the two
//    are the same equations up to an invertible row operation (moments shifted by Pc - P), so the set of
//    solutions tbx, the feasible polygon, its centroid and the minimum-norm point are identical.
//  - The mass is whatever `body` says: the whole carried mass (platform + payload) with one centre of mass
//    in the platform frame. For CoGiRo the tests and the CLI use the papers' total masses (210 kg for Table
//    I, 500 kg for Fig. 3) at the CAD centre of mass of cogiro.json, i.e. the payload is assumed to sit at
//    the platform's own centre of mass; the table1_static_poses_com_m poses are positions of Pc, orientation
//    identity (papers/000 VI-A: alpha = (0 0 0)), turned into P with robot::PoseFromCenterOfMass.
//  - A cable's force on the platform is -tbx u_i + v_i e_z (robot/wrench.h), u_i the horizontal direction
//    A_i -> B_i, v_i = -tbz_i the vertical force on B, positive upward. (20) gives v_i = -tan(beta0_i) tbx_i
//    - w L_i / 2 with tan(beta0) = zb / xb < 0 for B below A: the constant -w L / 2 (half the cable's weight
//    hangs on the platform) goes into f0. The catenary methods (b), (c) use the inextensible catenary of
//    papers/001 (1)-(2), i.e. papers/000 (17): v_i = -tbx_i tan(beta_i(tbx_i)); EA does not enter.
//  - Bounds: method (a) bounds the horizontal forces tbx (papers/000 (24)); methods (b), (c) bound the
//    tension at B, T_i = tbx_i sqrt(1 + tan^2 beta_i) (papers/001 (6), (7)). One [min, max] for all cables.
#pragma once

#include <array>
#include <string>

#include "robot/inverse_kinematics.h"
#include "robot/pose.h"
#include "robot/robot_model.h"
#include "robot/types.h"
#include "tension/status.h"

namespace cdpr::tension {

using robot::CableVector;
using robot::kMaxCables;
using robot::Wrench;
using robot::WrenchMatrix;

struct TensionProblem {
  int dof = 0;                           // n: 6, or 3 for a point mass
  int cable_count = 0;                   // m >= n
  robot::CableGeometries cables;         // the cables' vertical planes at the pose (robot::InverseKinematics)
  Wrench required_wrench_n;              // f: the wrench the cables must apply at P (papers/000 (23) right side)
  double weight_per_length_n_per_m = 0;  // w of every cable
  double tension_min_n = 0;              // lower bound: on tbx for (a), on T at B for (b), (c)
  double tension_max_n = 0;
};

// Builds the problem of carrying `body` at `pose` with no external wrench; the cable weight and the bounds
// default to the robot's and may be overwritten afterwards (e.g. a doubled cable weight). On failure
// `error` names the bad value.
Status MakeProblem(const robot::RobotModel& robot, const robot::Pose& pose, const robot::MassProperties& body,
                   TensionProblem* out, std::string* error);

// Checks of a problem's fields shared by every method (sizes, finiteness, bounds order, spans > 0, w >= 0).
Status ValidateProblem(const TensionProblem& problem, std::string* error);
// The same plus w > 0, for the catenary methods (b) and (c).
Status ValidateCatenaryProblem(const TensionProblem& problem, std::string* error);

// One bound a result fails: the cable, which side, and by how much (N, > 0).
struct ViolatedBound {
  int cable = 0;
  bool upper = false;
  double excess_n = 0;
};

// Which equilibrium of the catenary problem a result of (b) or (c) is. The coupled problem can have more than
// one solution (3 at every sample of the camera robot's line at its stated cable weight and up to 3x, found by
// FindEquilibria): besides the one reached by continuation from the straight-line solution as the cable weight
// grows from 0 (the physical branch: it exists down to the light-cable limit where all models agree), others
// in which some cable sags below its attachment and pulls the platform down there.
enum class Branch {
  kUnchecked,                  // (a), T^s, or a (b)/(c) result whose branch could not be determined
  kContinuedFromStraightLine,  // continuation in the cable weight from the straight-line solution
  kSecondary,                  // another equilibrium (returned only when asked for, BranchSearch::kDirect)
};

constexpr const char* Name(Branch b) {
  switch (b) {
    case Branch::kUnchecked: return "unchecked";
    case Branch::kContinuedFromStraightLine: return "main";
    case Branch::kSecondary: return "secondary";
  }
  return "unknown";
}

struct Distribution {
  Status status = Status::kBadInput;
  std::string message;             // empty on kOk; otherwise names the value / bounds / iteration at fault
  CableVector horizontal_force_n;  // tbx per cable (on kInfeasible: the least-violating vector found)
  CableVector vertical_force_b_n;  // v_i = -tbz_i, force on the platform at B, positive upward
  CableVector tension_b_n;         // |tau_b|
  int iterations = 0;              // outer iterations (b: fixed-point steps, c: Newton steps, a: 0), summed
                                   // over the stages of a continuation
  int inner_solves = 0;            // frozen-slope solves performed (the unit of work of (b) and (c))
  double last_step_n = 0;          // (b), (c): ||H(j) - H(j-1)|| of the last iteration
  int violated_count = 0;          // kInfeasible: bounds violated at the least-violating point
  std::array<ViolatedBound, 2 * static_cast<std::size_t>(kMaxCables)> violated{};
  // (b), (c): which equilibrium, and the weight steps of the continuation that found it (0 if none).
  Branch branch = Branch::kUnchecked;
  int continuation_steps = 0;
  // (b), (c): the cables whose lowest point lies strictly between A and B (tan(beta_a) < 0 < tan(beta_b)):
  // they hang below the attachment and pull the platform down there (vertical_force_b_n < 0).
  int sagging_count = 0;
  std::array<int, kMaxCables> sagging_cables{};
};

}  // namespace cdpr::tension
