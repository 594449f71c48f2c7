#include "calibration/solver.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "cable_prediction.h"
#include "identifiability.h"

namespace cdpr::calibration {

using internal::CableTrial;
using internal::kCableSlots;
using robot::Vector3;

const char* Name(Status s) {
  switch (s) {
    case Status::kOk: return "ok";
    case Status::kBadInput: return "bad input";
    case Status::kIllPosed: return "ill-posed";
    case Status::kNotConverged: return "not converged";
  }
  return "?";
}

std::string Outlier::Describe() const {
  char text[128];
  std::snprintf(text, sizeof text, "pose %d, cable %d: %s residual %.1f sigma", pose, cable, quantity.c_str(),
                normalized_residual);
  return text;
}

robot::RobotModel CalibratedRobot(const robot::RobotModel& nominal, const CalibrationParameters& p) {
  robot::RobotModel r = nominal;
  for (int i = 0; i < p.cable_count; ++i) {
    const CableCalibration& c = p.cable[static_cast<std::size_t>(i)];
    r.exit_points_m.col(i) = c.exit_point_m;
    r.axial_stiffness_factor(i) = nominal.axial_stiffness_factor(i) * c.axial_stiffness_factor;
  }
  return r;
}

namespace {

// Central-difference steps: small enough that the truncation error (step^2 x third derivative) is ~1e-12 of
// the derivative, large enough that the catenary's rounding (a few ulps of the tension) is too.
constexpr double kPositionStepM = 1e-6;
constexpr double kAngleStepRad = 1e-6;
constexpr double kFactorStep = 1e-6;

struct State {
  std::array<Vector3, robot::kMaxCables> offset{};  // exit point - the file's, in the gauge basis
  std::array<double, robot::kMaxCables> zero{};
  std::array<double, robot::kMaxCables> factor{};
  std::array<double, robot::kMaxCables> tension_offset{};  // N
  std::array<double, robot::kMaxCables> slope_offset{};    // rad
  std::array<double, robot::kMaxCables> gain{};            // the gauge's gain error
  double mass_factor = 1;                                  // on CalibrationOptions::carried_body's mass
  std::vector<robot::Pose> poses;
};

class Fit {
 public:
  Fit(const robot::RobotModel& nominal, const std::vector<PoseSamples>& samples, const SensorNoise& noise,
      const CalibrationOptions& options)
      : nominal_(nominal),
        samples_(samples),
        noise_(noise),
        options_(options),
        gauge_(MakeGaugeFrame(nominal)),
        m_(nominal.cable_count),
        k_(static_cast<int>(samples.size())),
        per_cable_(internal::ResidualsPerCable(options.model)),
        pose_dof_(nominal.dof()),
        solve_stiffness_(options.solve_axial_stiffness && std::isfinite(nominal.cable.axial_stiffness_n)),
        solve_offsets_(options.solve_sensor_offsets && options.model == CableModel::kElasticCatenary),
        solve_gains_(options.solve_gauge_gains && options.model == CableModel::kElasticCatenary) {
    for (int i = 0; i < m_; ++i) {
      for (int a = 0; a < 3; ++a) cable_column_[i][a] = IsFixedByGauge(gauge_, options.model, i, a) ? -1 : Add(i, a);
      cable_column_[i][3] = Add(i, 3);
      cable_column_[i][4] = solve_stiffness_ ? Add(i, 4) : -1;
      for (int slot = 5; slot < 7; ++slot) cable_column_[i][slot] = solve_offsets_ ? Add(i, slot) : -1;
      cable_column_[i][7] = solve_gains_ ? Add(i, 7) : -1;
    }
    if (solve_gains_) {
      names_.push_back("carried mass factor");
      mass_column_ = static_cast<int>(names_.size()) - 1;
    }
    // The unknowns every pose shares (the cables', the mass's), before each pose's own.
    cable_unknowns_ = static_cast<int>(names_.size());
    for (int k = 0; k < k_; ++k) {
      for (int a = 0; a < pose_dof_; ++a) {
        static const char* const kAxis[] = {"x", "y", "z", "roll", "pitch", "yaw"};
        names_.push_back("pose " + std::to_string(k + 1) + " " + kAxis[a]);
      }
    }
    sensor_rows_ = k_ * m_ * per_cable_;
    statics_per_pose_ = solve_gains_ ? pose_dof_ : 0;
    rows_ = sensor_rows_ + k_ * statics_per_pose_;
    active_.assign(static_cast<std::size_t>(rows_), true);
    sigma_.assign(static_cast<std::size_t>(rows_), 1.0);
    warm_.assign(static_cast<std::size_t>(k_) * static_cast<std::size_t>(m_), catenary::CatenarySolution<double>{});
    state_.offset.fill(Vector3::Zero());  // Eigen's default constructor leaves a vector uninitialised
    state_.factor.fill(1.0);
    for (const PoseSamples& s : samples) state_.poses.push_back(s.commanded);
  }

