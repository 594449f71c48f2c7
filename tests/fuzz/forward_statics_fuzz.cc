// Fuzzes the forward statics (host_sim/statics SolveForwardStatics) of both robots of the shared data
// (CoGiRo, 8 elastic cables, 6 DOF; the camera robot, 4 inextensible cables, 3 DOF) with any doubles for the
// unstrained lengths, the mass, the centre of mass and the start pose. Properties:
//  - no crash, no UB (ASan + UBSan), and an error message with every non-kOk status;
//  - a non-finite or non-positive length or mass, or a non-finite centre of mass or start pose: kBadInput;
//    a start rotation that is not a rotation (rigid platform): never kOk;
//  - kOk: a finite pose with an orthonormal rotation, every cable's H > 0 and finite, the cables' L0 the
//    given ones, and the platform really in equilibrium: the cable forces (H_i towards A_i horizontally,
//    FBz_i vertically) and the weight, summed here from the robot's geometry without the library's wrench
//    code, balance to 1e-9 of the weight plus the tensions (forces, and moments with a 1 m lever).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz_input.h"
#include "robot/pose.h"
#include "robot/robot_model.h"
#include "statics/forward_statics.h"

namespace {

using namespace cdpr;
using robot::Matrix3;
using robot::Vector3;

const robot::RobotModel& Robot(int which) {
  static const robot::RobotModel* models = [] {
    static robot::RobotModel m[2];
    std::string error;
    if (robot::LoadRobotModel(robot::SharedDataPath("cogiro.json"), &m[0], &error) != robot::Status::kOk ||
        robot::LoadRobotModel(robot::SharedDataPath("camera_robot.json"), &m[1], &error) != robot::Status::kOk) {
      std::fprintf(stderr, "forward_statics_fuzz: %s\n", error.c_str());
      std::abort();
    }
    return m;
  }();
  return models[which];
}

bool Finite(double v) { return std::isfinite(v); }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  cdpr::fuzz::FuzzInput in(data, size);
  const std::uint8_t mode = in.Take<std::uint8_t>();
  const robot::RobotModel& m = Robot(mode & 1);
  robot::CableVector l0(m.cable_count);
  for (int i = 0; i < m.cable_count; ++i) l0(i) = in.Take<double>();
  robot::MassProperties body;
  body.mass_kg = in.Take<double>();
  if (!m.point_mass) {
    for (int k = 0; k < 3; ++k) body.center_of_mass_m(k) = in.Take<double>();
  }
  robot::Pose start;
  for (int k = 0; k < 3; ++k) start.position_m(k) = in.Take<double>();
  if (!m.point_mass) {
    switch ((mode >> 1) & 3) {
      case 0: break;  // identity
      case 1: {
        Vector3 angles;
        for (int k = 0; k < 3; ++k) angles(k) = in.Take<double>();
        start.rotation = robot::RotationFromXyzEuler(angles);
        break;
      }
      default:
        for (int k = 0; k < 9; ++k) start.rotation(k / 3, k % 3) = in.Take<double>();
        break;
    }
  }

  statics::Equilibrium eq;
  std::string error;
  const statics::Status s = statics::SolveForwardStatics(m, l0, body, start, nullptr, &eq, &error);
  if (s != statics::Status::kOk) CDPR_FUZZ_REQUIRE(!error.empty());

  bool bad = !Finite(body.mass_kg) || !(body.mass_kg > 0) || !body.center_of_mass_m.allFinite() ||
             !start.position_m.allFinite() || !start.rotation.allFinite();
  for (int i = 0; i < m.cable_count; ++i) bad = bad || !Finite(l0(i)) || !(l0(i) > 0);
  if (bad) {
    CDPR_FUZZ_REQUIRE(s == statics::Status::kBadInput);
    return 0;
  }
  if (!m.point_mass && !(start.rotation.transpose() * start.rotation).isIdentity(1e-9)) {
    CDPR_FUZZ_REQUIRE(s != statics::Status::kOk);
  }
  if (s != statics::Status::kOk) return 0;

  CDPR_FUZZ_REQUIRE(eq.pose.position_m.allFinite() && eq.pose.rotation.allFinite());
  if (!m.point_mass) {
    CDPR_FUZZ_REQUIRE((eq.pose.rotation.transpose() * eq.pose.rotation - Matrix3::Identity()).norm() <= 1e-9);
    CDPR_FUZZ_REQUIRE(eq.pose.rotation.determinant() > 0);
  }
  const double weight = body.mass_kg * m.gravity_m_per_s2;
  Vector3 force(0, 0, -weight);
  const Vector3 com_offset = m.point_mass ? Vector3::Zero() : Vector3(eq.pose.rotation * body.center_of_mass_m);
  Vector3 moment = com_offset.cross(Vector3(0, 0, -weight));
  double scale = weight;
  for (int i = 0; i < m.cable_count; ++i) {
    const auto& c = eq.cable[static_cast<std::size_t>(i)];
    CDPR_FUZZ_REQUIRE(Finite(c.horizontal_force_n) && c.horizontal_force_n > 0 && Finite(c.vertical_force_b_n) &&
                      Finite(c.tension_b_n));
    CDPR_FUZZ_REQUIRE(c.unstrained_length_m == l0(i));
    const Vector3 offset = m.point_mass ? Vector3::Zero() : Vector3(eq.pose.rotation * m.attachment_point(i));
    const Vector3 b = eq.pose.position_m + offset;
    Vector3 towards_a = m.exit_point(i) - b;
    towards_a.z() = 0;
    CDPR_FUZZ_REQUIRE(towards_a.norm() > 0);
    const Vector3 f = c.horizontal_force_n * towards_a / towards_a.norm() + Vector3(0, 0, c.vertical_force_b_n);
    force += f;
    moment += offset.cross(f);
    scale += c.tension_b_n;
  }
  CDPR_FUZZ_REQUIRE(Finite(scale));
  CDPR_FUZZ_REQUIRE(force.norm() <= 1e-9 * scale);
  if (!m.point_mass) CDPR_FUZZ_REQUIRE(moment.norm() <= 1e-9 * scale);  // N m, with a 1 m lever
  return 0;
}
