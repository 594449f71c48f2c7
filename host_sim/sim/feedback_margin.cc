#include "sim/feedback_margin.h"

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <cstdio>
#include <unsupported/Eigen/MatrixFunctions>

#include "catenary/catenary.h"
#include "coordinator/setpoint_stream.h"
#include "robot/inverse_kinematics.h"
#include "robot/wrench.h"
#include "sim/drum_model.h"
#include "sim/plant.h"

namespace cdpr::sim {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using robot::Vector3;

// The cables' wrench on the platform about its centre of mass and their tbx, at the pose displaced by q
// (centre of mass by q(0..2), rotated by the rotation vector q(3..5) in the world frame) with lengths L.
struct CableState {
  VectorXd wrench;
  VectorXd tbx;
};

bool CablesAt(const robot::RobotModel& robot, const robot::MassProperties& body, const robot::Pose& base,
              const VectorXd& q, const VectorXd& lengths, CableState* out, std::string* error) {
  const int n = static_cast<int>(q.size());
  const int m = robot.cable_count;
  robot::Pose pose = base;
  const Vector3 com = base.position_m + base.rotation * body.center_of_mass_m + q.head<3>();
  if (n == 6 && q.tail<3>().norm() > 0) {
    pose.rotation = Eigen::AngleAxisd(q.tail<3>().norm(), q.tail<3>().normalized()).toRotationMatrix() * base.rotation;
  }
  pose.position_m = com - pose.rotation * body.center_of_mass_m;
  robot::CableGeometries g;
  if (robot::InverseKinematics(robot, pose, &g) != robot::Status::kOk) {
    *error = "feedback margin: inverse kinematics failed at the pose";
    return false;
  }
  out->wrench = VectorXd::Zero(n);
  out->tbx = VectorXd::Zero(m);
  const Vector3 com_offset = pose.rotation * body.center_of_mass_m;
  for (int i = 0; i < m; ++i) {
    const catenary::CableProperties<double> props{robot.cable.weight_per_length_n_per_m, robot.AxialStiffnessN(i)};
    catenary::CatenarySolution<double> sol;
    if (catenary::SolveForward(catenary::PlaneEndpoint<double>{g[i].span_m, g[i].height_m}, lengths(i), props,
                               static_cast<const catenary::CatenarySolution<double>*>(nullptr),
                               &sol) != catenary::Status::kOk) {
      *error = "feedback margin: cable " + std::to_string(i + 1) + ": no catenary at the pose";
      return false;
    }
    const Vector3 f = robot::CableForceOnPlatform(g[i], sol.horizontal_force_n, sol.vertical_force_b_n);
    out->wrench.head<3>() += f;
    if (n == 6) out->wrench.tail<3>() += (g[i].attachment_offset_m - com_offset).cross(f);
    out->tbx(i) = sol.horizontal_force_n;
  }
  return true;
}

// Central differences of CablesAt in q and in L: F_q, F_L (wrench), T_q, T_L (tbx).
struct Jacobians {
  MatrixXd fq, fl, tq, tl;
};

bool Linearise(const robot::RobotModel& robot, const robot::MassProperties& body, const robot::Pose& pose,
               const VectorXd& lengths, int n, Jacobians* j, std::string* error) {
  const int m = robot.cable_count;
  constexpr double kStep = 1e-6;  // m, rad: forces of ~1e3 N change by ~1e-2 N, far above the solver's rounding
  j->fq = MatrixXd::Zero(n, n);
  j->tq = MatrixXd::Zero(m, n);
  j->fl = MatrixXd::Zero(n, m);
  j->tl = MatrixXd::Zero(m, m);
  CableState plus, minus;
  for (int c = 0; c < n; ++c) {
    VectorXd q = VectorXd::Zero(n);
    q(c) = kStep;
    if (!CablesAt(robot, body, pose, q, lengths, &plus, error)) return false;
    q(c) = -kStep;
    if (!CablesAt(robot, body, pose, q, lengths, &minus, error)) return false;
    j->fq.col(c) = (plus.wrench - minus.wrench) / (2 * kStep);
    j->tq.col(c) = (plus.tbx - minus.tbx) / (2 * kStep);
  }
  const VectorXd q0 = VectorXd::Zero(n);
  for (int c = 0; c < m; ++c) {
    VectorXd l = lengths;
    l(c) += kStep;
    if (!CablesAt(robot, body, pose, q0, l, &plus, error)) return false;
    l(c) -= 2 * kStep;
    if (!CablesAt(robot, body, pose, q0, l, &minus, error)) return false;
    j->fl.col(c) = (plus.wrench - minus.wrench) / (2 * kStep);
    j->tl.col(c) = (plus.tbx - minus.tbx) / (2 * kStep);
  }
  return true;
}

// The coordinator's null-space term is linear in the tbx error: its matrix column by column.
bool NullSpaceMatrix(const robot::RobotModel& robot, const coordinator::PosePlan& plan, const FeedbackLoopParameters& p,
                     int n, MatrixXd* out, std::string* error) {
  const int m = robot.cable_count;
  MatrixXd& null_space = *out;
  null_space = MatrixXd::Zero(m, m);
  if (p.internal_force_gain > 0 && m > n) {
    for (int c = 0; c < m; ++c) {
      double measured[robot::kMaxCables];
      double delta[robot::kMaxCables] = {};
      for (int i = 0; i < m; ++i) measured[i] = plan.cable[static_cast<std::size_t>(i)].horizontal_force_n + (i == c);
      if (!coordinator::NullSpaceLengthCorrection(robot, plan, p.model, measured, p.internal_force_gain, delta)) {
        *error = "feedback margin: no null-space correction at the pose";
        return false;
      }
      for (int i = 0; i < m; ++i) null_space(i, c) = delta[i];
    }
  }
  return true;
}

// The platform, continuous, discretised with the lengths held over the period (zero-order hold): the state
// transition `phi` of [q, q'] and its input matrix `gamma` for the lengths.
void PlatformHold(const robot::MassProperties& body, const coordinator::PosePlan& plan, const FeedbackLoopParameters& p,
                  const Jacobians& j, int n, int m, MatrixXd* phi, MatrixXd* gamma) {
  MatrixXd mass = MatrixXd::Zero(n, n);
  mass.topLeftCorner(3, 3) = body.mass_kg * Eigen::Matrix3d::Identity();
  MatrixXd damping = p.linear_damping_n_s_per_m * MatrixXd::Identity(n, n);
  if (n == 6) {
    mass.bottomRightCorner(3, 3) = plan.pose.rotation * body.inertia_at_com_kg_m2 * plan.pose.rotation.transpose();
    damping.bottomRightCorner(3, 3) = p.angular_damping_n_m_s * Eigen::Matrix3d::Identity();
  }
  const MatrixXd mass_inv = mass.inverse();
  MatrixXd augmented = MatrixXd::Zero(2 * n + m, 2 * n + m);
  augmented.block(0, n, n, n) = MatrixXd::Identity(n, n);
  augmented.block(n, 0, n, n) = mass_inv * j.fq;
  augmented.block(n, n, n, n) = -mass_inv * damping;
  augmented.block(n, Eigen::Index{2} * n, n, m) = mass_inv * j.fl;
  const MatrixXd hold = (augmented * p.control_period_s).exp();
  *phi = hold.topLeftCorner(2 * n, 2 * n);
  *gamma = hold.topRightCorner(2 * n, m);
}

// The closed loop over one estimator period (update_every samples).
// z = [q, q', L, v, x(k-1), target(k-1), x2(k-1), y(k-1)]; each signal of sample k as a row block acting on
// z. x is the estimator's low-passed part w (1 - d) e_hat and x2 its second low-pass, y the coordinator's
// low-passed error that its null-space term reads; each updated in one sample of every `update_every`.
MatrixXd LoopOverPeriod(const FeedbackLoopParameters& p, const Jacobians& j, const VectorXd& slope,
                        const MatrixXd& null_space, const MatrixXd& phi, const MatrixXd& gamma, int n, int m,
                        double period) {
  const double dt = p.control_period_s;
  const int nz = 2 * n + 6 * m;
  const int iq = 0, iL = 2 * n, iv = 2 * n + m, ie = 2 * n + 2 * m, it = 2 * n + 3 * m, ie2 = 2 * n + 4 * m;
  const int iy = 2 * n + 5 * m;
  const MatrixXd eye = MatrixXd::Identity(m, m);
  MatrixXd tension_error = MatrixXd::Zero(m, nz);  // e = T_q q + T_L L
  tension_error.block(0, iq, m, n) = j.tq;
  tension_error.block(0, iL, m, m) = j.tl;
  const int update_every = p.estimator_update_every > 0 ? p.estimator_update_every : 1;
  const double omega_t = 2 * M_PI * p.estimator_bandwidth_hz * period;
  const double alpha = omega_t / (1 + omega_t);
  const double omega_c = 2 * M_PI * p.internal_force_filter_hz * period;
  const double beta = omega_c / (1 + omega_c);
  const double direct = p.measured_share * p.direct_share;
  const double filtered = p.measured_share * (1 - p.direct_share);
  const auto step = [&](bool update) {
    MatrixXd estimate = MatrixXd::Zero(m, nz);  // x(k)
    estimate.block(0, ie, m, m) = (update ? 1 - alpha : 1.0) * eye;
    if (update) estimate += alpha * filtered * tension_error;
    MatrixXd second = MatrixXd::Zero(m, nz);  // x2(k), the low-pass of x
    second.block(0, ie2, m, m) = (update ? 1 - alpha : 1.0) * eye;
    if (update) second += alpha * estimate;
    MatrixXd coordinator_error = MatrixXd::Zero(m, nz);  // y(k), the coordinator's low-passed error
    coordinator_error.block(0, iy, m, m) = (update ? 1 - beta : 1.0) * eye;
    if (update) coordinator_error += beta * tension_error;
    const double g = p.damping_gain;
    MatrixXd target = slope.asDiagonal() * (direct * tension_error + (1 - g) * estimate + g * second) +
                      null_space * coordinator_error;
    MatrixXd command = target / dt;  // u, cable speed
    command.block(0, it, m, m) += (p.position_gain_per_s - 1 / dt) * eye;
    command.block(0, iL, m, m) -= p.position_gain_per_s * eye;
    const double w = 2 * M_PI * p.velocity_loop_hz;
    const double a = w * dt / (1 + w * dt);
    MatrixXd velocity = a * command;  // v(k+1)
    velocity.block(0, iv, m, m) += (1 - a) * eye;
    MatrixXd length = dt * velocity;  // L(k+1)
    length.block(0, iL, m, m) += eye;
    MatrixXd next(nz, nz);
    next.block(0, 0, 2 * n, nz) = gamma * length;
    next.block(0, 0, 2 * n, 2 * n) += phi;
    next.block(iL, 0, m, nz) = length;
    next.block(iv, 0, m, nz) = velocity;
    next.block(ie, 0, m, nz) = estimate;
    next.block(it, 0, m, nz) = target;
    next.block(ie2, 0, m, nz) = second;
    next.block(iy, 0, m, nz) = coordinator_error;
    return next;
  };
  // The loop is periodic in update_every samples: its poles are those of the product over one period.
  const MatrixXd plain = step(false);
  MatrixXd next = step(true);
  for (int k = 1; k < update_every; ++k) next = plain * next;
  return next;
}

// The least damping ratio of the loop's poles (z = exp(s period)) and its frequency; false when the
// eigenvalues do not converge.
bool MarginOfPoles(const MatrixXd& loop, double period, FeedbackMargin* out, std::string* error) {
  const Eigen::EigenSolver<MatrixXd> solver(loop, false);
  if (solver.info() != Eigen::Success) {
    *error = "feedback margin: eigenvalues did not converge";
    return false;
  }
  out->least_damping_ratio = 1;
  out->frequency_hz = 0;
  out->spectral_radius = 0;
  for (Eigen::Index k = 0; k < loop.rows(); ++k) {
    const std::complex<double> z = solver.eigenvalues()(k);
    out->spectral_radius = std::fmax(out->spectral_radius, std::abs(z));
    if (std::abs(z) < 1e-12) continue;  // deadbeat
    const std::complex<double> s = std::log(z) / period;
    if (std::abs(s) < 1e-12) continue;
    const double zeta = -s.real() / std::abs(s);
    if (zeta < out->least_damping_ratio) {
      out->least_damping_ratio = zeta;
      out->frequency_hz = std::fabs(s.imag()) / (2 * M_PI);
    }
  }
  return true;
}

}  // namespace

