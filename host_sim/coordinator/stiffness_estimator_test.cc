#include "coordinator/stiffness_estimator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "coordinator/setpoint_planner.h"
#include "statics/forward_statics.h"

namespace cdpr::coordinator {
namespace {

// CoGiRo at rest at Pc (0, 0, 1) m with 500 kg: the plant (forward statics, the true EA0) on the lengths the
// coordinator planned with a model whose EA0 is `model_factor` times the truth (the feedback-ea0-* scenarios).
struct AtRest {
  robot::RobotModel model;  // what the coordinator believes
  robot::Pose planned;
  statics::Equilibrium truth;
  robot::CableVector l0;
};

AtRest Make(double model_factor, double mass_kg = 500) {
  AtRest a;
  robot::RobotModel plant;
  std::string error;
  EXPECT_EQ(robot::LoadRobotModel(robot::SharedDataPath("cogiro.json"), &plant, &error), robot::Status::kOk) << error;
  a.model = plant;
  a.model.cable.axial_stiffness_n *= model_factor;
  robot::MassProperties body = plant.platform;
  body.mass_kg = mass_kg;
  const SetpointPlanner planner(a.model, body, LengthModel::kOrder3);
  PosePlan plan;
  EXPECT_TRUE(planner.Plan(robot::Vector3(0, 0, 1), robot::Matrix3::Identity(), &plan, &error)) << error;
  a.planned = plan.pose;
  a.l0.resize(plant.cable_count);
  for (int i = 0; i < plant.cable_count; ++i) a.l0(i) = plan.cable[static_cast<std::size_t>(i)].unstrained_length_m;
  EXPECT_EQ(statics::SolveForwardStatics(plant, a.l0, body, plan.pose, nullptr, &a.truth, &error), statics::Status::kOk)
      << error;
  return a;
}

// The feedback frames' view of the plant: white noise of the sensors (2 N, 0.2 mrad), then (frame_steps) the
// frame's steps (0.1 N, 0.0002 rad; protocol WinchFeedback) and the encoder's (L0 to 1e-5 m).
void Feed(const AtRest& a, int samples, double tension_noise_n, double slope_noise_rad, StiffnessEstimator* estimator,
          std::uint32_t seed = 7, double tension_offset_n = 0, bool frame_steps = true) {
  std::mt19937_64 random(seed);
  std::normal_distribution<double> normal;
  const int m = a.model.cable_count;
  for (int k = 0; k < samples; ++k) {
    double tension[8], slope[8], length[8];
    for (int i = 0; i < m; ++i) {
      const catenary::CatenarySolution<double>& c = a.truth.cable[static_cast<std::size_t>(i)];
      const double t = c.tension_a_n + tension_offset_n + tension_noise_n * normal(random);
      const double s = std::atan2(c.vertical_force_a_n, c.horizontal_force_n) + slope_noise_rad * normal(random);
      tension[i] = frame_steps ? std::round(t / 0.1) * 0.1 : t;
      slope[i] = frame_steps ? std::round(s / 2e-4) * 2e-4 : s;
      length[i] = frame_steps ? std::round(a.l0(i) / 1e-5) * 1e-5 : a.l0(i);
    }
    std::string error;
    ASSERT_TRUE(estimator->AddSample(tension, slope, length, &error)) << error;
  }
}

TEST(StiffnessEstimator, RecoversAWrongEa0AndThePoseFromNoiselessMeasurements) {
  const AtRest a = Make(0.9);
  StiffnessEstimator estimator;
  std::string error;
  StiffnessEstimatorConfig config;
  config.min_samples = 1;
  config.max_stiffness_sigma = 0.01;  // one sample: about 0.7 % (docs/feedback_design.md)
  ASSERT_TRUE(estimator.Init(a.model, config, &error)) << error;
  Feed(a, 1, 0, 0, &estimator, 7, 0, false);
  StiffnessEstimate e;
  estimator.Solve(a.planned, &e, &error);
  ASSERT_EQ(e.status, StiffnessEstimateStatus::kOk) << error;
  // The model's EA0 is 0.9 of the truth, so the factor is 1 / 0.9; exact measurements leave only the
  // solver's tolerance.
  EXPECT_NEAR(e.stiffness_factor, 1 / 0.9, 1e-7);
  EXPECT_NEAR((e.pose.position_m - a.truth.pose.position_m).norm(), 0, 1e-7);
  EXPECT_LT(e.residual_rms, 1e-3);
  // The planned pose is about 13 mm away from the truth: the fit moved.
  EXPECT_GT((a.planned.position_m - a.truth.pose.position_m).norm(), 5e-3);
}

// The bound: the scenarios' noise, 250 samples (1 s of 250 Hz feedback). The predicted 1-sigma of the factor
// is asserted below 0.1 %, and the estimate within 3 predicted sigmas of the truth, for the +-10 % errors
// and two seeds each.
TEST(StiffnessEstimator, EstimateWithTheScenariosNoiseIsWithinThreePredictedSigmas) {
  for (const double model_factor : {0.9, 1.1}) {
    for (const std::uint32_t seed : {1u, 2u}) {
      const AtRest a = Make(model_factor);
      StiffnessEstimator estimator;
      std::string error;
      ASSERT_TRUE(estimator.Init(a.model, StiffnessEstimatorConfig{}, &error)) << error;
      Feed(a, 250, 2.0, 2e-4, &estimator, seed);
      StiffnessEstimate e;
      estimator.Solve(a.planned, &e, &error);
      ASSERT_EQ(e.status, StiffnessEstimateStatus::kOk) << error;
      EXPECT_LT(e.stiffness_factor_sigma, 1e-3);
      EXPECT_NEAR(e.stiffness_factor, 1 / model_factor, 3 * e.stiffness_factor_sigma)
          << "factor " << model_factor << " seed " << seed;
      EXPECT_LT(e.residual_rms, 2.0);
      EXPECT_NEAR((e.pose.position_m - a.truth.pose.position_m).norm(), 0, 3 * e.position_sigma_m + 1e-5);
    }
  }
}

TEST(StiffnessEstimator, FewerSamplesThanMinSamplesAreNotSolved) {
  const AtRest a = Make(1.0);
  StiffnessEstimator estimator;
  std::string error;
  StiffnessEstimatorConfig config;
  config.min_samples = 10;
  ASSERT_TRUE(estimator.Init(a.model, config, &error));
  Feed(a, 9, 2.0, 2e-4, &estimator);
  StiffnessEstimate e;
  estimator.Solve(a.planned, &e, &error);
  EXPECT_EQ(e.status, StiffnessEstimateStatus::kTooFewSamples);
  Feed(a, 1, 2.0, 2e-4, &estimator);
  estimator.Solve(a.planned, &e, &error);
  EXPECT_EQ(e.status, StiffnessEstimateStatus::kOk) << error;
}

TEST(StiffnessEstimator, ATensionOffsetIsInconsistentNotAStiffness) {
  // 30 N on every gauge: no pose and EA0 factor explain it within the noise.
  const AtRest a = Make(1.0);
  StiffnessEstimator estimator;
  std::string error;
  ASSERT_TRUE(estimator.Init(a.model, StiffnessEstimatorConfig{}, &error));
  Feed(a, 250, 2.0, 2e-4, &estimator, 3, 30.0);
  StiffnessEstimate e;
  estimator.Solve(a.planned, &e, &error);
  EXPECT_EQ(e.status, StiffnessEstimateStatus::kInconsistent) << error << " rms " << e.residual_rms;
  EXPECT_NE(error.find("max_residual_rms"), std::string::npos) << error;
}

TEST(StiffnessEstimator, TooFewSamplesForTheSigmaBoundAreNotObservable) {
  const AtRest a = Make(0.9);
  StiffnessEstimator estimator;
  StiffnessEstimatorConfig config;
  config.min_samples = 1;
  config.max_stiffness_sigma = 1e-4;
  std::string error;
  ASSERT_TRUE(estimator.Init(a.model, config, &error));
  Feed(a, 5, 2.0, 2e-4, &estimator);
  StiffnessEstimate e;
  estimator.Solve(a.planned, &e, &error);
  EXPECT_EQ(e.status, StiffnessEstimateStatus::kNotObservable) << error;
  EXPECT_NE(error.find("max_stiffness_sigma"), std::string::npos) << error;
}

TEST(StiffnessEstimator, BadParametersAreRefusedByName) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    const char* name;
    void (*set)(StiffnessEstimatorConfig*, double);
    double value;
  };
  const Case cases[] = {
      {"tension_noise_n", [](StiffnessEstimatorConfig* c, double v) { c->tension_noise_n = v; }, nan},
      {"tension_noise_n", [](StiffnessEstimatorConfig* c, double v) { c->tension_noise_n = v; }, 0},
      {"slope_noise_rad", [](StiffnessEstimatorConfig* c, double v) { c->slope_noise_rad = v; }, -1e-4},
      {"min_samples", [](StiffnessEstimatorConfig* c, double v) { c->min_samples = static_cast<int>(v); }, 0},
      {"max_stiffness_sigma", [](StiffnessEstimatorConfig* c, double v) { c->max_stiffness_sigma = v; }, 1},
      {"max_residual_rms", [](StiffnessEstimatorConfig* c, double v) { c->max_residual_rms = v; }, nan},
      {"stiffness_factor_min", [](StiffnessEstimatorConfig* c, double v) { c->stiffness_factor_min = v; }, 1},
      {"stiffness_factor_max", [](StiffnessEstimatorConfig* c, double v) { c->stiffness_factor_max = v; }, 1},
      {"stiffness_factor_max", [](StiffnessEstimatorConfig* c, double v) { c->stiffness_factor_max = v; },
       std::numeric_limits<double>::infinity()},
      {"max_iterations", [](StiffnessEstimatorConfig* c, double v) { c->max_iterations = static_cast<int>(v); }, 0},
  };
  const AtRest a = Make(1.0);
  for (const Case& c : cases) {
    StiffnessEstimatorConfig config;
    c.set(&config, c.value);
    StiffnessEstimator estimator;
    std::string error;
    EXPECT_FALSE(estimator.Init(a.model, config, &error)) << c.name;
    EXPECT_NE(error.find(c.name), std::string::npos) << error;
  }
  // The edges that are allowed.
  StiffnessEstimatorConfig edge;
  edge.min_samples = 1;
  edge.max_iterations = 1000;
  edge.stiffness_factor_min = 0.999;
  edge.stiffness_factor_max = 1.001;
  EXPECT_EQ(CheckStiffnessEstimatorConfig(edge), "");
}