  int unknowns() const { return static_cast<int>(names_.size()); }
  int cable_unknowns() const { return cable_unknowns_; }
  int mass_column() const { return mass_column_; }
  int active_rows() const { return static_cast<int>(std::count(active_.begin(), active_.end(), true)); }
  const std::vector<std::string>& names() const { return names_; }
  const State& state() const { return state_; }
  const GaugeFrame& gauge() const { return gauge_; }

  // Each row's sigma at the starting point: the sensor's noise and the encoder's carried through the
  // prediction's derivative with respect to the unstrained length (equal to minus the encoder zero's).
  bool SetWeights(std::string* why) {
    Eigen::MatrixXd j;
    Eigen::VectorXd r;
    sigma_.assign(static_cast<std::size_t>(rows_), 1.0);
    if (!Linearize(state_, &r, &j, why)) return false;
    for (int k = 0; k < k_; ++k) {
      for (int i = 0; i < m_; ++i) {
        for (int q = 0; q < per_cable_; ++q) {
          const int row = Row(k, i, q);
          const double sensor = options_.model == CableModel::kStraight
                                    ? StraightLengthSigma(k, i)
                                    : (q == 0 ? noise_.tension_n : noise_.slope_rad);
          const double from_encoder = j(row, cable_column_[i][3]) * noise_.encoder_m;
          sigma_[static_cast<std::size_t>(row)] = std::hypot(sensor, from_encoder);
        }
      }
      for (int a = 0; a < statics_per_pose_; ++a) {
        sigma_[static_cast<std::size_t>(StaticsRow(k, a))] =
            a < 3 ? options_.statics_force_sigma_n : options_.statics_moment_sigma_n_m;
      }
    }
    return true;
  }

  // The weighted residuals (inactive rows 0) and, when `jacobian` is given, their Jacobian.
  bool Linearize(const State& s, Eigen::VectorXd* residual, Eigen::MatrixXd* jacobian, std::string* why) {
    residual->setZero(rows_);
    if (jacobian != nullptr) jacobian->setZero(rows_, unknowns());
    for (int k = 0; k < k_; ++k) {
      // The platform's statics: gravity's wrench plus every cable's.
      internal::PlatformWrench statics = Gravity(s, k, s.mass_factor);
      for (int i = 0; i < m_; ++i) {
        const CableTrial trial = Trial(s, k, i);
        double e[internal::kMaxResidualsPerCable];
        internal::PlatformWrench w;
        if (!Predict(trial, k, i, e, solve_gains_ ? &w : nullptr)) {
          *why = "pose " + std::to_string(k + 1) + ", cable " + std::to_string(i + 1) + ": no catenary for the trial";
          return false;
        }
        statics.force_n += w.force_n;
        statics.moment_n_m += w.moment_n_m;
        // The catenary's tension at A, before the perturbed predictions below replace the warm start.
        const double tension_a_n = WarmStart(k, i).tension_a_n;
        if (solve_offsets_) {
          // The sensors read the truth plus their offsets: the prediction of the reading carries them.
          e[0] += s.tension_offset[static_cast<std::size_t>(i)];
          e[1] += s.slope_offset[static_cast<std::size_t>(i)];
        }
        for (int q = 0; q < per_cable_; ++q) (*residual)(Row(k, i, q)) = Weighted(k, i, q, e[q]);
        if (jacobian == nullptr) continue;
        for (int a = 0; a < 5; ++a) {
          if (cable_column_[i][a] >= 0 && !Column(trial, k, i, a, cable_column_[i][a], jacobian, why)) return false;
        }
        // An offset enters its own row only, with derivative 1 (before weighting).
        for (int q = 0; solve_offsets_ && q < per_cable_; ++q) {
          (*jacobian)(Row(k, i, q), cable_column_[i][5 + q]) = Weighted(k, i, q, 1.0);
        }
        // A gain enters its own tension row only, with derivative the tension.
        if (solve_gains_) (*jacobian)(Row(k, i, 0), cable_column_[i][7]) = Weighted(k, i, 0, tension_a_n);
        for (int a = 0; a < pose_dof_; ++a) {
          if (!Column(trial, k, i, 5 + a, PoseColumn(k, a), jacobian, why)) return false;
        }
      }
      if (statics_per_pose_ == 0) continue;
      for (int a = 0; a < statics_per_pose_; ++a) (*residual)(StaticsRow(k, a)) = WeightedStatics(k, a, statics);
      if (jacobian == nullptr) continue;
      // Gravity's wrench is linear in the mass and turns with the platform (its moment about P).
      const internal::PlatformWrench per_factor = Gravity(s, k, 1.0);
      for (int a = 0; a < statics_per_pose_; ++a) {
        (*jacobian)(StaticsRow(k, a), mass_column_) = WeightedStatics(k, a, per_factor);
      }
      for (int a = 3; a < pose_dof_; ++a) {
        State plus = s, minus = s;
        Rotate(&plus.poses[static_cast<std::size_t>(k)], a - 3, kAngleStepRad);
        Rotate(&minus.poses[static_cast<std::size_t>(k)], a - 3, -kAngleStepRad);
        const internal::PlatformWrench gp = Gravity(plus, k, s.mass_factor), gm = Gravity(minus, k, s.mass_factor);
        for (int b = 0; b < statics_per_pose_; ++b) {
          (*jacobian)(StaticsRow(k, b), PoseColumn(k, a)) +=
              (WeightedStatics(k, b, gp) - WeightedStatics(k, b, gm)) / (2 * kAngleStepRad);
        }
      }
    }
    return true;
  }