bool ComputeFeedbackMargin(const robot::RobotModel& robot, const robot::MassProperties& body,
                           const coordinator::PosePlan& plan, const FeedbackLoopParameters& p, FeedbackMargin* out,
                           std::string* error) {
  return ComputeFeedbackMargin(robot, robot, body, plan, p, out, error);
}

bool ComputeFeedbackMargin(const robot::RobotModel& model, const robot::RobotModel& plant,
                           const robot::MassProperties& plant_body, const coordinator::PosePlan& plan,
                           const FeedbackLoopParameters& p, FeedbackMargin* out, std::string* error) {
  const int n = model.point_mass ? 3 : 6;
  const int m = model.cable_count;
  VectorXd lengths(m);
  VectorXd slope(m);
  for (int i = 0; i < m; ++i) {
    const coordinator::CableSetpointPlan& c = plan.cable[static_cast<std::size_t>(i)];
    lengths(i) = c.unstrained_length_m;
    double s = 0;
    if (!coordinator::UnstrainedLengthPerForce(model, c, p.model, &s)) {
      *error = "feedback margin: no dL0/dtbx for cable " + std::to_string(i + 1);
      return false;
    }
    slope(i) = s;
  }
  Jacobians j;
  if (!Linearise(plant, plant_body, plan.pose, lengths, n, &j, error)) return false;
  MatrixXd null_space;
  if (!NullSpaceMatrix(model, plan, p, n, &null_space, error)) return false;
  MatrixXd phi, gamma;
  PlatformHold(plant_body, plan, p, j, n, m, &phi, &gamma);
  const int update_every = p.estimator_update_every > 0 ? p.estimator_update_every : 1;
  const double period = p.control_period_s * update_every;
  const MatrixXd loop = LoopOverPeriod(p, j, slope, null_space, phi, gamma, n, m, period);
  return MarginOfPoles(loop, period, out, error);
}

}  // namespace cdpr::sim

