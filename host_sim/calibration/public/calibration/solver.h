// Self-calibration of a CDPR from its own sensors: per cable the exit point, the encoder's zero and EA0, the
// platform's poses as nuisance parameters, by Levenberg-Marquardt on the exact elastic catenary
// (host_sim/catenary). Each held pose gives per cable two residuals, the measured minus the predicted
// tension and slope at A, each divided by its sensor's noise; the prediction is the catenary of unstrained
// length (encoder length - zero) between the exit point and the pose's attachment point, with EA0 x factor.
// By default the carried mass is not used: the poses are free, so a mass error biases nothing. With the
// gauges' gains as unknowns (CalibrationOptions::solve_gauge_gains) each pose also gives the platform's
// statics, the predicted catenaries' wrench plus gravity's, which must vanish at rest: they fix each
// tension's scale, which the gauges alone cannot (a gain and EA0 change the tensions alike); the carried
// mass is then an unknown too (a factor on the given body's), so its error still biases nothing. The same engine fits
// straight elastic cables (what the literature assumes): one residual per cable, the chord minus the encoder
// length stretched by the measured tension, (L - e)(1 + T / EA).
//
// Before iterating, the pose set is checked: enough measurements for the unknowns, and no direction of the
// unknowns that the data cannot see (smallest singular value of the column-normalised Jacobian); an
// ill-posed set is refused with the parameters of its unseen direction. After convergence the largest
// residual beyond outlier_threshold_sigma is dropped, named, and the fit repeated.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "calibration/gauge.h"
#include "calibration/measurements.h"
#include "robot/robot_model.h"

namespace cdpr::calibration {

enum class Status { kOk, kBadInput, kIllPosed, kNotConverged };
const char* Name(Status s);

struct CalibrationOptions {
  CableModel model = CableModel::kElasticCatenary;
  int max_iterations = 100;
  // A residual beyond this many sigmas is a gross outlier: with ~1000 Gaussian residuals, |r| > 5 happens by
  // chance with probability 6e-4 per fit.
  double outlier_threshold_sigma = 5.0;
  int max_outliers = 10;
  // Refused below this ratio of the smallest to the largest singular value of the column-normalised Jacobian:
  // two orders above the central differences' relative error (~1e-10), far below any well-posed set (CoGiRo's
  // observability poses: ~1e-4).
  double min_singular_value_ratio = 1e-8;
  // Per cable, the tension gauge's offset and the slope sensor's offset as unknowns too (the elastic-catenary
  // fit only). A gauge's gain error is not one of them: the tension scales with EA0, so a gain and the EA0
  // factor change the tensions alike and only the slopes' sag (~16 urad per % of gain on CoGiRo) tells them
  // apart; without solve_gauge_gains the fit reports EA0 x (1 + gain error).
  bool solve_sensor_offsets = false;
  // Per cable, the tension gauge's gain error as an unknown, with the platform's statics at every pose (6
  // residuals, 3 for a point mass) and the carried mass's factor as one more unknown (the elastic-catenary
  // fit only). The statics hold to the plant's rest: their sigmas are the residual wrench a hold's mean
  // leaves (its platform still swinging, the quasi-static cables' error), far below what the tensions'
  // noise puts through them (~8 x 0.6 N per 1 s hold).
  bool solve_gauge_gains = false;
  robot::MassProperties carried_body;  // what the cables carry at the holds (solve_gauge_gains): mass > 0
  double statics_force_sigma_n = 0.1;
  double statics_moment_sigma_n_m = 0.1;
  // EA0's factor per cable as an unknown (robots with a finite EA0). Off where EA0 is an assumption the data
  // cannot test (the camera robot: 0.3 mm of stretch on 100 m at 300 N with EA0 = 1e8 N).
  bool solve_axial_stiffness = true;
};

struct Correlation {
  std::string first, second;
  double coefficient = 0;
};

struct Identifiability {
  std::vector<double> singular_values;  // of the column-normalised weighted Jacobian, largest first
  double condition_number = 0;
  // One sigma of each parameter from the noise model ((J^T J)^-1); 0 where the gauge fixes it.
  std::array<robot::Vector3, robot::kMaxCables> exit_point_sigma_m{};
  std::array<double, robot::kMaxCables> encoder_zero_sigma_m{};
  std::array<double, robot::kMaxCables> axial_stiffness_factor_sigma{};
  std::array<double, robot::kMaxCables> tension_offset_sigma_n{};  // 0 when not solved for
  std::array<double, robot::kMaxCables> slope_offset_sigma_rad{};
  std::array<double, robot::kMaxCables> tension_gain_sigma{};  // 0 when not solved for
  double carried_mass_factor_sigma = 0;                        // 0 when not solved for
  std::vector<Correlation> largest_correlations;  // among the cable parameters, largest |coefficient| first
};

struct Outlier {
  int pose = 0;          // 1-based
  int cable = 0;         // 1-based
  std::string quantity;  // "tension", "slope" or "length"
  double normalized_residual = 0;
  std::string Describe() const;
};

struct CalibrationResult {
  Status status = Status::kBadInput;
  std::string message;
  CalibrationParameters parameters;  // in the gauge frame (gauge.h)
  double carried_mass_factor = 1;    // the carried mass over CalibrationOptions::carried_body's (gains solved)
  std::vector<robot::Pose> poses;
  Identifiability identifiability;
  std::vector<Outlier> outliers;
  int iterations = 0;
  double chi_square = 0;
  int degrees_of_freedom = 0;
};

CalibrationResult Calibrate(const robot::RobotModel& nominal, const std::vector<PoseSamples>& samples,
                            const SensorNoise& noise, const CalibrationOptions& options = {});

// What one hold tells about the cable unknowns: the Fisher information J_c^T J_c - J_c^T J_p (J_p^T J_p)^-1
// J_p^T J_c of its weighted Jacobian at the robot file's values, its pose eliminated (the Schur complement: a
// pose is a nuisance parameter of its own hold only). The information of a pose set is the sum over its holds,
// and its inverse the covariance Calibrate predicts, so a pose set can be judged before any hold is made
// (pose_selection.h). `names` (optional): the unknowns, in the matrix's order. false with `error` when the
// catenary has no solution there.
bool CableInformation(const robot::RobotModel& nominal, const PoseSamples& hold, const SensorNoise& noise,
                      const CalibrationOptions& options, Eigen::MatrixXd* information, std::vector<std::string>* names,
                      std::string* error);

// The robot file a calibration implies: the exit points and each cable's EA0 factor replaced.
robot::RobotModel CalibratedRobot(const robot::RobotModel& nominal, const CalibrationParameters& p);

}  // namespace cdpr::calibration
