// The plant against the coordinator's plan: with the order-3 lengths of a pose the exact-catenary platform
// settles within millimetres of that pose (papers/000 Fig. 3 reports dX of that order for R2), in equilibrium.
#include "sim/plant.h"

#include <gtest/gtest.h>

#include <cmath>

#include "coordinator/setpoint_planner.h"
#include "robot/wrench.h"

namespace cdpr::sim {
namespace {

robot::RobotModel LoadCogiro() {
  robot::RobotModel m;
  std::string error;
  EXPECT_EQ(robot::LoadRobotModel(robot::SharedDataPath("cogiro.json"), &m, &error), robot::Status::kOk) << error;
  return m;
}

robot::MassProperties Body(const robot::RobotModel& m, double mass_kg) {
  robot::MassProperties b = m.platform;
  b.mass_kg = mass_kg;
  return b;
}

// The order-3 plan of `com` with 500 kg and its unstrained lengths.
void PlanAt(const robot::Vector3& com, coordinator::PosePlan* plan, double lengths[kMaxWinches]) {
  const robot::RobotModel m = LoadCogiro();
  coordinator::SetpointPlanner planner(m, Body(m, 500), coordinator::LengthModel::kOrder3);
  std::string error;
  ASSERT_TRUE(planner.Plan(com, robot::Matrix3::Identity(), plan, &error)) << error;
  for (int i = 0; i < m.cable_count; ++i) lengths[i] = plan->cable[static_cast<std::size_t>(i)].unstrained_length_m;
}

// CoGiRo with 500 kg, noiseless and unquantized sensors.
PlantConfig QuietConfig() {
  PlantConfig config;
  config.robot = LoadCogiro();
  config.body = Body(config.robot, 500);
  config.sensors.tension = SensorSpec{0, 0, 0, 1'000'000};
  config.sensors.slope = SensorSpec{0, 0, 0, 1'000'000};
  return config;
}

// The plant at rest at the order-3 plan of `com` with 500 kg, noiseless and unquantized sensors.
void InitAtPlan(const robot::Vector3& com, Plant* plant, double lengths[kMaxWinches]) {
  coordinator::PosePlan plan;
  PlanAt(com, &plan, lengths);
  std::string error;
  ASSERT_TRUE(plant->Init(QuietConfig(), plan.pose, lengths, &error)) << error;
}

TEST(Plant, SettlesNearThePlannedPoseAndBalancesGravity) {
  const robot::RobotModel m = LoadCogiro();
  const robot::MassProperties body = Body(m, 500);
  coordinator::SetpointPlanner planner(m, body, coordinator::LengthModel::kOrder3);
  coordinator::PosePlan plan;
  std::string error;
  ASSERT_TRUE(planner.Plan({0.5, -0.5, 1.0}, robot::Matrix3::Identity(), &plan, &error)) << error;
  double lengths[kMaxWinches];
  for (int i = 0; i < m.cable_count; ++i) lengths[i] = plan.cable[static_cast<std::size_t>(i)].unstrained_length_m;
  PlantConfig config;
  config.robot = m;
  config.body = body;
  Plant plant;
  ASSERT_TRUE(plant.Init(config, plan.pose, lengths, &error)) << error;
  const double dx = (plant.center_of_mass_m() - robot::Vector3(0.5, -0.5, 1.0)).norm();
  EXPECT_LT(dx, 0.01) << "order-3 lengths should place Pc within 1 cm";
  // Independent equilibrium check with the robot module's residual and the plant's cable forces.
  robot::CableGeometries g;
  ASSERT_EQ(robot::InverseKinematics(m, plant.pose(), &g), robot::Status::kOk);
  robot::CableVector h(m.cable_count), v(m.cable_count);
  for (int i = 0; i < m.cable_count; ++i) {
    h(i) = plant.cable(i).solution.horizontal_force_n;
    v(i) = plant.cable(i).solution.vertical_force_b_n;
    EXPECT_NEAR(plant.cable(i).geometry.span_m, g[i].span_m, 1e-12);
    // Exit-point tension from the catenary: |tau_a|^2 = H^2 + FAz^2, and the slope points down from A with
    // tan = FAz / H; the cable's weight w L0 hangs on its two ends, FAz + FBz = -w L0 (both upward positive).
    const catenary::CatenarySolution<double>& s = plant.cable(i).solution;
    const double h_i = s.horizontal_force_n, fa = s.vertical_force_a_n;
    EXPECT_NEAR(s.tension_a_n * s.tension_a_n, h_i * h_i + fa * fa, 1e-12 * (h_i * h_i + fa * fa)) << i;
    EXPECT_NEAR(fa + s.vertical_force_b_n, -m.cable.weight_per_length_n_per_m * s.unstrained_length_m,
                1e-9 * s.tension_a_n)
        << i;
    EXPECT_LT(plant.cable(i).slope_a_rad, 0.0);
    EXPECT_NEAR(std::tan(plant.cable(i).slope_a_rad), fa / h_i, 1e-14) << i;
  }
  const robot::Wrench r = robot::WrenchResidual(m, plant.pose(), g, body, h, v);
  EXPECT_LT(r.norm(), 1e-5);
}

TEST(Plant, BrakedDrumsKeepThePlatformStill) {
  const robot::RobotModel m = LoadCogiro();
  const robot::MassProperties body = Body(m, 500);
  coordinator::SetpointPlanner planner(m, body, coordinator::LengthModel::kOrder3);
  coordinator::PosePlan plan;
  std::string error;
  ASSERT_TRUE(planner.Plan({0, 0, 1.0}, robot::Matrix3::Identity(), &plan, &error)) << error;
  double lengths[kMaxWinches];
  for (int i = 0; i < m.cable_count; ++i) lengths[i] = plan.cable[static_cast<std::size_t>(i)].unstrained_length_m;
  PlantConfig config;
  config.robot = m;
  config.body = body;
  Plant plant;
  ASSERT_TRUE(plant.Init(config, plan.pose, lengths, &error)) << error;
  const robot::Vector3 start = plant.center_of_mass_m();
  WinchIo io[kMaxWinches];
  for (int k = 0; k < 100; ++k) ASSERT_TRUE(plant.Step(0.001, io, &error)) << error;
  EXPECT_LT((plant.center_of_mass_m() - start).norm(), 1e-9);
}

TEST(Plant, ReleasedDrumWithoutDrivePaysOutUnderTension) {
  const robot::RobotModel m = LoadCogiro();
  const robot::MassProperties body = Body(m, 500);
  coordinator::SetpointPlanner planner(m, body, coordinator::LengthModel::kOrder3);
  coordinator::PosePlan plan;
  std::string error;
  ASSERT_TRUE(planner.Plan({0, 0, 1.0}, robot::Matrix3::Identity(), &plan, &error)) << error;
  double lengths[kMaxWinches];
  for (int i = 0; i < m.cable_count; ++i) lengths[i] = plan.cable[static_cast<std::size_t>(i)].unstrained_length_m;
  PlantConfig config;
  config.robot = m;
  config.body = body;
  Plant plant;
  ASSERT_TRUE(plant.Init(config, plan.pose, lengths, &error)) << error;
  WinchIo io[kMaxWinches];
  io[0].out.brake_engaged = false;  // drive disabled, brake released: nothing holds drum 1
  const double t0 = plant.cable(0).solution.tension_a_n;
  for (int k = 0; k < 100; ++k) ASSERT_TRUE(plant.Step(1e-4, io, &error)) << error;
  // After 10 ms the drum has accelerated at r T / J: L0 grows by about r * (r T / J) dt^2 / 2.
  const double expected = 0.0675 * (0.0675 * t0 / 0.27) * 0.01 * 0.01 / 2;
  EXPECT_NEAR(plant.drum(0).unstrained_length_m() - lengths[0], expected, 0.05 * expected);
}

// One step from rest with the drive disabled and the brake released: the drum accelerates by r T_A / J
// (J dw/dt = r T - damping w, w = 0), T_A = |tau_a| = hypot(H, FAz) at the exit point, where the cable leaves
// the drum, not the tension at the platform (about w Z larger or smaller, 1 %).
TEST(Plant, ReleasedDrumIsPulledByTheTensionAtTheExitPoint) {
  Plant plant;
  double lengths[kMaxWinches];
  InitAtPlan({0, 0, 1.0}, &plant, lengths);
  const catenary::CatenarySolution<double> s = plant.cable(0).solution;
  const double tension_a = std::hypot(s.horizontal_force_n, s.vertical_force_a_n);
  ASSERT_GT(std::abs(tension_a - s.tension_b_n), 1e-3 * tension_a);  // the two ends are told apart
  WinchIo io[kMaxWinches];
  io[0].out.brake_engaged = false;
  std::string error;
  const double dt = 1e-4;
  ASSERT_TRUE(plant.Step(dt, io, &error)) << error;
  const DrumSpec& d = plant.drum(0).spec();
  const double velocity = d.radius_m * tension_a / d.inertia_kg_m2 * dt;
  EXPECT_NEAR(plant.drum(0).state().velocity_rad_per_s, velocity, 1e-12 * velocity);
  EXPECT_NEAR(plant.drum(0).unstrained_length_m() - lengths[0], d.radius_m * velocity * dt, 1e-12 * velocity);
  for (int i = 1; i < plant.config().robot.cable_count; ++i)
    EXPECT_EQ(plant.drum(i).state().velocity_rad_per_s, 0.0) << i;  // braked
}

// The sensors read the exit point's tension and slope (noiseless here: the true values as floats), sample
// once per period (held between, with the sample's time; a new one exactly one period later), and each
// status says whether its channel reports a fault; the drive fault is passed through.
TEST(Plant, SensorsReadTheExitPointAndSampleOncePerPeriod) {
  Plant plant;
  double lengths[kMaxWinches];
  InitAtPlan({0.5, -0.5, 1.0}, &plant, lengths);
  WinchIo io[kMaxWinches];
  plant.Sense(0, io);
  for (int i = 0; i < plant.config().robot.cable_count; ++i) {
    const catenary::CatenarySolution<double>& s = plant.cable(i).solution;
    EXPECT_EQ(io[i].in.tension.tension_n, static_cast<float>(std::hypot(s.horizontal_force_n, s.vertical_force_a_n)))
        << i;
    EXPECT_EQ(io[i].in.slope.slope_rad, static_cast<float>(std::atan2(s.vertical_force_a_n, s.horizontal_force_n)))
        << i;
    EXPECT_EQ(io[i].in.tension_status, hal::Status::kOk);
    EXPECT_EQ(io[i].in.slope_status, hal::Status::kOk);
    EXPECT_EQ(io[i].in.encoder_status, hal::Status::kOk);
    EXPECT_FALSE(io[i].in.drive_fault);
  }
  const std::int64_t period = plant.config().sensors.tension.sample_period_ns;
  plant.tension_channel(2).SetFailure({SensorFailure::kReportsFault, 3 * period, 0});
  plant.SetDriveFault(4, true);
  plant.Sense(period - 1, io);  // not due yet: the sample of time 0 is held
  EXPECT_EQ(io[0].in.tension.timestamp_ns, 0);
  EXPECT_EQ(io[0].in.slope.timestamp_ns, 0);
  EXPECT_TRUE(io[4].in.drive_fault);
  EXPECT_FALSE(io[3].in.drive_fault);
  plant.Sense(period, io);  // due exactly one period later
  EXPECT_EQ(io[0].in.tension.timestamp_ns, period);
  EXPECT_EQ(io[0].in.slope.timestamp_ns, period);
  EXPECT_EQ(io[0].in.encoder.timestamp_ns, period);
  plant.Sense(3 * period - 1, io);
  EXPECT_EQ(io[2].in.tension_status, hal::Status::kOk);
  plant.Sense(3 * period, io);  // the failure starts exactly here, on channel 2's tension only
  EXPECT_EQ(io[2].in.tension_status, hal::Status::kDataLoss);
  EXPECT_EQ(io[2].in.slope_status, hal::Status::kOk);
  EXPECT_EQ(io[1].in.tension_status, hal::Status::kOk);
}

// A tolerance sample's truth (sim/tolerance_envelope.h) reaches the plant per winch: one cable's own EA0, one
// gauge's gain and offset, one encoder's zero error; the other winches keep the shared spec.
TEST(Plant, EachWinchsOwnTruthReachesItsCableAndItsSensors) {
  const robot::RobotModel m = LoadCogiro();
  coordinator::PosePlan plan;
  double lengths[kMaxWinches];
  PlanAt({0.5, -0.5, 1.0}, &plan, lengths);
  PlantConfig config = QuietConfig();
  config.platform = PlatformModel::kDynamic;  // the cables solved at a given pose, as the dynamic plant does
  std::string error;
  Plant nominal;
  ASSERT_TRUE(nominal.Init(config, plan.pose, lengths, &error)) << error;
  config.robot.axial_stiffness_factor(0) = 1.3;
  config.per_winch_sensors = true;
  for (std::size_t k = 0; k < config.winch_sensors.size(); ++k) {
    config.winch_sensors[k].tension = config.sensors.tension;
    config.winch_sensors[k].slope = config.sensors.slope;
  }
  config.winch_sensors[2].tension.offset = 30;
  config.winch_sensors[2].tension.gain_error = 0.01;
  config.winch_sensors[5].encoder_zero_error_m = 0.002;
  Plant sampled;
  ASSERT_TRUE(sampled.Init(config, plan.pose, lengths, &error)) << error;
  // Hold both plants at the plan's pose with the same lengths: cable 1's catenary is then the one of 1.3 EA0.
  WinchIo io[kMaxWinches];
  nominal.Sense(0, io);
  for (WinchIo& winch : io) winch.out.brake_engaged = true;
  ASSERT_TRUE(nominal.Step(1e-3, io, &error)) << error;
  ASSERT_TRUE(sampled.Step(1e-3, io, &error)) << error;
  robot::CableGeometries g;
  ASSERT_EQ(robot::InverseKinematics(m, sampled.pose(), &g), robot::Status::kOk);
  catenary::CatenarySolution<double> stiff;
  ASSERT_EQ(catenary::SolveForward<double>({g[0].span_m, g[0].height_m}, lengths[0],
                                           {m.cable.weight_per_length_n_per_m, 1.3 * m.cable.axial_stiffness_n},
                                           nullptr, &stiff),
            catenary::Status::kOk);
  // The same equations solved from another start: agreement to the solver's tolerance (1e-10 of H).
  EXPECT_NEAR(sampled.cable(0).solution.horizontal_force_n, stiff.horizontal_force_n, 1e-9 * stiff.horizontal_force_n);
  WinchIo a[kMaxWinches], b[kMaxWinches];
  nominal.Sense(2'000'000, a);
  sampled.Sense(2'000'000, b);
  const double t2 = sampled.cable(2).solution.tension_a_n;
  EXPECT_NEAR(b[2].in.tension.tension_n, 1.01 * t2 + 30, 1e-6 * t2);  // a float reading: 6e-8 of it
  // 2 mm on a 67.5 mm drum with 65536 counts per turn: 309.05 counts, rounded.
  EXPECT_EQ(b[5].in.encoder.counts - a[5].in.encoder.counts, 309);
  EXPECT_EQ(b[4].in.encoder.counts, a[4].in.encoder.counts);
}

// The drum alone. With a constant motor torque tau and no cable tension, semi-implicit Euler gives
// w_n = (tau / c) (1 - (1 - c dt / J)^n) (the recurrence w' = w + dt (tau - c w) / J summed by hand).
TEST(DrumModel, TorqueModeFollowsTheDampedRecurrenceAndItsLimit) {
  const DrumSpec spec;
  DrumModel drum(spec, 10.0);
  const double dt = 1e-3, tau = 2.0;
  const int n = 1000;
  for (int k = 0; k < n; ++k) drum.Step(dt, true, false, hal::DrumCommandMode::kTorque, tau, 0.0);
  const double expected = tau / spec.damping_nm_s * (1 - std::pow(1 - spec.damping_nm_s * dt / spec.inertia_kg_m2, n));
  EXPECT_NEAR(drum.state().velocity_rad_per_s, expected, 1e-9 * expected);
  EXPECT_EQ(drum.state().torque_nm, tau);
  // A command above the drive's torque limit is clamped to it: one step from rest gives limit dt / J.
  DrumModel limited(spec, 10.0);
  limited.Step(dt, true, false, hal::DrumCommandMode::kTorque, 3 * spec.torque_limit_nm, 0.0);
  EXPECT_EQ(limited.state().torque_nm, spec.torque_limit_nm);
  EXPECT_NEAR(limited.state().velocity_rad_per_s, spec.torque_limit_nm * dt / spec.inertia_kg_m2, 1e-15);
}

// Velocity mode settles on the command, and on the drive's velocity limit when the command is above it.
TEST(DrumModel, VelocityModeSettlesOnTheCommandClampedToTheLimit) {
  const DrumSpec spec;
  for (const double command : {40.0, 1.5 * spec.velocity_limit_rad_per_s}) {
    DrumModel drum(spec, 10.0);
    for (int k = 0; k < 2000; ++k) drum.Step(1e-3, true, false, hal::DrumCommandMode::kVelocity, command, 1000.0);
    EXPECT_NEAR(drum.state().velocity_rad_per_s, std::min(command, spec.velocity_limit_rad_per_s), 1e-6) << command;
  }
}

}  // namespace
}  // namespace cdpr::sim