namespace cdpr::sim {

double CriticalEstimatorBandwidth(const robot::RobotModel& robot, const robot::MassProperties& body,
                                  const coordinator::PosePlan& plan, FeedbackLoopParameters p) {
  double lo = 1e-3, hi = 100;
  FeedbackMargin margin;
  std::string error;
  p.estimator_bandwidth_hz = hi;
  if (!ComputeFeedbackMargin(robot, body, plan, p, &margin, &error)) return -1;
  if (margin.least_damping_ratio > 0) return hi;
  for (int k = 0; k < 40; ++k) {
    const double mid = std::sqrt(lo * hi);
    p.estimator_bandwidth_hz = mid;
    if (!ComputeFeedbackMargin(robot, body, plan, p, &margin, &error)) return -1;
    (margin.least_damping_ratio > 0 ? lo : hi) = mid;
  }
  return std::sqrt(lo * hi);
}

FeedbackLoopParameters LoopParametersOf(const Scenario& scenario, const winch::WinchConfig& config) {
  FeedbackLoopParameters p;
  p.control_period_s = 1.0 / scenario.control_rate_hz;
  p.position_gain_per_s = config.position_gain_per_s;
  p.velocity_loop_hz = DrumSpec{}.velocity_loop_hz;
  p.measured_share = scenario.feedback == winch::FeedbackUse::kPlannedTension ? 0.0
                     : scenario.feedback == winch::FeedbackUse::kBlend ? static_cast<double>(config.feedback_blend)
                                                                       : 1.0;
  p.estimator_bandwidth_hz = config.feedback_bandwidth_hz;
  p.estimator_update_every = static_cast<int>(std::lround(scenario.control_rate_hz / scenario.exchange_rate_hz));
  p.direct_share = config.feedback_direct_share;
  p.damping_gain = config.feedback_damping_gain;
  p.internal_force_filter_hz = coordinator::SetpointStreamConfig{}.internal_force_filter_hz;
  p.internal_force_gain =
      scenario.feedback == winch::FeedbackUse::kPlannedTension ? 0.0 : scenario.internal_force_gain * p.measured_share;
  // The damping the plant has. Air drag (PlatformDamping::kAir) is quadratic: its slope at rest is zero, so
  // the linearised loop gets none; the cables' Kelvin-Voigt and drag on lumped cables are left out, which
  // makes the margin a lower bound there. Taken as the stand-in's 2000 N s/m, the model rated the main run on
  // lumped cables damped (0.12) while its platform mode at 10 Hz grew (docs/cable_dynamics.md section 7).
  const bool air = scenario.PlatformDampingUsed() == PlatformDamping::kAir;
  p.linear_damping_n_s_per_m = air ? 0.0 : scenario.linear_damping_n_s_per_m;
  p.angular_damping_n_m_s = air ? 0.0 : scenario.angular_damping_n_m_s;
  p.model = scenario.model;
  return p;
}

std::string CheckFeedbackMargin(const robot::RobotModel& robot, const robot::MassProperties& body,
                                const coordinator::PosePlan& plan, const Scenario& scenario,
                                const winch::WinchConfig& config, FeedbackMargin* margin, std::string* error) {
  const FeedbackLoopParameters p = LoopParametersOf(scenario, config);
  if (!ComputeFeedbackMargin(robot, body, plan, p, margin, error)) return *error;
  if (margin->least_damping_ratio >= kMinFeedbackDampingRatio) return "";
  char text[600];
  std::snprintf(text, sizeof text,
                "feedback %s with feedback_bandwidth_hz %.3g and feedback_damping_gain %.3g (measured share %.2f, "
                "position_gain_per_s %.3g): the linearised closed loop's least damping ratio at the start pose is "
                "%.4f at %.2f Hz, below the %.2f the simulator accepts (docs/feedback_design.md); lower "
                "feedback_bandwidth_hz or the share, or, on a plant with little damping, raise feedback_damping_gain",
                scenario.feedback == winch::FeedbackUse::kBlend ? "blend" : "measured",
                static_cast<double>(config.feedback_bandwidth_hz), p.damping_gain, p.measured_share,
                p.position_gain_per_s, margin->least_damping_ratio, margin->frequency_hz, kMinFeedbackDampingRatio);
  return text;
}

}  // namespace cdpr::sim
