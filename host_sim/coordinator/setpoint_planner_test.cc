// The coordinator's dL0/dtbx (the null-space length correction's gain) against a finite difference of (31)
// in long double, over CoGiRo-sized spans and tensions.
#include "coordinator/setpoint_planner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "cable/catenary.h"

namespace cdpr::coordinator {
namespace {

// host_sim/data/cogiro.json: w = 0.62784 N/m, E = 35 GPa, A0 = 8.2051e-6 m^2.
robot::RobotModel CogiroCable() {
  robot::RobotModel m;
  m.cable.weight_per_length_n_per_m = 0.62784;
  m.cable.axial_stiffness_n = 35e9 * 8.2051e-6;
  return m;
}

struct Derivative {
  long double value;
  long double rounding;  // what the reference's own rounding can move it by
};

// Five-point stencil (truncation O(step^4)) in long double, step = tbx / 1000.
Derivative FivePointDerivative(const robot::RobotModel& m, const CableSetpointPlan& c, cable::SeriesOrder order) {
  const cable::CableProperties<long double> props{m.cable.weight_per_length_n_per_m, m.cable.axial_stiffness_n};
  const cable::PlaneEndpoint<long double> end{c.span_m, c.height_m};
  const long double step = c.horizontal_force_n * 1e-3L;
  long double l[4] = {};
  const int offsets[4] = {-2, -1, 1, 2};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(cable::UnstrainedLength(c.horizontal_force_n + offsets[i] * step, end, props, order, &l[i]),
              cable::Status::kOk);
  }
  const long double value = (8 * (l[2] - l[1]) - (l[3] - l[0])) / (12 * step);
  const long double rounding = 18 * std::numeric_limits<long double>::epsilon() * l[3] / (12 * step);
  return {value, rounding};
}

TEST(UnstrainedLengthPerForce, IsTheDerivativeOfTheModelsLength) {
  const robot::RobotModel m = CogiroCable();
  struct Model {
    LengthModel model;
    cable::SeriesOrder order;
  };
  const Model models[] = {{LengthModel::kOrder1, cable::SeriesOrder::kMassOnly},
                          {LengthModel::kOrder2, cable::SeriesOrder::kMassAndElastic},
                          {LengthModel::kOrder3, cable::SeriesOrder::kThirdOrder}};
  int checked = 0;
  for (const Model& model : models) {
    for (const double span : {2.0, 8.0, 14.0}) {
      for (const double height : {-5.0, 0.5, 5.0}) {
        for (const double tbx : {60.0, 400.0, 3000.0}) {
          CableSetpointPlan c;
          c.span_m = span;
          c.height_m = height;
          c.horizontal_force_n = tbx;
          double slope = 0;
          ASSERT_TRUE(UnstrainedLengthPerForce(m, c, model.model, &slope)) << span << " " << height << " " << tbx;
          const Derivative reference = FivePointDerivative(m, c, model.order);
          EXPECT_LT(slope, 0.0) << "a tighter cable is shorter";
          EXPECT_NEAR(slope, static_cast<double>(reference.value),
                      1e-9 * std::fabs(static_cast<double>(reference.value)) + static_cast<double>(reference.rounding))
              << "span " << span << ", height " << height << ", tbx " << tbx;
          ++checked;
        }
      }
    }
  }
  EXPECT_EQ(checked, 81);
}

TEST(UnstrainedLengthPerForce, IsRefusedWhereTheModelCannotBeEvaluated) {
  const robot::RobotModel m = CogiroCable();
  CableSetpointPlan c;
  c.span_m = 10.0;
  c.height_m = 3.0;
  c.horizontal_force_n = -1.0;
  double slope = 123.0;
  EXPECT_FALSE(UnstrainedLengthPerForce(m, c, LengthModel::kOrder3, &slope));
  EXPECT_EQ(slope, 123.0);
}

// A calibrated robot's per-cable EA0 (RobotModel::axial_stiffness_factor) reaches the cable it belongs to: the
// tension distribution (20) does not involve EA0, so cable 1 plans exactly as on a robot whose every cable
// has 0.9 EA0, and cable 2 as on the file's.
TEST(SetpointPlanner, EachCablePlansWithItsOwnAxialStiffness) {
  robot::RobotModel file;
  std::string error;
  ASSERT_EQ(robot::LoadRobotModel(robot::SharedDataPath("cogiro.json"), &file, &error), robot::Status::kOk) << error;
  robot::MassProperties body = file.platform;
  body.mass_kg = 500;
  robot::RobotModel one = file, all = file;
  one.axial_stiffness_factor(0) = 0.9;
  all.cable.axial_stiffness_n *= 0.9;
  PosePlan p_file, p_one, p_all;
  const robot::Vector3 com(0.5, -0.3, 1.5);
  for (auto [robot, plan] :
       {std::pair<const robot::RobotModel*, PosePlan*>{&file, &p_file}, {&one, &p_one}, {&all, &p_all}}) {
    ASSERT_TRUE(SetpointPlanner(*robot, body, LengthModel::kOrder3).Plan(com, robot::Matrix3::Identity(), plan, &error))
        << error;
  }
  EXPECT_EQ(p_one.cable[0].unstrained_length_m, p_all.cable[0].unstrained_length_m);
  EXPECT_EQ(p_one.cable[1].unstrained_length_m, p_file.cable[1].unstrained_length_m);
  EXPECT_NE(p_one.cable[0].unstrained_length_m, p_file.cable[0].unstrained_length_m);
}

}  // namespace
}  // namespace cdpr::coordinator
