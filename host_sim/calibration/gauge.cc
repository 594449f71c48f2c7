#include "calibration/gauge.h"

#include <cmath>

namespace cdpr::calibration {

using robot::Vector3;

const char* Name(CableModel model) { return model == CableModel::kElasticCatenary ? "elastic catenary" : "straight"; }

namespace {

Vector3 Horizontal(const Vector3& v) { return {v.x(), v.y(), 0}; }

}  // namespace

GaugeFrame MakeGaugeFrame(const robot::RobotModel& nominal) {
  GaugeFrame g;
  const int m = nominal.cable_count;
  const Vector3 a0 = nominal.exit_point(g.reference_cable);
  double farthest = -1;
  for (int i = 0; i < m; ++i) {
    const double d = Horizontal(nominal.exit_point(i) - a0).norm();
    if (d > farthest) {
      farthest = d;
      g.bearing_cable = i;
    }
  }
  const Vector3 d = Horizontal(nominal.exit_point(g.bearing_cable) - a0).normalized();
  const Vector3 p = Vector3::UnitZ().cross(d);
  g.basis.col(0) = d;
  g.basis.col(1) = p;
  g.basis.col(2) = Vector3::UnitZ();
  double off_line = -1;
  for (int i = 0; i < m; ++i) {
    const double o = std::fabs(p.dot(nominal.exit_point(i) - a0));
    if (o > off_line) {
      off_line = o;
      g.tilt_cable = i;
    }
  }
  return g;
}

bool IsFixedByGauge(const GaugeFrame& g, CableModel model, int cable, int axis) {
  if (cable == g.reference_cable) return true;
  if (cable == g.bearing_cable && axis == 1) return true;
  if (model == CableModel::kStraight) {
    if (cable == g.bearing_cable && axis == 2) return true;
    if (cable == g.tilt_cable && axis == 2) return true;
  }
  return false;
}

GaugeTransform CatenaryGaugeTransform(const robot::RobotModel& nominal, const GaugeFrame& g,
                                      const CalibrationParameters& truth) {
  const auto& c = truth.cable;
  const Vector3 truth_bearing = Horizontal(c[static_cast<std::size_t>(g.bearing_cable)].exit_point_m -
                                           c[static_cast<std::size_t>(g.reference_cable)].exit_point_m);
  const Vector3 file_bearing = g.basis.col(0);
  const double yaw = std::atan2(file_bearing.y(), file_bearing.x()) - std::atan2(truth_bearing.y(), truth_bearing.x());
  GaugeTransform t;
  t.rotation = Eigen::AngleAxisd(yaw, Vector3::UnitZ()).toRotationMatrix();
  t.translation =
      nominal.exit_point(g.reference_cable) - t.rotation * c[static_cast<std::size_t>(g.reference_cable)].exit_point_m;
  return t;
}

}  // namespace cdpr::calibration
