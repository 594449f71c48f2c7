#include "cable_prediction.h"

#include <cmath>

namespace cdpr::calibration::internal {

bool PredictionError(const robot::RobotModel& nominal, CableModel model, int cable, const CableTrial& trial,
                     const CableSample& measured, catenary::CatenarySolution<double>* warm,
                     double error[kMaxResidualsPerCable], PlatformWrench* on_platform) {
  const robot::Vector3 b = trial.pose.position_m + trial.pose.rotation * nominal.attachment_point(cable);
  const robot::Vector3 ab = b - trial.exit_point_m;
  const double unstrained_m = measured.encoder_length_m - trial.encoder_zero_m;
  const double axial_stiffness_n = nominal.AxialStiffnessN(cable) * trial.axial_stiffness_factor;
  if (!(unstrained_m > 0) || !(axial_stiffness_n > 0)) return false;
  if (model == CableModel::kStraight) {
    // Inextensible (EA0 = +inf): the stretch term is 0.
    error[0] = ab.norm() - unstrained_m * (1 + measured.tension_n / axial_stiffness_n);
    return std::isfinite(error[0]);
  }
  const catenary::PlaneEndpoint<double> end{std::hypot(ab.x(), ab.y()), ab.z()};
  const catenary::CableProperties<double> props{nominal.WeightPerLengthNPerM(cable), axial_stiffness_n};
  catenary::CatenarySolution<double> s;
  const catenary::CatenarySolution<double>* start = warm->horizontal_force_n > 0 ? warm : nullptr;
  if (catenary::SolveForward(end, unstrained_m, props, start, &s) != catenary::Status::kOk) return false;
  *warm = s;
  error[0] = (1 + trial.tension_gain_error) * s.tension_a_n - measured.tension_n;
  error[1] = std::atan2(s.vertical_force_a_n, s.horizontal_force_n) - measured.slope_rad;
  if (on_platform != nullptr) {
    // The force on B is (-H, FBz) in the cable's vertical plane, whose horizontal axis runs from A to B.
    const double span_m = std::hypot(ab.x(), ab.y());
    if (!(span_m > 0)) return false;
    on_platform->force_n = robot::Vector3(-s.horizontal_force_n * ab.x() / span_m,
                                          -s.horizontal_force_n * ab.y() / span_m, s.vertical_force_b_n);
    on_platform->moment_n_m = (b - trial.pose.position_m).cross(on_platform->force_n);
  }
  return std::isfinite(error[0]) && std::isfinite(error[1]);
}

}  // namespace cdpr::calibration::internal
