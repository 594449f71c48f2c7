#include "calibration/synthetic_holds.h"

#include <algorithm>
#include <cmath>

#include "calibration/solver.h"
#include "coordinator/setpoint_planner.h"
#include "sim/random.h"
#include "statics/forward_statics.h"

namespace cdpr::calibration {

bool SimulateHolds(const robot::RobotModel& nominal, const PlantTruth& truth, const std::vector<robot::Pose>& commanded,
                   const SensorNoise& noise, std::uint64_t seed, std::vector<Hold>* out, std::string* error) {
  return SimulateHolds(nominal, truth, commanded, {0.0}, noise, seed, out, error);
}

bool SimulateHolds(const robot::RobotModel& nominal, const PlantTruth& truth, const std::vector<robot::Pose>& commanded,
                   const std::vector<double>& internal_force_levels_n, const SensorNoise& noise, std::uint64_t seed,
                   std::vector<Hold>* out, std::string* error, std::vector<std::string>* skipped) {
  const coordinator::SetpointPlanner planner(nominal, truth.body, coordinator::LengthModel::kOrder3);
  const int m = nominal.cable_count;
  sim::Random random(seed);
  out->clear();
  for (std::size_t n = 0; n < commanded.size() * internal_force_levels_n.size(); ++n) {
    const std::size_t k = n / internal_force_levels_n.size();
    const double level_n = internal_force_levels_n[n % internal_force_levels_n.size()];
    const robot::Pose& p = commanded[k];
    const std::string where = "pose " + std::to_string(k + 1) + ": ";
    coordinator::PosePlan plan;
    std::string why;
    if (!planner.Plan(p.position_m + p.rotation * truth.body.center_of_mass_m, p.rotation, &plan, &why)) {
      *error = where + "planner: " + why;
      return false;
    }
    robot::CableVector lengths(m);
    for (int i = 0; i < m; ++i) lengths(i) = plan.cable[static_cast<std::size_t>(i)].unstrained_length_m;
    if (level_n != 0) {
      // A "measured" force `level_n` above the plan with gain -1: the correction that adds it, not removes it.
      std::array<double, robot::kMaxCables> raised{}, delta{};
      for (int i = 0; i < m; ++i)
        raised[static_cast<std::size_t>(i)] = plan.cable[static_cast<std::size_t>(i)].horizontal_force_n + level_n;
      if (!coordinator::NullSpaceLengthCorrection(nominal, plan, coordinator::LengthModel::kOrder3, raised.data(), -1.0,
                                                  delta.data())) {
        *error = where + "no internal force to change (the wrench matrix has no null space)";
        return false;
      }
      for (int i = 0; i < m; ++i) lengths(i) += delta[static_cast<std::size_t>(i)];
    }
    statics::Equilibrium eq;
    if (statics::SolveForwardStatics(truth.robot, lengths, truth.body, p, nullptr, &eq, &why) != statics::Status::kOk) {
      if (skipped != nullptr) {
        skipped->push_back(where + "plant statics: " + why);
        continue;
      }
      *error = where + "plant statics: " + why;
      return false;
    }
    Hold h;
    h.commanded = p;
    h.settled = eq.pose;
    h.samples.commanded = p;
    h.samples.cable_count = m;
    for (int i = 0; i < m; ++i) {
      const auto& c = eq.cable[static_cast<std::size_t>(i)];
      CableSample& s = h.samples.cable[static_cast<std::size_t>(i)];
      s.encoder_length_m =
          lengths(i) + truth.encoder_zero_m[static_cast<std::size_t>(i)] + noise.encoder_m * random.Normal();
      const SensorBias& bias = truth.sensor_bias[static_cast<std::size_t>(i)];
      s.tension_n =
          (1 + bias.tension_gain_error) * c.tension_a_n + bias.tension_offset_n + noise.tension_n * random.Normal();
      s.slope_rad = std::atan2(c.vertical_force_a_n, c.horizontal_force_n) + bias.slope_offset_rad +
                    noise.slope_rad * random.Normal();
    }
    out->push_back(h);
  }
  return true;
}

std::vector<robot::Pose> ObservabilityPoses(const robot::RobotModel& nominal, const robot::Vector3& lo,
                                            const robot::Vector3& hi, double tilt_rad, const Eigen::Vector3i& grid) {
  std::vector<robot::Pose> poses;
  int n = 0;
  auto at = [](double a, double b, int i, int count) { return a + (b - a) * i / std::max(1, count - 1); };
  for (int iz = 0; iz < grid(2); ++iz) {
    for (int iy = 0; iy < grid(1); ++iy) {
      for (int ix = 0; ix < grid(0); ++ix, ++n) {
        const robot::Vector3 com(at(lo.x(), hi.x(), ix, grid(0)), at(lo.y(), hi.y(), iy, grid(1)),
                                 at(lo.z(), hi.z(), iz, grid(2)));
        robot::Vector3 angles = robot::Vector3::Zero();
        if (!nominal.point_mass) angles(n % 3) = (n / 3) % 2 == 0 ? tilt_rad : -tilt_rad;
        const robot::Matrix3 r = robot::RotationFromXyzEuler(angles);
        poses.push_back(robot::PoseFromCenterOfMass(com, r, nominal.platform.center_of_mass_m));
      }
    }
  }
  return poses;
}

std::vector<PoseSamples> SamplesOf(const std::vector<Hold>& holds) {
  std::vector<PoseSamples> s;
  s.reserve(holds.size());
  for (const Hold& h : holds) s.push_back(h.samples);
  return s;
}

std::vector<robot::Pose> HeldOutPoses(const robot::RobotModel& nominal, const robot::Vector3& lo,
                                      const robot::Vector3& hi, double tilt_rad, int count, std::uint64_t seed) {
  sim::Random random(seed);
  std::vector<robot::Pose> poses;
  for (int n = 0; n < count; ++n) {
    robot::Vector3 com, angles = robot::Vector3::Zero();
    for (int a = 0; a < 3; ++a) com(a) = lo(a) + (hi(a) - lo(a)) * random.Uniform();
    for (int a = 0; a < 3; ++a) {
      const double u = 2 * random.Uniform() - 1;
      if (!nominal.point_mass) angles(a) = tilt_rad * u;
    }
    const robot::Matrix3 r = robot::RotationFromXyzEuler(angles);
    poses.push_back(robot::PoseFromCenterOfMass(com, r, nominal.platform.center_of_mass_m));
  }
  return poses;
}

PlantTruth TruthInFrame(const PlantTruth& truth, const GaugeTransform& t) {
  PlantTruth moved = truth;
  for (int i = 0; i < truth.robot.cable_count; ++i)
    moved.robot.exit_points_m.col(i) = t.Apply(truth.robot.exit_point(i));
  return moved;
}

CoordinatorModel CoordinatorModelOf(const robot::RobotModel& file, const CalibrationParameters& p) {
  CoordinatorModel m;
  m.robot = CalibratedRobot(file, p);
  for (int i = 0; i < p.cable_count; ++i) {
    m.encoder_zero_m[static_cast<std::size_t>(i)] = p.cable[static_cast<std::size_t>(i)].encoder_zero_m;
  }
  return m;
}

ParameterErrors CompareWithTruth(const CalibrationParameters& got, const PlantTruth& truth_in_frame) {
  ParameterErrors e;
  for (int i = 0; i < got.cable_count; ++i) {
    const auto& c = got.cable[static_cast<std::size_t>(i)];
    e.exit_point_max_m = std::max(e.exit_point_max_m, (c.exit_point_m - truth_in_frame.robot.exit_point(i)).norm());
    e.encoder_zero_max_m = std::max(
        e.encoder_zero_max_m, std::fabs(c.encoder_zero_m - truth_in_frame.encoder_zero_m[static_cast<std::size_t>(i)]));
    e.axial_stiffness_max =
        std::max(e.axial_stiffness_max,
                 std::fabs(c.axial_stiffness_factor / truth_in_frame.robot.axial_stiffness_factor(i) - 1));
    const SensorBias& b = truth_in_frame.sensor_bias[static_cast<std::size_t>(i)];
    e.tension_offset_max_n = std::max(e.tension_offset_max_n, std::fabs(c.tension_offset_n - b.tension_offset_n));
    e.slope_offset_max_rad = std::max(e.slope_offset_max_rad, std::fabs(c.slope_offset_rad - b.slope_offset_rad));
    e.tension_gain_max = std::max(e.tension_gain_max, std::fabs(c.tension_gain_error - b.tension_gain_error));
  }
  return e;
}

bool StaticPositionErrors(const CoordinatorModel& model, const PlantTruth& truth,
                          const std::vector<robot::Pose>& commanded, std::vector<double>* error_m, std::string* error,
                          std::vector<robot::Vector3>* error_vectors_m) {
  const coordinator::SetpointPlanner planner(model.robot, truth.body, coordinator::LengthModel::kOrder3);
  const int m = model.robot.cable_count;
  error_m->clear();
  if (error_vectors_m != nullptr) error_vectors_m->clear();
  for (std::size_t k = 0; k < commanded.size(); ++k) {
    const robot::Pose& p = commanded[k];
    const robot::Vector3 com = p.position_m + p.rotation * truth.body.center_of_mass_m;
    const std::string where = "pose " + std::to_string(k + 1) + ": ";
    coordinator::PosePlan plan;
    std::string why;
    if (!planner.Plan(com, p.rotation, &plan, &why)) {
      *error = where + "planner: " + why;
      return false;
    }
    // The winch drives its encoder reading to (planned L0 + its zero error); the encoder reads the true L0
    // plus the true zero error.
    robot::CableVector lengths(m);
    for (int i = 0; i < m; ++i) {
      const std::size_t c = static_cast<std::size_t>(i);
      lengths(i) = plan.cable[c].unstrained_length_m + model.encoder_zero_m[c] - truth.encoder_zero_m[c];
    }
    statics::Equilibrium eq;
    if (statics::SolveForwardStatics(truth.robot, lengths, truth.body, p, nullptr, &eq, &why) != statics::Status::kOk) {
      *error = where + "plant statics: " + why;
      return false;
    }
    const robot::Vector3 e = eq.pose.position_m + eq.pose.rotation * truth.body.center_of_mass_m - com;
    error_m->push_back(e.norm());
    if (error_vectors_m != nullptr) error_vectors_m->push_back(e);
  }
  return true;
}

}  // namespace cdpr::calibration