  State Step(const State& s, const Eigen::VectorXd& delta) const {
    State n = s;
    for (int i = 0; i < m_; ++i) {
      for (int a = 0; a < 3; ++a) {
        if (cable_column_[i][a] >= 0) n.offset[static_cast<std::size_t>(i)](a) += delta(cable_column_[i][a]);
      }
      n.zero[static_cast<std::size_t>(i)] += delta(cable_column_[i][3]);
      if (cable_column_[i][4] >= 0) n.factor[static_cast<std::size_t>(i)] += delta(cable_column_[i][4]);
      if (solve_offsets_) {
        n.tension_offset[static_cast<std::size_t>(i)] += delta(cable_column_[i][5]);
        n.slope_offset[static_cast<std::size_t>(i)] += delta(cable_column_[i][6]);
      }
      if (solve_gains_) n.gain[static_cast<std::size_t>(i)] += delta(cable_column_[i][7]);
    }
    if (solve_gains_) n.mass_factor += delta(mass_column_);
    for (int k = 0; k < k_; ++k) {
      robot::Pose& p = n.poses[static_cast<std::size_t>(k)];
      for (int a = 0; a < 3; ++a) p.position_m(a) += delta(PoseColumn(k, a));
      if (pose_dof_ == 6) {
        const Vector3 w(delta(PoseColumn(k, 3)), delta(PoseColumn(k, 4)), delta(PoseColumn(k, 5)));
        if (w.norm() > 0) p.rotation = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix() * p.rotation;
      }
    }
    return n;
  }

