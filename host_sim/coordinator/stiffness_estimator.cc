#include "coordinator/stiffness_estimator.h"

#include <Eigen/Cholesky>
#include <array>
#include <cmath>
#include <cstdio>

#include "catenary/catenary.h"
#include "robot/inverse_kinematics.h"

namespace cdpr::coordinator {
namespace {

constexpr int kMaxUnknowns = robot::kMaxDof + 1;
using Unknowns = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxUnknowns, 1>;
using Residuals = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, 2 * robot::kMaxCables, 1>;
using Jacobian =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, 2 * robot::kMaxCables, kMaxUnknowns>;
using Normal = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxUnknowns, kMaxUnknowns>;

std::string Describe(const char* name, double value, const char* rule) {
  char text[160];
  std::snprintf(text, sizeof text, "stiffness estimator: %s = %g %s", name, value, rule);
  return text;
}

// The pose moved by x's first dof entries: position, then (6 DOF) a rotation increment exp([dtheta]x) R.
robot::Pose Moved(const robot::Pose& pose, const Unknowns& x, int dof) {
  robot::Pose p = pose;
  p.position_m += x.head<3>();
  if (dof == 6) {
    const robot::Vector3 theta = x.segment<3>(3);
    const double angle = theta.norm();
    if (angle > 0) p.rotation = Eigen::AngleAxisd(angle, theta / angle).toRotationMatrix() * pose.rotation;
  }
  return p;
}

struct Measurements {
  robot::CableVector tension_n, slope_rad, length_m;
};

// The whitened residuals (measured - predicted) / sigma at the pose `base` moved by x, with q = x(dof).
// false with `failed` the cable whose geometry or catenary has no solution.
bool Evaluate(const robot::RobotModel& model, const Measurements& mean, const robot::Pose& base, const Unknowns& x,
              double sigma_tension_n, double sigma_slope_rad, Residuals* r, int* failed) {
  const int dof = model.dof();
  const int m = model.cable_count;
  robot::CableGeometries g;
  if (robot::InverseKinematics(model, Moved(base, x, dof), &g) != robot::Status::kOk) {
    *failed = 0;
    return false;
  }
  const double q = x(dof);
  const catenary::CableProperties<double> cable{model.cable.weight_per_length_n_per_m,
                                                model.cable.axial_stiffness_n / q};
  r->resize(2 * static_cast<Eigen::Index>(m));
  for (int i = 0; i < m; ++i) {
    catenary::CatenarySolution<double> s;
    if (!(q > 0) || catenary::SolveForward<double>(catenary::PlaneEndpoint<double>{g[i].span_m, g[i].height_m},
                                                   mean.length_m(i), cable, nullptr, &s) != catenary::Status::kOk) {
      *failed = i + 1;
      return false;
    }
    (*r)(i) = (mean.tension_n(i) - s.tension_a_n) / sigma_tension_n;
    (*r)(m + i) = (mean.slope_rad(i) - std::atan2(s.vertical_force_a_n, s.horizontal_force_n)) / sigma_slope_rad;
  }
  return true;
}

// The fit of x (the pose offset and q) to the mean measurements: Gauss-Newton on central-difference
// Jacobians, with backtracking.
struct Problem {
  const robot::RobotModel& model;
  const Measurements& mean;
  const robot::Pose& start;
  double sigma_tension_n;
  double sigma_slope_rad;
};
struct Fit {
  explicit Fit(int n) : x(Unknowns::Zero(n)), information(n, n) {}
  Unknowns x;
  Residuals r;
  Normal information;
  int iterations = 0;  // the last one run (max_iterations + 1 when none converged)
  bool converged = false;
  int failed = 0;  // when false is returned: the cable without a catenary (1-based; 0: the geometry)
  const char* failed_where = "";
};

bool Residual(const Problem& p, const Unknowns& x, Residuals* r, int* failed) {
  return Evaluate(p.model, p.mean, p.start, x, p.sigma_tension_n, p.sigma_slope_rad, r, failed);
}

// false when a cable has no catenary solution on the way (fit->failed, fit->failed_where).
bool GaussNewton(const Problem& p, int max_iterations, Fit* fit) {
  const int dof = p.model.dof();
  const int n = dof + 1;
  // Central differences: the residuals are exact to a few ulps (catenary.h), so these steps leave an error
  // far below the noise.
  Unknowns step(n);
  step.head(3).setConstant(1e-6);
  if (dof == 6) step.segment(3, 3).setConstant(1e-7);
  step(dof) = 1e-6;

  Unknowns& x = fit->x;
  Residuals& r = fit->r;
  x(dof) = 1;
  if (!Residual(p, x, &r, &fit->failed)) {
    fit->failed_where = "at the start pose";
    return false;
  }
  for (fit->iterations = 1; fit->iterations <= max_iterations; ++fit->iterations) {
    Jacobian j(r.size(), n);
    for (int k = 0; k < n; ++k) {
      Unknowns plus = x, minus = x;
      plus(k) += step(k);
      minus(k) -= step(k);
      Residuals rp, rm;
      if (!Residual(p, plus, &rp, &fit->failed) || !Residual(p, minus, &rm, &fit->failed)) {
        fit->failed_where = "near an iterate";
        return false;
      }
      // r = measured - predicted: the model's derivative is -dr/dx.
      j.col(k) = -(rp - rm) / (2 * step(k));
    }
    fit->information = j.transpose() * j;
    const Eigen::LDLT<Normal> ldlt(fit->information);
    if (ldlt.info() != Eigen::Success) break;
    Unknowns dx = ldlt.solve(j.transpose() * r);
    // Backtracking: the fit is nearly linear at rest, so the full step is taken almost always.
    const double cost = r.squaredNorm();
    bool improved = false;
    for (int halving = 0; halving < 20; ++halving) {
      Residuals trial;
      if (Residual(p, x + dx, &trial, &fit->failed) && trial.squaredNorm() <= cost) {
        x += dx;
        r = trial;
        improved = true;
        break;
      }
      dx /= 2;
    }
    if (!improved ||
        (dx.head(3).norm() < 1e-10 && (dof == 3 || dx.segment(3, 3).norm() < 1e-10) && std::fabs(dx(dof)) < 1e-10)) {
      fit->converged = true;
      break;
    }
  }
  return true;
}

}  // namespace

std::string CheckStiffnessEstimatorConfig(const StiffnessEstimatorConfig& c) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (!positive(c.tension_noise_n)) return Describe("tension_noise_n", c.tension_noise_n, "must be finite and > 0");
  if (!positive(c.slope_noise_rad)) return Describe("slope_noise_rad", c.slope_noise_rad, "must be finite and > 0");
  if (c.min_samples < 1) return Describe("min_samples", c.min_samples, "must be >= 1");
  if (!positive(c.max_stiffness_sigma) || c.max_stiffness_sigma >= 1) {
    return Describe("max_stiffness_sigma", c.max_stiffness_sigma, "must be finite and in (0, 1)");
  }
  if (!positive(c.max_residual_rms)) return Describe("max_residual_rms", c.max_residual_rms, "must be finite and > 0");
  if (!positive(c.stiffness_factor_min) || c.stiffness_factor_min >= 1) {
    return Describe("stiffness_factor_min", c.stiffness_factor_min, "must be finite and in (0, 1)");
  }
  if (!std::isfinite(c.stiffness_factor_max) || c.stiffness_factor_max <= 1) {
    return Describe("stiffness_factor_max", c.stiffness_factor_max, "must be finite and > 1");
  }
  if (c.max_iterations < 1 || c.max_iterations > 1000) {
    return Describe("max_iterations", c.max_iterations, "must be in [1, 1000]");
  }
  return "";
}

