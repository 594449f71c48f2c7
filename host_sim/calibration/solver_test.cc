#include "calibration/solver.h"

#include <gtest/gtest.h>

#include <cmath>

#include "calibration/pose_selection.h"
#include "calibration/synthetic_holds.h"
#include "coordinator/setpoint_planner.h"

namespace cdpr::calibration {
namespace {

using robot::Vector3;

robot::RobotModel Cogiro() {
  robot::RobotModel r;
  std::string error;
  EXPECT_EQ(robot::LoadRobotModel(robot::SharedDataPath("cogiro.json"), &r, &error), robot::Status::kOk) << error;
  return r;
}

// The error sizes: exit points ~10 mm per coordinate, encoder zeros ~5 mm, EA0 0.85-1.15, each cable
// different (fixed values, so the test does not depend on a random draw).
PlantTruth Truth(const robot::RobotModel& file) {
  PlantTruth t;
  t.robot = file;
  for (int i = 0; i < file.cable_count; ++i) {
    const double s = i % 2 == 0 ? 1.0 : -1.0;
    t.robot.exit_points_m.col(i) += Vector3(0.012 * s, -0.008 + 0.002 * i, 0.01 - 0.003 * i);
    t.encoder_zero_m[static_cast<std::size_t>(i)] = 0.005 * s - 0.001 * i;
    t.robot.axial_stiffness_factor(i) = 0.85 + 0.04 * i;
  }
  t.body = file.platform;
  t.body.mass_kg = 500;
  return t;
}

const SensorNoise kNoise{2.0, 2e-4, 3e-6};  // the plant's default gauge and slope noise; an encoder's quantum

std::vector<robot::Pose> Poses(const robot::RobotModel& r) {
  return ObservabilityPoses(r, Vector3(-2.5, -1.5, 1.0), Vector3(2.5, 1.5, 2.5), 5 * M_PI / 180);
}

std::vector<Hold> Holds(const robot::RobotModel& file, const PlantTruth& truth, const SensorNoise& noise,
                        std::uint64_t seed = 1) {
  std::vector<Hold> holds;
  std::string error;
  EXPECT_TRUE(SimulateHolds(file, truth, Poses(file), noise, seed, &holds, &error)) << error;
  return holds;
}

// The truth in the frame the fit reports in (gauge.h).
CalibrationParameters TruthInGauge(const robot::RobotModel& file, const PlantTruth& truth, GaugeTransform* t) {
  CalibrationParameters p;
  p.cable_count = file.cable_count;
  for (int i = 0; i < file.cable_count; ++i) {
    auto& c = p.cable[static_cast<std::size_t>(i)];
    c.exit_point_m = truth.robot.exit_point(i);
    c.encoder_zero_m = truth.encoder_zero_m[static_cast<std::size_t>(i)];
    c.axial_stiffness_factor = truth.robot.axial_stiffness_factor(i);
  }
  *t = CatenaryGaugeTransform(file, MakeGaugeFrame(file), p);
  for (int i = 0; i < file.cable_count; ++i) {
    auto& c = p.cable[static_cast<std::size_t>(i)];
    c.exit_point_m = t->Apply(c.exit_point_m);
  }
  return p;
}

// Every cable's exit point, encoder zero and EA0 factor in `r` within 1e-6 (m, m, relative) of the truth in
// the gauge frame: what exact data must return.
void ExpectTheTruthsCables(const CalibrationResult& r, const CalibrationParameters& expected, int cable_count) {
  for (int i = 0; i < cable_count; ++i) {
    const std::size_t c = static_cast<std::size_t>(i);
    const auto& got = r.parameters.cable[c];
    EXPECT_LT((got.exit_point_m - expected.cable[c].exit_point_m).norm(), 1e-6) << "cable " << i + 1;
    EXPECT_NEAR(got.encoder_zero_m, expected.cable[c].encoder_zero_m, 1e-6) << "cable " << i + 1;
    EXPECT_NEAR(got.axial_stiffness_factor, expected.cable[c].axial_stiffness_factor, 1e-6) << "cable " << i + 1;
  }
}

TEST(Calibration, ExactDataReturnsTheTruth) {
  const robot::RobotModel file = Cogiro();
  const PlantTruth truth = Truth(file);
  const std::vector<Hold> holds = Holds(file, truth, SensorNoise{0, 0, 0});
  const CalibrationResult r = Calibrate(file, SamplesOf(holds), kNoise);
  ASSERT_EQ(r.status, Status::kOk) << r.message;
  EXPECT_TRUE(r.outliers.empty());
  GaugeTransform t;
  const CalibrationParameters expected = TruthInGauge(file, truth, &t);
  ExpectTheTruthsCables(r, expected, file.cable_count);
  for (std::size_t k = 0; k < holds.size(); ++k) {
    EXPECT_LT((r.poses[k].position_m - t.Apply(holds[k].settled).position_m).norm(), 1e-6) << "pose " << k + 1;
  }
}

TEST(Calibration, NoisyDataLiesWithinThePredictedSigmas) {
  const robot::RobotModel file = Cogiro();
  const PlantTruth truth = Truth(file);
  const CalibrationResult r = Calibrate(file, SamplesOf(Holds(file, truth, kNoise)), kNoise);
  ASSERT_EQ(r.status, Status::kOk) << r.message;
  EXPECT_TRUE(r.outliers.empty());
  GaugeTransform t;
  const CalibrationParameters expected = TruthInGauge(file, truth, &t);
  double sum_sq = 0;
  int n = 0;
  auto check = [&](double error, double sigma, const std::string& what) {
    if (sigma == 0) {  // fixed by the gauge: the truth is there by construction
      EXPECT_NEAR(error, 0, 1e-9) << what;
      return;
    }
    EXPECT_LE(std::fabs(error), 3 * sigma) << what << ": error " << error << ", sigma " << sigma;
    sum_sq += (error / sigma) * (error / sigma);
    ++n;
  };
  const Identifiability& id = r.identifiability;
  for (int i = 0; i < file.cable_count; ++i) {
    const std::size_t c = static_cast<std::size_t>(i);
    const auto& got = r.parameters.cable[c];
    const auto& want = expected.cable[c];
    const std::string cable = "cable " + std::to_string(i + 1);
    // The sigmas are per world axis; the gauge basis (d, p, z) is rotated about z, so x and y errors are
    // checked against the sigma of each world axis.
    for (int a = 0; a < 3; ++a) check(got.exit_point_m(a) - want.exit_point_m(a), id.exit_point_sigma_m[c](a), cable);
    check(got.encoder_zero_m - want.encoder_zero_m, id.encoder_zero_sigma_m[c], cable + " zero");
    check(got.axial_stiffness_factor - want.axial_stiffness_factor, id.axial_stiffness_factor_sigma[c], cable + " EA0");
  }
  // The sigmas themselves: if they are right, the normalised errors' mean square is chi-square / n, which for
  // n ~ 37 lies in [0.38, 1.9] with probability 0.999; sigmas too large or too small by 1.6x fail.
  ASSERT_GT(n, 30);
  const double mean_square = sum_sq / n;
  EXPECT_GT(mean_square, 0.38);
  EXPECT_LT(mean_square, 1.9);
  EXPECT_FALSE(id.singular_values.empty());
  EXPECT_EQ(id.largest_correlations.size(), 5u);
}

TEST(Calibration, ADegeneratePoseSetIsRefusedWithTheReason) {
  const robot::RobotModel file = Cogiro();
  const PlantTruth truth = Truth(file);
  std::vector<PoseSamples> samples = SamplesOf(Holds(file, truth, SensorNoise{0, 0, 0}));
  // Every hold at the same pose: as many measurements as ever, but nothing separates the exit points from
  // the encoder zeros.
  std::vector<PoseSamples> same(samples.size(), samples[4]);
  const CalibrationResult r = Calibrate(file, same, kNoise);
  EXPECT_EQ(r.status, Status::kIllPosed);
  EXPECT_NE(r.message.find("the poses do not determine the combination cable"), std::string::npos) << r.message;
  // Two poses: fewer measurements (32) than unknowns (36 of the cables + 12 of the poses).
  const CalibrationResult few = Calibrate(file, {samples[0], samples[1]}, kNoise);
  EXPECT_EQ(few.status, Status::kIllPosed);
  EXPECT_NE(few.message.find("32 measurements for 48 unknowns (36 of the cables, 12 of 2 poses)"), std::string::npos)
      << few.message;
}

TEST(Calibration, AGrossOutlierIsDetectedAndNamed) {
  const robot::RobotModel file = Cogiro();
  const PlantTruth truth = Truth(file);
  std::vector<PoseSamples> samples = SamplesOf(Holds(file, truth, kNoise));
  samples[6].cable[2].tension_n += 100;  // 50 sigma: a gauge glitch
  const CalibrationResult r = Calibrate(file, samples, kNoise);
  ASSERT_EQ(r.status, Status::kOk) << r.message;
  ASSERT_EQ(r.outliers.size(), 1u);
  EXPECT_EQ(r.outliers[0].pose, 7);
  EXPECT_EQ(r.outliers[0].cable, 3);
  EXPECT_EQ(r.outliers[0].quantity, "tension");
  EXPECT_NE(r.outliers[0].Describe().find("pose 7, cable 3: tension residual"), std::string::npos);
  // Without it the fit is a clean one: every exit point within 3 of its predicted sigmas.
  GaugeTransform t;
  const CalibrationParameters expected = TruthInGauge(file, truth, &t);
  for (int i = 0; i < file.cable_count; ++i) {
    const std::size_t c = static_cast<std::size_t>(i);
    const Vector3 error = r.parameters.cable[c].exit_point_m - expected.cable[c].exit_point_m;
    for (int a = 0; a < 3; ++a) {
      EXPECT_LE(std::fabs(error(a)), 3 * r.identifiability.exit_point_sigma_m[c](a) + 1e-9) << "cable " << i + 1;
    }
  }
}

TEST(Calibration, BadInputIsRefusedNamingTheValue) {
  const robot::RobotModel file = Cogiro();
  std::vector<PoseSamples> samples = SamplesOf(Holds(file, Truth(file), SensorNoise{0, 0, 0}));
  samples[3].cable[5].tension_n = std::nan("");
  CalibrationResult r = Calibrate(file, samples, kNoise);
  EXPECT_EQ(r.status, Status::kBadInput);
  EXPECT_NE(r.message.find("pose 4, cable 6: tension nan N"), std::string::npos) << r.message;
  r = Calibrate(file, SamplesOf(Holds(file, Truth(file), SensorNoise{0, 0, 0})), SensorNoise{0, 2e-4, 0});
  EXPECT_EQ(r.status, Status::kBadInput);
  EXPECT_NE(r.message.find("tension 0.000000 N"), std::string::npos) << r.message;
  EXPECT_EQ(Calibrate(file, {}, kNoise).message, "no poses");
}

TEST(Calibration, TheStraightCableFitRunsOnTheSameData) {
  // Lengths alone, as the literature calibrates: on CoGiRo's 4 mm steel cables at 1-3 kN the sag shortens the
  // chord by only ~0.04 mm, so straight cables fit exact lengths to that level; what they cannot use is the
  // slopes and tensions the catenary fit uses.
  const robot::RobotModel file = Cogiro();
  const PlantTruth truth = Truth(file);
  CalibrationOptions straight;
  straight.model = CableModel::kStraight;
  straight.max_outliers = 0;
  const CalibrationResult r = Calibrate(file, SamplesOf(Holds(file, truth, SensorNoise{0, 0, 0})), kNoise, straight);
  ASSERT_EQ(r.status, Status::kOk) << r.message;
  EXPECT_GT(r.degrees_of_freedom, 0);
}

TEST(Calibration, SensorOffsetsAreSolvedWithTheRest) {
  // The envelope's gauge and slope offsets (docs/robustness.md: up to 30 N and 2 mrad), different per cable.
  const robot::RobotModel file = Cogiro();
  PlantTruth truth = Truth(file);
  for (int i = 0; i < file.cable_count; ++i) {
    truth.sensor_bias[static_cast<std::size_t>(i)].tension_offset_n = 30.0 - 7.5 * i;
    truth.sensor_bias[static_cast<std::size_t>(i)].slope_offset_rad = (i % 2 == 0 ? 2e-3 : -1.5e-3) + 1e-4 * i;
  }
  const std::vector<PoseSamples> samples = SamplesOf(Holds(file, truth, SensorNoise{0, 0, 0}));
  CalibrationOptions options;
  options.solve_sensor_offsets = true;
  const CalibrationResult r = Calibrate(file, samples, kNoise, options);
  ASSERT_EQ(r.status, Status::kOk) << r.message;
  GaugeTransform t;
  const CalibrationParameters expected = TruthInGauge(file, truth, &t);
  ExpectTheTruthsCables(r, expected, file.cable_count);
  for (int i = 0; i < file.cable_count; ++i) {
    const std::size_t c = static_cast<std::size_t>(i);
    const auto& got = r.parameters.cable[c];
    // Converged when a step moves the residuals by < 1e-9 sigma (2 N, 0.2 mrad): the offsets settle to ~1e-9 N
    // and ~1e-13 rad (measured 2e-9 N, 1.4e-14 rad); the bounds leave three orders for the platform's libm.
    EXPECT_NEAR(got.tension_offset_n, truth.sensor_bias[c].tension_offset_n, 1e-6) << "cable " << i + 1;
    EXPECT_NEAR(got.slope_offset_rad, truth.sensor_bias[c].slope_offset_rad, 1e-10) << "cable " << i + 1;
    EXPECT_GT(r.identifiability.tension_offset_sigma_n[c], 0);
  }
  // Not solved for, the same offsets are what they are: misfits of tens of sigmas, and a biased fit.
  const CalibrationResult blind = Calibrate(file, samples, kNoise);
  ASSERT_FALSE(blind.outliers.empty());
  EXPECT_GT(std::fabs(blind.outliers[0].normalized_residual), 5);
}

// The envelope's gauge gains (+-1 %) and offsets, different per cable, and a carried mass 4 % above the
// one the fit is given: what the platform's statics are for.
PlantTruth TruthWithGains(const robot::RobotModel& file) {
  PlantTruth truth = Truth(file);
  for (int i = 0; i < file.cable_count; ++i) {
    SensorBias& b = truth.sensor_bias[static_cast<std::size_t>(i)];
    b.tension_gain_error = (i % 2 == 0 ? 0.01 : -0.01) * (1 - 0.1 * i);
    b.tension_offset_n = 30.0 - 7.5 * i;
    b.slope_offset_rad = (i % 2 == 0 ? 2e-3 : -1.5e-3) + 1e-4 * i;
  }
  truth.body.mass_kg = 520;
  return truth;
}

CalibrationOptions GainOptions(const robot::RobotModel& file) {
  CalibrationOptions options;
  options.solve_sensor_offsets = true;
  options.solve_gauge_gains = true;
  options.carried_body = file.platform;
  options.carried_body.mass_kg = 500;
  return options;
}

TEST(Calibration, GaugeGainsAreSolvedWithThePlatformsStatics) {
  const robot::RobotModel file = Cogiro();
  const PlantTruth truth = TruthWithGains(file);
  const std::vector<PoseSamples> samples = SamplesOf(Holds(file, truth, SensorNoise{0, 0, 0}));
  const CalibrationResult r = Calibrate(file, samples, kNoise, GainOptions(file));
  ASSERT_EQ(r.status, Status::kOk) << r.message;
  EXPECT_TRUE(r.outliers.empty());
  GaugeTransform t;
  const CalibrationParameters expected = TruthInGauge(file, truth, &t);
  ExpectTheTruthsCables(r, expected, file.cable_count);
  for (int i = 0; i < file.cable_count; ++i) {
    const std::size_t c = static_cast<std::size_t>(i);
    const auto& got = r.parameters.cable[c];
    EXPECT_NEAR(got.tension_gain_error, truth.sensor_bias[c].tension_gain_error, 1e-6) << "cable " << i + 1;
    EXPECT_NEAR(got.tension_offset_n, truth.sensor_bias[c].tension_offset_n, 1e-6) << "cable " << i + 1;
    EXPECT_GT(r.identifiability.tension_gain_sigma[c], 0);
  }
  EXPECT_NEAR(r.carried_mass_factor, 520.0 / 500.0, 1e-6);
  EXPECT_GT(r.identifiability.carried_mass_factor_sigma, 0);
  // Without the gains and the statics the same data puts each gain into its cable's EA0 (the fit's EA0 is
  // EA0 x (1 + gain)): a bias of about the gain, here up to 1 %.
  CalibrationOptions blind = GainOptions(file);
  blind.solve_gauge_gains = false;
  const CalibrationResult b = Calibrate(file, samples, kNoise, blind);
  ASSERT_EQ(b.status, Status::kOk) << b.message;
  double worst = 0;
  for (int i = 0; i < file.cable_count; ++i) {
    const std::size_t c = static_cast<std::size_t>(i);
    worst = std::max(
        worst, std::fabs(b.parameters.cable[c].axial_stiffness_factor / expected.cable[c].axial_stiffness_factor - 1));
  }
  EXPECT_GT(worst, 0.005);
}

TEST(Calibration, NoisyGainsLieWithinThePredictedSigmas) {
  const robot::RobotModel file = Cogiro();
  const PlantTruth truth = TruthWithGains(file);
  const CalibrationResult r = Calibrate(file, SamplesOf(Holds(file, truth, kNoise, 3)), kNoise, GainOptions(file));
  ASSERT_EQ(r.status, Status::kOk) << r.message;
  GaugeTransform t;
  const CalibrationParameters expected = TruthInGauge(file, truth, &t);
  const Identifiability& id = r.identifiability;
  for (int i = 0; i < file.cable_count; ++i) {
    const std::size_t c = static_cast<std::size_t>(i);
    const auto& got = r.parameters.cable[c];
    const std::string cable = "cable " + std::to_string(i + 1);
    EXPECT_LE(std::fabs(got.tension_gain_error - truth.sensor_bias[c].tension_gain_error), 3 * id.tension_gain_sigma[c])
        << cable;
    EXPECT_LE(std::fabs(got.axial_stiffness_factor - expected.cable[c].axial_stiffness_factor),
              3 * id.axial_stiffness_factor_sigma[c])
        << cable;
    EXPECT_LE(std::fabs(got.encoder_zero_m - expected.cable[c].encoder_zero_m), 3 * id.encoder_zero_sigma_m[c])
        << cable;
  }
  EXPECT_LE(std::fabs(r.carried_mass_factor - 520.0 / 500.0), 3 * id.carried_mass_factor_sigma);
}

TEST(Calibration, GainsWithoutACarriedMassAreRefusedNamingIt) {
  const robot::RobotModel file = Cogiro();
  const std::vector<PoseSamples> samples = SamplesOf(Holds(file, Truth(file), SensorNoise{0, 0, 0}));
  CalibrationOptions options = GainOptions(file);
  options.carried_body.mass_kg = 0;
  CalibrationResult r = Calibrate(file, samples, kNoise, options);
  EXPECT_EQ(r.status, Status::kBadInput);
  EXPECT_NE(r.message.find("carried mass 0.000000 kg"), std::string::npos) << r.message;
  options = GainOptions(file);
  options.statics_moment_sigma_n_m = 0;
  r = Calibrate(file, samples, kNoise, options);
  EXPECT_EQ(r.status, Status::kBadInput);
  EXPECT_NE(r.message.find("statics sigmas 0.100000 N, 0.000000 N m"), std::string::npos) << r.message;
}

TEST(Calibration, TheHoldsInformationPredictsTheFitsSigmas) {
  // Two routes to one covariance: the sum over holds of each hold's information with its pose eliminated
  // (CableInformation), against the SVD of the whole fit's Jacobian (Calibrate). On a plant equal to the file
  // both Jacobians are taken at the same parameters; only the poses differ (commanded against settled, < 0.1 mm
  // on 10 m cables: ~1e-5 relative, measured up to 1.2e-5), so they agree to 1e-4.
  const robot::RobotModel file = Cogiro();
  PlantTruth truth;
  truth.robot = file;
  truth.body = file.platform;
  truth.body.mass_kg = 500;
  const std::vector<Hold> holds = Holds(file, truth, SensorNoise{0, 0, 0});
  const CalibrationResult r = Calibrate(file, SamplesOf(holds), kNoise);
  ASSERT_EQ(r.status, Status::kOk) << r.message;
  Eigen::MatrixXd total;
  std::vector<std::string> names;
  for (const Hold& h : holds) {
    Eigen::MatrixXd info;
    std::string error;
    ASSERT_TRUE(CableInformation(file, h.samples, kNoise, {}, &info, &names, &error)) << error;
    total = total.size() == 0 ? info : Eigen::MatrixXd(total + info);
  }
  const Eigen::MatrixXd covariance = total.inverse();
  int zeros = 0;
  for (std::size_t c = 0; c < names.size(); ++c) {
    const std::size_t at = names[c].find(" encoder zero");
    if (at == std::string::npos) continue;
    const int cable = std::stoi(names[c].substr(6, at - 6)) - 1;
    const double predicted = std::sqrt(covariance(static_cast<Eigen::Index>(c), static_cast<Eigen::Index>(c)));
    const double fit = r.identifiability.encoder_zero_sigma_m[static_cast<std::size_t>(cable)];
    EXPECT_NEAR(predicted / fit, 1.0, 1e-4) << names[c];
    ++zeros;
  }
  EXPECT_EQ(zeros, file.cable_count);
}

TEST(Calibration, ChosenPosesSeeTheZerosBetterThanTheGrid) {
  const robot::RobotModel file = Cogiro();
  robot::MassProperties body = file.platform;
  body.mass_kg = 500;
  // A box beyond the workspace: the candidates outside the tension bounds are dropped.
  const CandidateGrid grid{Vector3(-6, -4.5, 0.5), Vector3(6, 4.5, 4.5), Eigen::Vector3i(5, 4, 3), 5 * M_PI / 180};
  const std::vector<robot::Pose> candidates = FeasibleCandidates(file, body, grid);
  EXPECT_GT(candidates.size(), 18u);
  EXPECT_LT(candidates.size(), 5u * 4u * 3u * 7u);
  const coordinator::SetpointPlanner planner(file, body, coordinator::LengthModel::kOrder3);
  for (const robot::Pose& p : candidates) {
    coordinator::PosePlan plan;
    EXPECT_TRUE(planner.Plan(p.position_m + p.rotation * body.center_of_mass_m, p.rotation, &plan, nullptr));
  }
  PoseSelection chosen;
  std::string error;
  ASSERT_TRUE(SelectPoses(file, body, candidates, 18, kNoise, {}, &chosen, &error)) << error;
  ASSERT_EQ(chosen.poses.size(), 18u);
  PlantTruth truth;
  truth.robot = file;
  truth.body = body;
  auto worst_zero_sigma = [&](const std::vector<robot::Pose>& poses) {
    std::vector<Hold> holds;
    std::string why;
    EXPECT_TRUE(SimulateHolds(file, truth, poses, SensorNoise{0, 0, 0}, 1, &holds, &why)) << why;
    const CalibrationResult r = Calibrate(file, SamplesOf(holds), kNoise);
    EXPECT_EQ(r.status, Status::kOk) << r.message;
    double worst = 0;
    for (int i = 0; i < file.cable_count; ++i)
      worst = std::max(worst, r.identifiability.encoder_zero_sigma_m[static_cast<std::size_t>(i)]);
    return worst;
  };
  // 18 poses either way; the design's worst zero sigma is below 0.3 of the grid's (measured 0.81 mm against
  // 3.85 mm: 0.21).
  EXPECT_LT(worst_zero_sigma(chosen.poses), 0.3 * worst_zero_sigma(Poses(file)));
}

TEST(Calibration, TheStaticErrorDesignLeavesLessStaticErrorWhereTheRobotWorks) {
  // The simulator run's situation: candidates within bounds narrowed by 500 N, the envelope's gains solved.
  const robot::RobotModel file = Cogiro();
  robot::MassProperties body = file.platform;
  body.mass_kg = 500;
  const CandidateGrid grid{Vector3(-6, -4.5, 0.5), Vector3(6, 4.5, 4.5), Eigen::Vector3i(5, 4, 3), 5 * M_PI / 180, 500};
  const std::vector<robot::Pose> candidates = FeasibleCandidates(file, body, grid);
  const Vector3 lo(-3.5, -2.5, 0.8), hi(3.5, 2.5, 3.0);
  StaticErrorDesign design;
  design.working_poses = ObservabilityPoses(file, lo, hi, 0.0);
  const SensorNoise noise{0.34, 3.4e-5, 3e-6};  // 10 N and 1 mrad averaged over 875 samples, as the run's
  const CalibrationOptions options = GainOptions(file);
  PoseSelection plain, for_static;
  std::string error;
  ASSERT_TRUE(SelectPoses(file, body, candidates, 30, noise, options, &plain, &error)) << error;
  ASSERT_TRUE(SelectPoses(file, body, candidates, 30, noise, options, &for_static, &error, design)) << error;
  // Each set calibrated on the same kind of draws (the gains' truth, noise seeds 1-6); the static error at 20
  // held-out poses of the box (not the design's grid), by the forward statics on the truth.
  PlantTruth truth = TruthWithGains(file);
  truth.body = body;
  GaugeTransform t;
  TruthInGauge(file, truth, &t);
  const PlantTruth framed = TruthInFrame(truth, t);
  const std::vector<robot::Pose> held_out = HeldOutPoses(file, lo, hi, 3 * M_PI / 180, 20, 1001);
  auto mean_square_mm2 = [&](const std::vector<robot::Pose>& poses) {
    double sum = 0;
    int n = 0;
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      std::vector<Hold> holds;
      std::string why;
      EXPECT_TRUE(SimulateHolds(file, truth, poses, noise, seed, &holds, &why)) << why;
      const CalibrationResult r = Calibrate(file, SamplesOf(holds), noise, options);
      EXPECT_EQ(r.status, Status::kOk) << r.message;
      std::vector<double> e;
      EXPECT_TRUE(StaticPositionErrors(CoordinatorModelOf(file, r.parameters), framed, held_out, &e, &why)) << why;
      for (double v : e) {
        sum += v * v * 1e6;
        ++n;
      }
    }
    return sum / n;
  };
  // Measured: 0.40 mm^2 against 1.44 mm^2 (0.28 of it), deterministic for these seeds; the bound 0.7 leaves room
  // for rounding elsewhere to tip a greedy choice or two.
  const double plain_mm2 = mean_square_mm2(plain.poses), for_static_mm2 = mean_square_mm2(for_static.poses);
  EXPECT_LT(for_static_mm2, 0.7 * plain_mm2)
      << "mean square static error " << for_static_mm2 << " mm^2 against " << plain_mm2 << " mm^2";
}

}  // namespace
}  // namespace cdpr::calibration