  // Levenberg-Marquardt with Marquardt's scaling (the diagonal of J^T J). Converged when a step changes the
  // weighted residuals by less than 1e-9 (sigmas): the parameters are then settled to ~1e-9 of their sigma.
  Status Solve(int* iterations, std::string* why) {
    Eigen::VectorXd r;
    Eigen::MatrixXd j;
    double lambda = 1e-3;
    for (int it = 0; it < options_.max_iterations; ++it) {
      *iterations += 1;
      if (!Linearize(state_, &r, &j, why)) return Status::kNotConverged;
      const double cost = r.squaredNorm();
      const Eigen::MatrixXd normal = j.transpose() * j;
      const Eigen::VectorXd gradient = j.transpose() * r;
      const Eigen::VectorXd scale = normal.diagonal().cwiseMax(1e-30);
      bool accepted = false;
      while (!accepted) {
        Eigen::MatrixXd damped = normal;
        damped.diagonal() += lambda * scale;
        const Eigen::VectorXd delta = damped.ldlt().solve(-gradient);
        const State trial = Step(state_, delta);
        Eigen::VectorXd rt;
        std::string ignored;
        const bool ok = Linearize(trial, &rt, nullptr, &ignored) && rt.allFinite();
        if (ok && rt.squaredNorm() <= cost) {
          state_ = trial;
          lambda = std::max(lambda * 0.1, 1e-12);
          accepted = true;
          const double change = std::sqrt((j * delta).squaredNorm());
          if (change < 1e-9) return Status::kOk;
        } else {
          lambda *= 10;
          if (lambda > 1e12) {
            // No step lowers the cost: at the minimum to rounding when the Gauss-Newton step would lower it
            // by a negligible share (the rounding of a sum of ~1000 squares).
            Eigen::MatrixXd regular = normal;
            regular.diagonal() += 1e-12 * scale;
            const double predicted_decrease = -gradient.dot(regular.ldlt().solve(-gradient));
            if (std::fabs(predicted_decrease) <= 1e-8 * std::max(1.0, cost)) return Status::kOk;
            *why = "no step lowers the cost " + std::to_string(cost);
            return Status::kNotConverged;
          }
        }
      }
    }
    *why = "not converged in " + std::to_string(options_.max_iterations) + " iterations";
    return Status::kNotConverged;
  }

  // The worst active residual beyond the threshold, removed; false when there is none. Residuals are
  // standardised, r / sqrt(1 - h) with h the row's leverage (the diagonal of J (J^T J)^-1 J^T): a pose's six
  // unknowns absorb most of an error in one of its tensions (8 tensions, 6 degrees of freedom), so the raw
  // residual of a gross error is small, its standardised one is not.
  bool RemoveWorstOutlier(Outlier* out) {
    Eigen::VectorXd r;
    Eigen::MatrixXd j;
    std::string ignored;
    if (!Linearize(state_, &r, &j, &ignored)) return false;
    const Eigen::VectorXd leverage = internal::Leverages(j);
    int worst = -1;
    double worst_t = 0;
    for (int row = 0; row < sensor_rows_; ++row) {  // the statics are not measurements to reject
      if (!active_[static_cast<std::size_t>(row)]) continue;
      const double t = r(row) / std::sqrt(std::max(1 - leverage(row), 1e-12));
      if (worst < 0 || std::fabs(t) > std::fabs(worst_t)) {
        worst = row;
        worst_t = t;
      }
    }
    if (worst < 0 || !(std::fabs(worst_t) > options_.outlier_threshold_sigma)) return false;
    active_[static_cast<std::size_t>(worst)] = false;
    const int block = worst / per_cable_, q = worst % per_cable_;
    out->pose = block / m_ + 1;
    out->cable = block % m_ + 1;
    out->quantity = options_.model == CableModel::kStraight ? "length" : (q == 0 ? "tension" : "slope");
    out->normalized_residual = worst_t;
    return true;
  }

  CalibrationParameters Parameters() const {
    CalibrationParameters p;
    p.cable_count = m_;
    for (int i = 0; i < m_; ++i) {
      const std::size_t c = static_cast<std::size_t>(i);
      p.cable[c].exit_point_m = nominal_.exit_point(i) + gauge_.basis * state_.offset[c];
      p.cable[c].encoder_zero_m = state_.zero[c];
      p.cable[c].axial_stiffness_factor = state_.factor[c];
      p.cable[c].tension_offset_n = state_.tension_offset[c];
      p.cable[c].slope_offset_rad = state_.slope_offset[c];
      p.cable[c].tension_gain_error = state_.gain[c];
    }
    return p;
  }

  // Per cable unknown index (exit d, p, z, zero, factor, tension offset, slope offset), -1 when not solved for.
  int CableColumn(int cable, int slot) const { return cable_column_[cable][slot]; }

