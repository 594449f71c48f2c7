#include "coordinator/gauge_residual_monitor.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>

#include "robot/wrench.h"

namespace cdpr::coordinator {

using robot::Vector3;
using robot::Wrench;
using robot::WrenchMatrix;
using robot::WrenchOfForce;
namespace {

// Fixed capacity: the real-time coordinator calls this every exchange and must not allocate.
using Square = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, robot::kMaxDof, robot::kMaxDof>;
// A hypothesis: the suspect gauge's signature, then the nuisances' (at most 3).
constexpr int kMaxColumns = 4;
using Columns = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, robot::kMaxDof, kMaxColumns>;
using Rows = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor, kMaxColumns, robot::kMaxDof>;
using Normal = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxColumns, kMaxColumns>;
using Coefficients = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxColumns, 1>;

void LowPass(double alpha, const Vector3& value, Vector3* filtered) { *filtered += alpha * (value - *filtered); }

}  // namespace

bool GaugeResidualMonitor::Update(const robot::RobotModel& robot, const robot::Pose& pose,
                                  const robot::MassProperties& body, const PlannedMotion& motion,
                                  const GaugeReading* readings, GaugeResidualVerdict* verdict) {
  robot::CableGeometries g;
  if (robot::InverseKinematics(robot, pose, &g) != robot::Status::kOk) return false;
  const int m = robot.cable_count;
  const int n = robot.dof();
  const Vector3 gravity(0, 0, -robot.gravity_m_per_s2);
  const Vector3 com_offset = pose.rotation * body.center_of_mass_m;

  // The residual: gravity less the planned inertia, plus the cables' forces from their readings; and the
  // gauges' signatures (per newton of reading error) and the slopes' (per radian).
  Wrench r = WrenchOfForce(body.mass_kg * (gravity - motion.acceleration_m_per_s2), com_offset, n);
  if (n == 6) {
    const robot::Matrix3 inertia = pose.rotation * body.inertia_at_com_kg_m2 * pose.rotation.transpose();
    const Vector3& w = motion.angular_velocity_rad_per_s;
    r.tail<3>() -= inertia * motion.angular_acceleration_rad_per_s2 + w.cross(inertia * w);
  }
  WrenchMatrix s(n, m), slope_signature(n, m);
  for (int i = 0; i < m; ++i) {
    const GaugeReading& k = readings[i];
    const Vector3& u = g[i].horizontal_direction;
    const double c = std::cos(k.slope_rad), sn = std::sin(k.slope_rad);
    const double weight_n = robot.WeightPerLengthNPerM(i) * k.unstrained_length_m;
    const Vector3 force = -k.tension_n * c * u - (k.tension_n * sn + weight_n) * Vector3::UnitZ();
    const Vector3& arm = g[i].attachment_offset_m;
    r += WrenchOfForce(force, arm, n);
    s.col(i) = WrenchOfForce(-(c * u + sn * Vector3::UnitZ()), arm, n);
    slope_signature.col(i) = WrenchOfForce(k.tension_n * (sn * u - c * Vector3::UnitZ()), arm, n);
  }

  // Backward-Euler low pass, started at the first residual (no step from zero). The planned motion passes
  // the same filter: the nuisances it scales are then what the filtered residual holds of them (a drag that
  // has just ended is still in the residual for a time constant).
  const double dt = config_.exchange_period_s;
  const double alpha = updates_ == 0 ? 1.0 : dt / (config_.time_constant_s + dt);
  if (filtered_.size() != n) filtered_ = Wrench::Zero(n);
  filtered_ += alpha * (r - filtered_);
  LowPass(alpha, motion.velocity_m_per_s, &filtered_motion_.velocity_m_per_s);
  LowPass(alpha, motion.acceleration_m_per_s2, &filtered_motion_.acceleration_m_per_s2);
  LowPass(alpha, motion.angular_velocity_rad_per_s, &filtered_motion_.angular_velocity_rad_per_s);
  ++updates_;

  // The nuisances: a carried mass other than planned; while moving, a drag along the velocity; while
  // turning, a moment along the angular velocity.
  Columns nuisance(n, kMaxColumns - 1);
  int nuisances = 0;
  nuisance.col(nuisances++) = WrenchOfForce(gravity - filtered_motion_.acceleration_m_per_s2, com_offset, n);
  const Vector3& v = filtered_motion_.velocity_m_per_s;
  if (v.norm() > config_.drag_speed_min_m_per_s)
    nuisance.col(nuisances++) = WrenchOfForce(v.normalized(), com_offset, n);
  const Vector3& w = filtered_motion_.angular_velocity_rad_per_s;
  if (n == 6 && w.norm() > config_.drag_rate_min_rad_per_s) {
    nuisance.col(nuisances).setZero();
    nuisance.col(nuisances++).tail<3>() = w.normalized();
  }

  // The metric: (S S^T)^-1, S S^T symmetric positive definite when the cables span the wrench space. In it,
  // r^T M r is the least sum of squared gauge errors (N^2) that makes r.
  const Eigen::LLT<Square> sst(Square(s * s.transpose()));
  if (sst.info() != Eigen::Success) return false;

  // What the tolerances allow each gauge's reading (N): the offset, the gain on its tension, and its slope
  // offset through the tension.
  double tolerated_n[robot::kMaxCables];
  double tolerated_sum_sq = 0;
  for (int j = 0; j < m; ++j) {
    const double t = std::fabs(readings[j].tension_n);
    tolerated_n[j] = config_.tolerated_offset_n + config_.tolerated_gain * t;
    tolerated_sum_sq += std::pow(tolerated_n[j] + config_.tolerated_slope_offset_rad * t, 2);
  }
  const double tolerated_misfit_n = std::sqrt(tolerated_sum_sq) + config_.margin_n;

  // What the nuisances alone leave (N, tension-space norm): beyond the tolerated errors' norm the statics do
  // not close whatever the mass and the drag, a gauge or several are wrong.
  GaugeResidualVerdict best;
  {
    const Columns nu = nuisance.leftCols(nuisances);
    const Columns m_nu = sst.solve(nu);
    const Eigen::LDLT<Normal> ldlt(Normal(nu.transpose() * m_nu));
    const Wrench rest = filtered_ - nu * Coefficients(ldlt.solve(m_nu.transpose() * filtered_));
    best.unexplained_n = std::sqrt(std::fmax(rest.dot(Wrench(sst.solve(rest))), 0.0));
  }
  double best_fit = INFINITY;
  for (int i = 0; i < m; ++i) {
    best.error_by_cable_n[i] = NAN;
    best.limit_by_cable_n[i] = NAN;
    best.carried_mass_by_cable_kg[i] = NAN;
    best.carried_mass_bound_by_cable_kg[i] = NAN;
  }
  for (int i = 0; i < m; ++i) {
    const int k = 1 + nuisances;
    Columns a(n, k);
    a.col(0) = s.col(i);
    a.rightCols(nuisances) = nuisance.leftCols(nuisances);
    const Columns m_a = sst.solve(a);  // M A
    const Normal normal = a.transpose() * m_a;
    const Eigen::LDLT<Normal> normal_ldlt(normal);
    if (normal_ldlt.info() != Eigen::Success || normal_ldlt.rcond() < 1e-12) continue;
    // The estimator's rows: x = (A^T M A)^-1 (M A)^T r.
    const Rows estimator = normal_ldlt.solve(m_a.transpose());
    const Coefficients x = estimator * filtered_;
    const Wrench misfit = filtered_ - a * x;
    const double fit = misfit.dot(Wrench(sst.solve(misfit)));
    double limit = config_.margin_n;
    double mass_bound_kg = 0;
    for (int j = 0; j < m; ++j) {
      limit += std::fabs(estimator.row(0).dot(s.col(j))) * tolerated_n[j] +
               std::fabs(estimator.row(0).dot(slope_signature.col(j))) * config_.tolerated_slope_offset_rad;
      mass_bound_kg += std::fabs(estimator.row(1).dot(s.col(j))) * tolerated_n[j] +
                       std::fabs(estimator.row(1).dot(slope_signature.col(j))) * config_.tolerated_slope_offset_rad;
    }
    best.error_by_cable_n[i] = x(0);
    best.limit_by_cable_n[i] = limit;
    // The residual holds (planned - carried mass) times the mass column, the first nuisance.
    best.carried_mass_by_cable_kg[i] = body.mass_kg - x(1);
    best.carried_mass_bound_by_cable_kg[i] = mass_bound_kg;
    best.redundancy_by_cable[i] = n - k;
    if (fit >= best_fit) continue;
    best_fit = fit;
    best.suspect_cable = i;
    best.error_n = x(0);
    best.limit_n = limit;
  }
  if (best.suspect_cable < 0) return false;
  best.misfit_n = std::sqrt(std::fmax(best_fit, 0.0));
  best.tolerated_misfit_n = tolerated_misfit_n;
  const bool one_gauge = best.misfit_n <= tolerated_misfit_n;
  if (settled() && one_gauge && std::fabs(best.error_n) > best.limit_n) {
    best.inconsistent = true;
  } else if (settled() && !one_gauge && best.unexplained_n > tolerated_misfit_n) {
    best.inconsistent = true;  // no single gauge: named as none
    best.suspect_cable = -1;
  }
  *verdict = best;
  return true;
}

}  // namespace cdpr::coordinator