const char* Name(StiffnessEstimateStatus s) {
  switch (s) {
    case StiffnessEstimateStatus::kOk: return "ok";
    case StiffnessEstimateStatus::kNone: return "none";
    case StiffnessEstimateStatus::kTooFewSamples: return "too_few_samples";
    case StiffnessEstimateStatus::kCableFailed: return "cable_failed";
    case StiffnessEstimateStatus::kNotConverged: return "not_converged";
    case StiffnessEstimateStatus::kNotObservable: return "not_observable";
    case StiffnessEstimateStatus::kInconsistent: return "inconsistent";
    case StiffnessEstimateStatus::kOutOfRange: return "out_of_range";
  }
  return "unknown";
}

bool StiffnessEstimator::Init(const robot::RobotModel& model, const StiffnessEstimatorConfig& config,
                              std::string* error) {
  ready_ = false;
  const std::string bad = CheckStiffnessEstimatorConfig(config);
  if (!bad.empty()) {
    *error = bad;
    return false;
  }
  const double ea = model.cable.axial_stiffness_n;
  if (!std::isfinite(ea) || !(ea > 0)) {
    *error = Describe("the model's axial_stiffness_n", ea,
                      "must be finite and > 0 (an inextensible cable has no "
                      "EA0 to estimate)");
    return false;
  }
  if (model.cable_count < 1 || model.cable_count > robot::kMaxCables) {
    *error = Describe("the model's cable_count", model.cable_count, "must be in [1, 12]");
    return false;
  }
  if (2 * model.cable_count < model.dof() + 2) {
    *error = Describe("the model's cable_count", model.cable_count, "gives fewer measurements than unknowns + 1");
    return false;
  }
  model_ = model;
  config_ = config;
  ready_ = true;
  Reset();
  return true;
}

void StiffnessEstimator::Reset() {
  samples_ = 0;
  const int m = model_.cable_count;
  tension_sum_ = robot::CableVector::Zero(m);
  slope_sum_ = robot::CableVector::Zero(m);
  length_sum_ = robot::CableVector::Zero(m);
}

