// cdpr._core.robot: robot descriptions (host_sim/robot), inverse kinematics into the cables' vertical planes,
// and the forward statics on exact elastic catenaries (host_sim/statics). Failures come back as
// (status name, message) for the Python half to raise; nothing here returns a partial result as if it were good.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <string>

#include "bindings.h"
#include "model_compare/model_comparison.h"
#include "robot/inverse_kinematics.h"
#include "robot/pose.h"
#include "robot/robot_model.h"
#include "statics/forward_statics.h"

namespace cdpr::python {
namespace {

namespace py = pybind11;
using robot::RobotModel;
using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor, robot::kMaxCables, 3>;

// 3 x m columns (exit / attachment points) as an m x 3 array, one row per cable.
RowMatrix Rows(const Eigen::Matrix<double, 3, robot::kMaxCables>& columns, int count) {
  return columns.leftCols(count).transpose();
}

py::dict GeometryDict(const robot::CableGeometries& g) {
  const int m = g.count;
  Eigen::VectorXd azimuth(m), span(m), height(m), chord(m);
  Eigen::MatrixXd direction(m, 3), offset(m, 3), attachment(m, 3), exit(m, 3);
  for (int i = 0; i < m; ++i) {
    azimuth(i) = g[i].azimuth_rad;
    span(i) = g[i].span_m;
    height(i) = g[i].height_m;
    chord(i) = g[i].chord_m;
    direction.row(i) = g[i].horizontal_direction.transpose();
    offset.row(i) = g[i].attachment_offset_m.transpose();
    attachment.row(i) = g[i].attachment_world_m.transpose();
    exit.row(i) = g[i].exit_point_m.transpose();
  }
  py::dict d;
  d["azimuth"] = azimuth;
  d["span"] = span;
  d["height"] = height;
  d["chord"] = chord;
  d["horizontal_direction"] = direction;
  d["attachment_offset"] = offset;
  d["attachment_world"] = attachment;
  d["exit_point"] = exit;
  return d;
}

py::tuple Load(const std::string& path) {
  RobotModel model;
  std::string error;
  const robot::Status s = robot::LoadRobotModel(path, &model, &error);
  if (s != robot::Status::kOk) return py::make_tuple(robot::Name(s), error, py::none());
  return py::make_tuple("ok", "", model);
}

py::tuple InverseKinematics(const RobotModel& model, const robot::Vector3& position, const robot::Matrix3& rotation) {
  robot::CableGeometries g;
  const robot::Status s = robot::InverseKinematics(model, robot::Pose{position, rotation}, &g);
  if (s != robot::Status::kOk) return py::make_tuple(robot::Name(s), py::none());
  return py::make_tuple("ok", GeometryDict(g));
}

py::tuple ForwardStatics(const RobotModel& model, const Eigen::VectorXd& unstrained_length_m, double mass_kg,
                         const robot::Vector3& center_of_mass_platform_m, const robot::Vector3& start_position,
                         const robot::Matrix3& start_rotation, int max_iterations, double force_tolerance_ratio) {
  if (unstrained_length_m.size() != model.cable_count) {
    return py::make_tuple("bad_input",
                          "unstrained_length has " + std::to_string(unstrained_length_m.size()) + " values, " +
                              model.name + " has " + std::to_string(model.cable_count) + " cables",
                          py::none());
  }
  robot::MassProperties body = model_compare::BodyWithMass(model, mass_kg);
  body.center_of_mass_m = center_of_mass_platform_m;
  statics::StaticsOptions options;
  options.max_iterations = max_iterations;
  options.force_tolerance_ratio = force_tolerance_ratio;
  statics::Equilibrium eq;
  std::string error;
  statics::Status s;
  {
    py::gil_scoped_release release;
    s = statics::SolveForwardStatics(model, robot::CableVector(unstrained_length_m), body,
                                     robot::Pose{start_position, start_rotation}, nullptr, &eq, &error, options);
  }
  if (s != statics::Status::kOk) return py::make_tuple(statics::Name(s), error, py::none());
  const int m = model.cable_count;
  Eigen::VectorXd vertical_a(m), tension_a(m), tension_b(m);
  for (int i = 0; i < m; ++i) {
    const auto& c = eq.cable[static_cast<std::size_t>(i)];
    vertical_a(i) = c.vertical_force_a_n;
    tension_a(i) = c.tension_a_n;
    tension_b(i) = c.tension_b_n;
  }
  py::dict d;
  d["position"] = eq.pose.position_m;
  d["rotation"] = eq.pose.rotation;
  d["center_of_mass"] = robot::Vector3(eq.pose.position_m + eq.pose.rotation * body.center_of_mass_m);
  d["horizontal_force"] = Eigen::VectorXd(eq.horizontal_force_n);
  d["vertical_force_b"] = Eigen::VectorXd(eq.vertical_force_b_n);
  d["vertical_force_a"] = vertical_a;
  d["tension_a"] = tension_a;
  d["tension_b"] = tension_b;
  d["residual"] = Eigen::VectorXd(eq.residual);
  d["iterations"] = eq.iterations;
  d["geometry"] = GeometryDict(eq.geometry);
  return py::make_tuple("ok", "", d);
}

}  // namespace

void RegisterRobot(py::module_& m) {
  py::class_<RobotModel>(m, "Robot", "One CDPR as host_sim/robot loads it (read-only; cdpr.robot.load)")
      .def_readonly("name", &RobotModel::name)
      .def_readonly("cable_count", &RobotModel::cable_count)
      .def_readonly("point_mass", &RobotModel::point_mass)
      .def_property_readonly("dof", &RobotModel::dof)
      .def_property_readonly(
          "exit_points", [](const RobotModel& r) { return Rows(r.exit_points_m, r.cable_count); },
          "A_i in the world frame, one row per cable (m)")
      .def_property_readonly(
          "attachment_points", [](const RobotModel& r) { return Rows(r.attachment_points_m, r.cable_count); },
          "B_i in the platform frame, one row per cable (m)")
      .def_property_readonly(
          "platform_mass", [](const RobotModel& r) { return r.platform.mass_kg; }, "kg")
      .def_property_readonly(
          "platform_center_of_mass", [](const RobotModel& r) { return robot::Vector3(r.platform.center_of_mass_m); },
          "in the platform frame (m)")
      .def_property_readonly(
          "weight_per_length", [](const RobotModel& r) { return r.cable.weight_per_length_n_per_m; }, "w (N/m)")
      .def_property_readonly(
          "axial_stiffness", [](const RobotModel& r) { return r.cable.axial_stiffness_n; },
          "EA0 (N); inf for an inextensible cable")
      .def_property_readonly(
          "tension_min", [](const RobotModel& r) { return r.cable.tension_min_n; }, "N")
      .def_property_readonly(
          "tension_max", [](const RobotModel& r) { return r.cable.tension_max_n; }, "N")
      .def_readonly("gravity", &RobotModel::gravity_m_per_s2)
      .def("__repr__", [](const RobotModel& r) {
        return "<cdpr.robot.Robot '" + r.name + "': " + std::to_string(r.cable_count) + " cables, " +
               std::to_string(r.dof()) + " DOF>";
      });
  m.attr("STATICS_MAX_ITERATIONS") = statics::StaticsOptions{}.max_iterations;
  m.attr("STATICS_FORCE_TOLERANCE_RATIO") = statics::StaticsOptions{}.force_tolerance_ratio;
  m.def("load", &Load, py::arg("path"));
  m.def("shared_data_path", &robot::SharedDataPath, py::arg("file_name"),
        "<CDPR_SHARED_DATA_DIR>/file_name, the build's robot data folder (host_sim/data)");
  m.def("rotation_from_xyz_euler", &robot::RotationFromXyzEuler, py::arg("angles"));
  m.def("xyz_euler_from_rotation", &robot::XyzEulerFromRotation, py::arg("rotation"));
  m.def("inverse_kinematics", &InverseKinematics, py::arg("robot"), py::arg("position"), py::arg("rotation"));
  m.def("forward_statics", &ForwardStatics, py::arg("robot"), py::arg("unstrained_length"), py::arg("mass"),
        py::arg("center_of_mass_platform"), py::arg("start_position"), py::arg("start_rotation"),
        py::arg("max_iterations"), py::arg("force_tolerance_ratio"));
}

}  // namespace cdpr::python