 private:
  int Add(int cable, int slot) {
    static const char* const kSlot[] = {"exit point d", "exit point p",   "exit point z", "encoder zero",
                                        "EA0 factor",   "tension offset", "slope offset", "tension gain"};
    names_.push_back("cable " + std::to_string(cable + 1) + " " + kSlot[slot]);
    return static_cast<int>(names_.size()) - 1;
  }
  int PoseColumn(int k, int axis) const { return cable_unknowns_ + k * pose_dof_ + axis; }
  int Row(int k, int i, int q) const { return (k * m_ + i) * per_cable_ + q; }
  int StaticsRow(int k, int axis) const { return sensor_rows_ + k * statics_per_pose_ + axis; }
  double WeightedStatics(int k, int axis, const internal::PlatformWrench& w) const {
    const double v = axis < 3 ? w.force_n(axis) : w.moment_n_m(axis - 3);
    return v / sigma_[static_cast<std::size_t>(StaticsRow(k, axis))];
  }
  // Gravity's wrench on the carried body at pose k (about P), its mass `mass_factor` x the given body's.
  internal::PlatformWrench Gravity(const State& s, int k, double mass_factor) const {
    internal::PlatformWrench g;
    if (!solve_gains_) return g;
    const robot::Pose& p = s.poses[static_cast<std::size_t>(k)];
    g.force_n = Vector3(0, 0, -mass_factor * options_.carried_body.mass_kg * nominal_.gravity_m_per_s2);
    g.moment_n_m = (p.rotation * options_.carried_body.center_of_mass_m).cross(g.force_n);
    return g;
  }
  static void Rotate(robot::Pose* p, int axis, double angle_rad) {
    p->rotation = Eigen::AngleAxisd(angle_rad, Vector3::Unit(axis)).toRotationMatrix() * p->rotation;
  }
  catenary::CatenarySolution<double>& WarmStart(int k, int i) {
    return warm_[static_cast<std::size_t>(k) * static_cast<std::size_t>(m_) + static_cast<std::size_t>(i)];
  }
  double Weighted(int k, int i, int q, double e) const {
    const int row = Row(k, i, q);
    return active_[static_cast<std::size_t>(row)] ? e / sigma_[static_cast<std::size_t>(row)] : 0.0;
  }
  double StraightLengthSigma(int k, int i) const {
    const CableSample& c = samples_[static_cast<std::size_t>(k)].cable[static_cast<std::size_t>(i)];
    const double ea = nominal_.AxialStiffnessN(i);
    return std::isfinite(ea) ? c.encoder_length_m * noise_.tension_n / ea : 0.0;
  }

  CableTrial Trial(const State& s, int k, int i) const {
    const std::size_t c = static_cast<std::size_t>(i);
    return {nominal_.exit_point(i) + gauge_.basis * s.offset[c], s.zero[c], s.factor[c], s.gain[c],
            s.poses[static_cast<std::size_t>(k)]};
  }

  bool Predict(const CableTrial& t, int k, int i, double e[internal::kMaxResidualsPerCable],
               internal::PlatformWrench* on_platform = nullptr) {
    return internal::PredictionError(nominal_, options_.model, i, t,
                                     samples_[static_cast<std::size_t>(k)].cable[static_cast<std::size_t>(i)],
                                     &WarmStart(k, i), e, on_platform);
  }

  // The unknowns a catenary depends on, numbered for the finite differences (the offsets are not among them):
  // slot 0-2: exit point along the gauge basis; 3: zero; 4: factor; 5-10: pose x, y, z, rotations.
  static CableTrial Perturbed(const CableTrial& t, const GaugeFrame& g, int slot, double h) {
    CableTrial p = t;
    if (slot < 3) p.exit_point_m += h * g.basis.col(slot);
    else if (slot == 3) p.encoder_zero_m += h;
    else if (slot == 4) p.axial_stiffness_factor += h;
    else if (slot < 8) p.pose.position_m(slot - 5) += h;
    else p.pose.rotation = Eigen::AngleAxisd(h, Vector3::Unit(slot - 8)).toRotationMatrix() * p.pose.rotation;
    return p;
  }

