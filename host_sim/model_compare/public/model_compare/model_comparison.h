// Model comparison of papers/000 Section VI: for a target pose of the centre of mass, compute each cable's
// unstrained length with one cable model, command the plant (forward statics on exact elastic catenaries,
// host_sim/statics) with those lengths, and measure where the platform really settles.
//
// Models (papers/000 VI-A): massless (L0 = chord), elastic (32) (chord / (1 + tau / EA0), tau the massless
// tension), and the simplified hefty-cable series (31) at order 1, 2, 3 (the firmware library,
// cdpr::cable::Evaluate<double>), with tbx from the simplified static analysis (20) + polygon centroid.
//
// Criteria: dL (33) = max_i |L0_i - L0_i,catenary|, dX (34) = ||reached Pc - target Pc||, nu_max (35),
// eta_max (36). Assumptions (the paper leaves them open):
//  - orientation identity; the mass is the whole carried mass at the CAD centre of mass of cogiro.json;
//  - tension distribution: the centroid of the feasible polygon (papers/000 [20]) with the massless model for
//    "massless" and "elastic", with (20) for the series models; bounds on tbx from the robot's JSON;
//  - L0_catenary, the reference of dL: the exact elastic catenary (host_sim/catenary SolveInverse) at the
//    horizontal forces of the simplified static analysis, so that dL is each model's own length error;
//  - eta uses the largest tension along each cable (the massless tension for massless and elastic).
#pragma once

#include <string>

#include "robot/inverse_kinematics.h"
#include "robot/robot_model.h"
#include "robot/types.h"
#include "statics/forward_statics.h"

namespace cdpr::model_compare {

enum class CableModelKind { kMassless, kElastic, kSeriesOrder1, kSeriesOrder2, kSeriesOrder3 };

inline constexpr CableModelKind kAllModels[] = {CableModelKind::kMassless, CableModelKind::kElastic,
                                                CableModelKind::kSeriesOrder1, CableModelKind::kSeriesOrder2,
                                                CableModelKind::kSeriesOrder3};

// "massless", "elastic", "r1", "r2", "r3" (papers/000 Fig. 3 legend: Simplified_R1, Simplified_R2).
const char* Name(CableModelKind model);
bool ParseModel(const std::string& name, CableModelKind* out);

struct PoseComparison {
  robot::Vector3 target_com_m = robot::Vector3::Zero();
  robot::Vector3 reached_com_m = robot::Vector3::Zero();
  double dx_m = 0;     // (34)
  double dl_m = 0;     // (33)
  double nu_max = 0;   // (35)
  double eta_max = 0;  // (36)
  // Lower bound on nu_max of any distribution at this pose and mass (tension/nu_bound.h, chords); 0 if none.
  double nu_max_lower_bound = 0;
  robot::CableVector unstrained_length_m;           // commanded, per cable
  robot::CableVector catenary_unstrained_length_m;  // the reference of dL
  robot::CableVector horizontal_force_n;            // tbx the model was evaluated with
  robot::CableVector plant_tension_a_n;             // tension at the exit points at the reached pose
  robot::CableVector plant_tension_b_n;
  int statics_iterations = 0;
};

struct ComparisonInput {
  const robot::RobotModel* robot = nullptr;
  robot::MassProperties body;  // everything the cables carry
  // The plant's EA0 as a multiple of the model's (1: the same cable in model and plant). Another value stands
  // for an E of the real cable different from the one the models assume (cogiro.json gives 17-120 GPa).
  double plant_axial_stiffness_scale = 1.0;
};

// The body carrying `mass_kg` at the robot's CAD centre of mass (the assumption above).
robot::MassProperties BodyWithMass(const robot::RobotModel& robot, double mass_kg);

// false with `error` naming what failed (an infeasible distribution names the violated bounds).
// `warm` (optional): the plant equilibrium of a nearby pose, e.g. the previous trajectory sample; updated.
bool ComparePose(const ComparisonInput& input, const robot::Vector3& target_com_m, CableModelKind model,
                 statics::Equilibrium* warm, PoseComparison* out, std::string* error);

}  // namespace cdpr::model_compare