bool StiffnessEstimator::AddSample(const double* tension_n, const double* slope_rad, const double* unstrained_length_m,
                                   std::string* error) {
  if (!ready_) {
    *error = "stiffness estimator: not initialised";
    return false;
  }
  for (int i = 0; i < model_.cable_count; ++i) {
    char name[48];
    std::snprintf(name, sizeof name, "cable %d's tension_n", i + 1);
    if (!std::isfinite(tension_n[i]) || !(tension_n[i] > 0)) {
      *error = Describe(name, tension_n[i], "must be finite and > 0");
      return false;
    }
    std::snprintf(name, sizeof name, "cable %d's slope_rad", i + 1);
    if (!std::isfinite(slope_rad[i])) {
      *error = Describe(name, slope_rad[i], "must be finite");
      return false;
    }
    std::snprintf(name, sizeof name, "cable %d's unstrained_length_m", i + 1);
    if (!std::isfinite(unstrained_length_m[i]) || !(unstrained_length_m[i] > 0)) {
      *error = Describe(name, unstrained_length_m[i], "must be finite and > 0");
      return false;
    }
  }
  for (int i = 0; i < model_.cable_count; ++i) {
    tension_sum_(i) += tension_n[i];
    slope_sum_(i) += slope_rad[i];
    length_sum_(i) += unstrained_length_m[i];
  }
  ++samples_;
  return true;
}

void StiffnessEstimator::Solve(const robot::Pose& start, StiffnessEstimate* out, std::string* error) const {
  StiffnessEstimate e;
  e.samples = samples_;
  e.pose = start;
  const auto finish = [&](StiffnessEstimateStatus s, const std::string& why) {
    e.status = s;
    *out = e;
    *error = why;
  };
  if (!ready_) return finish(StiffnessEstimateStatus::kNone, "stiffness estimator: not initialised");
  if (samples_ < config_.min_samples) {
    char text[120];
    std::snprintf(text, sizeof text, "stiffness estimator: %d samples, min_samples is %d", samples_,
                  config_.min_samples);
    return finish(StiffnessEstimateStatus::kTooFewSamples, text);
  }
  const int dof = model_.dof();
  const int n = dof + 1;
  const double count = static_cast<double>(samples_);
  const Measurements mean{tension_sum_ / count, slope_sum_ / count, length_sum_ / count};
  const double root_n = std::sqrt(count);
  const double sigma_t = config_.tension_noise_n / root_n;
  const double sigma_s = config_.slope_noise_rad / root_n;

  const Problem problem{model_, mean, start, sigma_t, sigma_s};
  Fit fit(n);
  const bool solved = GaussNewton(problem, config_.max_iterations, &fit);
  e.iterations = fit.iterations;
  if (!solved) {
    char text[120];
    std::snprintf(text, sizeof text, "stiffness estimator: cable %d has no catenary solution %s", fit.failed,
                  fit.failed_where);
    return finish(StiffnessEstimateStatus::kCableFailed, text);
  }
  const Unknowns& x = fit.x;
  const Residuals& r = fit.r;
  const Normal& information = fit.information;
  const bool converged = fit.converged;
  e.pose = Moved(start, x, dof);
  e.stiffness_factor = 1 / x(dof);
  e.axial_stiffness_n = model_.cable.axial_stiffness_n * e.stiffness_factor;
  const int rows = static_cast<int>(r.size());
  e.residual_rms = std::sqrt(r.squaredNorm() / static_cast<double>(rows - n));
  if (!converged) {
    return finish(StiffnessEstimateStatus::kNotConverged, "stiffness estimator: Gauss-Newton did not converge");
  }
  const Normal covariance = information.ldlt().solve(Normal::Identity(n, n));
  // d(1/q) = -dq / q^2
  e.stiffness_factor_sigma = std::sqrt(std::fmax(0.0, covariance(dof, dof))) * e.stiffness_factor * e.stiffness_factor;
  e.position_sigma_m = std::sqrt(std::fmax(0.0, covariance.topLeftCorner(3, 3).trace()));
  char text[200];
  if (!(e.stiffness_factor_sigma <= config_.max_stiffness_sigma)) {
    std::snprintf(text, sizeof text,
                  "stiffness estimator: predicted sigma of the EA0 factor %.4g > max_stiffness_sigma %.4g",
                  e.stiffness_factor_sigma, config_.max_stiffness_sigma);
    return finish(StiffnessEstimateStatus::kNotObservable, text);
  }
  if (!(e.residual_rms <= config_.max_residual_rms)) {
    std::snprintf(text, sizeof text, "stiffness estimator: whitened residual RMS %.3g > max_residual_rms %.3g",
                  e.residual_rms, config_.max_residual_rms);
    return finish(StiffnessEstimateStatus::kInconsistent, text);
  }
  if (!(e.stiffness_factor >= config_.stiffness_factor_min && e.stiffness_factor <= config_.stiffness_factor_max)) {
    std::snprintf(text, sizeof text, "stiffness estimator: EA0 factor %.4g outside [%.3g, %.3g]", e.stiffness_factor,
                  config_.stiffness_factor_min, config_.stiffness_factor_max);
    return finish(StiffnessEstimateStatus::kOutOfRange, text);
  }
  finish(StiffnessEstimateStatus::kOk, "");
}

}  // namespace cdpr::coordinator