  bool Column(const CableTrial& t, int k, int i, int slot, int column, Eigen::MatrixXd* jacobian, std::string* why) {
    const double h = slot == 4 ? kFactorStep : slot >= 8 ? kAngleStepRad : kPositionStepM;
    double plus[internal::kMaxResidualsPerCable], minus[internal::kMaxResidualsPerCable];
    internal::PlatformWrench wp, wm;
    internal::PlatformWrench* const want_p = solve_gains_ ? &wp : nullptr;
    internal::PlatformWrench* const want_m = solve_gains_ ? &wm : nullptr;
    if (!Predict(Perturbed(t, gauge_, slot, h), k, i, plus, want_p) ||
        !Predict(Perturbed(t, gauge_, slot, -h), k, i, minus, want_m)) {
      *why = "pose " + std::to_string(k + 1) + ", cable " + std::to_string(i + 1) + ": no catenary near the trial";
      return false;
    }
    for (int q = 0; q < per_cable_; ++q) {
      (*jacobian)(Row(k, i, q), column) = Weighted(k, i, q, (plus[q] - minus[q]) / (2 * h));
    }
    // Every cable's wrench enters its pose's statics: a pose's column sums them.
    for (int a = 0; a < statics_per_pose_; ++a) {
      (*jacobian)(StaticsRow(k, a), column) += (WeightedStatics(k, a, wp) - WeightedStatics(k, a, wm)) / (2 * h);
    }
    return true;
  }

  const robot::RobotModel& nominal_;
  const std::vector<PoseSamples>& samples_;
  SensorNoise noise_;
  CalibrationOptions options_;
  GaugeFrame gauge_;
  int m_, k_, per_cable_, pose_dof_;
  bool solve_stiffness_;
  bool solve_offsets_;
  bool solve_gains_;
  int mass_column_ = -1;
  int cable_unknowns_ = 0;
  int sensor_rows_ = 0, statics_per_pose_ = 0;
  int rows_ = 0;
  int cable_column_[robot::kMaxCables][kCableSlots] = {};
  std::vector<std::string> names_;
  std::vector<bool> active_;
  std::vector<double> sigma_;
  std::vector<catenary::CatenarySolution<double>> warm_;
  State state_;
};

std::string CheckInput(const robot::RobotModel& nominal, const std::vector<PoseSamples>& samples,
                       const SensorNoise& noise, const CalibrationOptions& options) {
  if (samples.empty()) return "no poses";
  const bool catenary = options.model == CableModel::kElasticCatenary;
  if (catenary && !(noise.tension_n > 0 && noise.slope_rad > 0)) {
    return "sensor noise tension " + std::to_string(noise.tension_n) + " N, slope " + std::to_string(noise.slope_rad) +
           " rad: both must be > 0 (they weight the fit)";
  }
  if (!catenary && !(noise.encoder_m > 0)) {
    return "encoder noise " + std::to_string(noise.encoder_m) + " m must be > 0 (it weights the straight fit)";
  }
  if (!(noise.encoder_m >= 0) || !std::isfinite(noise.encoder_m)) return "encoder noise must be finite and >= 0";
  if (catenary && options.solve_gauge_gains) {
    const double mass = options.carried_body.mass_kg;
    if (!(mass > 0) || !std::isfinite(mass)) {
      return "carried mass " + std::to_string(mass) + " kg must be > 0 to solve for the gauges' gains (the statics)";
    }
    if (!(options.statics_force_sigma_n > 0) || !(options.statics_moment_sigma_n_m > 0) ||
        !std::isfinite(options.statics_force_sigma_n) || !std::isfinite(options.statics_moment_sigma_n_m)) {
      return "statics sigmas " + std::to_string(options.statics_force_sigma_n) + " N, " +
             std::to_string(options.statics_moment_sigma_n_m) + " N m: both must be finite and > 0";
    }
  }
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const PoseSamples& s = samples[k];
    const std::string where = "pose " + std::to_string(k + 1);
    if (s.cable_count != nominal.cable_count) {
      return where + ": " + std::to_string(s.cable_count) + " cables, the robot has " +
             std::to_string(nominal.cable_count);
    }
    if (!s.commanded.position_m.allFinite() || !s.commanded.rotation.allFinite()) return where + ": pose not finite";
    for (int i = 0; i < s.cable_count; ++i) {
      const CableSample& c = s.cable[static_cast<std::size_t>(i)];
      const std::string cable = where + ", cable " + std::to_string(i + 1) + ": ";
      if (!(c.encoder_length_m > 0) || !std::isfinite(c.encoder_length_m)) {
        return cable + "encoder length " + std::to_string(c.encoder_length_m) + " m must be > 0";
      }
      if (!(c.tension_n > 0) || !std::isfinite(c.tension_n)) {
        return cable + "tension " + std::to_string(c.tension_n) + " N must be > 0 (a slack cable tells nothing)";
      }
      if (!std::isfinite(c.slope_rad)) return cable + "slope not finite";
    }
  }
  return "";
}

}  // namespace