TEST(StiffnessEstimator, NonFiniteSamplesAndInextensibleModelsAreRefused) {
  const AtRest a = Make(1.0);
  StiffnessEstimator estimator;
  std::string error;
  ASSERT_TRUE(estimator.Init(a.model, StiffnessEstimatorConfig{}, &error));
  double tension[8], slope[8], length[8];
  for (int i = 0; i < 8; ++i) {
    tension[i] = 1500;
    slope[i] = -0.4;
    length[i] = 10;
  }
  slope[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(estimator.AddSample(tension, slope, length, &error));
  EXPECT_NE(error.find("cable 4's slope_rad"), std::string::npos) << error;
  slope[3] = -0.4;
  length[7] = 0;
  EXPECT_FALSE(estimator.AddSample(tension, slope, length, &error));
  EXPECT_NE(error.find("cable 8's unstrained_length_m"), std::string::npos) << error;
  EXPECT_EQ(estimator.samples(), 0);

  robot::RobotModel inextensible = a.model;
  inextensible.cable.axial_stiffness_n = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(estimator.Init(inextensible, StiffnessEstimatorConfig{}, &error));
  EXPECT_NE(error.find("axial_stiffness_n"), std::string::npos) << error;
}

}  // namespace
}  // namespace cdpr::coordinator