bool CableInformation(const robot::RobotModel& nominal, const PoseSamples& hold, const SensorNoise& noise,
                      const CalibrationOptions& options, Eigen::MatrixXd* information, std::vector<std::string>* names,
                      std::string* error) {
  const std::vector<PoseSamples> one{hold};
  if (std::string bad = CheckInput(nominal, one, noise, options); !bad.empty()) {
    *error = bad;
    return false;
  }
  Fit fit(nominal, one, noise, options);
  Eigen::VectorXd r;
  Eigen::MatrixXd j;
  if (!fit.SetWeights(error) || !fit.Linearize(fit.state(), &r, &j, error)) return false;
  const int c = fit.cable_unknowns();
  const Eigen::MatrixXd jc = j.leftCols(c), jp = j.rightCols(j.cols() - c);
  // The pose's block by a pseudo-inverse: a hold that cannot fix its pose gives no information on it.
  const Eigen::MatrixXd projected = jp.completeOrthogonalDecomposition().solve(jc);
  *information = jc.transpose() * jc - (jc.transpose() * jp) * projected;
  if (names != nullptr) names->assign(fit.names().begin(), fit.names().begin() + c);
  return true;
}

CalibrationResult Calibrate(const robot::RobotModel& nominal, const std::vector<PoseSamples>& samples,
                            const SensorNoise& noise, const CalibrationOptions& options) {
  CalibrationResult result;
  if (std::string bad = CheckInput(nominal, samples, noise, options); !bad.empty()) {
    result.status = Status::kBadInput;
    result.message = bad;
    return result;
  }
  Fit fit(nominal, samples, noise, options);
  const int measurements = fit.active_rows();
  if (measurements <= fit.unknowns()) {
    result.status = Status::kIllPosed;
    result.message = std::to_string(measurements) + " measurements for " + std::to_string(fit.unknowns()) +
                     " unknowns (" + std::to_string(fit.cable_unknowns()) + " of the cables, " +
                     std::to_string(fit.unknowns() - fit.cable_unknowns()) + " of " + std::to_string(samples.size()) +
                     " poses): hold at more poses";
    return result;
  }
  std::string why;
  if (!fit.SetWeights(&why)) {
    result.status = Status::kBadInput;
    result.message = "at the robot file's values: " + why;
    return result;
  }
  // Observability at the start: a direction the poses cannot see is refused before any iteration.
  {
    Eigen::VectorXd r;
    Eigen::MatrixXd j;
    if (!fit.Linearize(fit.state(), &r, &j, &why)) {
      result.status = Status::kBadInput;
      result.message = why;
      return result;
    }
    const std::string unseen = internal::UnseenDirection(j, fit.names(), options.min_singular_value_ratio);
    if (!unseen.empty()) {
      result.status = Status::kIllPosed;
      result.message = unseen;
      return result;
    }
  }
  Status s = fit.Solve(&result.iterations, &why);
  Outlier outlier;
  while (s == Status::kOk && static_cast<int>(result.outliers.size()) < options.max_outliers &&
         fit.RemoveWorstOutlier(&outlier)) {
    result.outliers.push_back(outlier);
    s = fit.Solve(&result.iterations, &why);
  }
  result.status = s;
  result.message = s == Status::kOk ? "" : why;
  result.parameters = fit.Parameters();
  result.carried_mass_factor = fit.state().mass_factor;
  result.poses = fit.state().poses;
  Eigen::VectorXd r;
  Eigen::MatrixXd j;
  if (s == Status::kOk && fit.Linearize(fit.state(), &r, &j, &why)) {
    result.chi_square = r.squaredNorm();
    result.degrees_of_freedom = fit.active_rows() - fit.unknowns();
    int columns[robot::kMaxCables][kCableSlots];
    for (int i = 0; i < nominal.cable_count; ++i) {
      for (int slot = 0; slot < kCableSlots; ++slot) columns[i][slot] = fit.CableColumn(i, slot);
    }
    result.identifiability = internal::Analyse(j, fit.names(), fit.cable_unknowns(), nominal.cable_count, columns,
                                               fit.gauge().basis, fit.mass_column());
  }
  return result;
}

}  // namespace cdpr::calibration
