// cdpr._core.tension: the tension distributions of host_sim/tension on the problem of carrying a mass at a
// pose, each result with its own check (tension/check.h: residuals and bounds recomputed from tbx alone).
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <cmath>
#include <string>

#include "bindings.h"
#include "model_compare/model_comparison.h"
#include "tension/catenary_distribution.h"
#include "tension/check.h"
#include "tension/linearized_distribution.h"
#include "tension/problem.h"

namespace cdpr::python {
namespace {

namespace py = pybind11;
using namespace cdpr::tension;

// The methods by the names cdpr.tension.METHODS lists; the cable model each result is checked against.
struct Method {
  const char* name;
  CableModel checked_with;
};
constexpr Method kMethods[] = {
    {"polygon_centroid", CableModel::kLinearized},  // (a), papers/000 [20]
    {"polygon_min_norm", CableModel::kLinearized},  // (a), least ||tbx||
    {"liu_qiu", CableModel::kCatenary},             // (b), papers/001 Section 3
    {"newton", CableModel::kCatenary},              // (c)
    {"straight_line", CableModel::kCatenary},       // papers/001's massless T^s
};

Status Run(const std::string& method, const TensionProblem& problem, const IterationOptions& options, Distribution* d) {
  if (method == "polygon_centroid") return DistributeLinearized(problem, PolygonObjective::kCentroid, d);
  if (method == "polygon_min_norm") return DistributeLinearized(problem, PolygonObjective::kMinimumNorm, d);
  if (method == "liu_qiu") return DistributeLiuQiu(problem, options, d);
  if (method == "newton") return DistributeNewton(problem, options, d);
  return DistributeStraightLine(problem, d);
}

py::dict Distribute(const robot::RobotModel& model, const robot::Vector3& position, const robot::Matrix3& rotation,
                    double mass_kg, const std::string& method, const std::string& inner, double tolerance_n,
                    int max_iterations, double weight_per_length, double tension_min, double tension_max) {
  const Method* chosen = nullptr;
  for (const Method& m : kMethods) {
    if (method == m.name) chosen = &m;
  }
  if (chosen == nullptr) throw py::value_error("method '" + method + "' is not one of cdpr.tension.METHODS");
  if (inner != "variance" && inner != "literal") {
    throw py::value_error("inner '" + inner + "': want 'variance' or 'literal'");
  }
  py::dict result;
  TensionProblem problem;
  std::string error;
  const Status made = MakeProblem(model, robot::Pose{position, rotation}, model_compare::BodyWithMass(model, mass_kg),
                                  &problem, &error);
  if (made != Status::kOk) {
    result["status"] = Name(made);
    result["message"] = error;
    return result;
  }
  // NaN: keep the robot's value (problem.h: the weight and the bounds may be overwritten after MakeProblem).
  if (!std::isnan(weight_per_length)) problem.weight_per_length_n_per_m = weight_per_length;
  if (!std::isnan(tension_min)) problem.tension_min_n = tension_min;
  if (!std::isnan(tension_max)) problem.tension_max_n = tension_max;
  IterationOptions options;
  options.inner = inner == "variance" ? InnerSolve::kMinimumVariance : InnerSolve::kMinimumNormThenOptimize;
  options.tolerance_n = tolerance_n;
  options.max_iterations = max_iterations;
  Distribution d;
  Status s;
  DistributionCheck check;
  {
    py::gil_scoped_release release;
    s = Run(method, problem, options, &d);
    check = CheckDistribution(problem, chosen->checked_with, d.horizontal_force_n);
  }
  result["status"] = Name(s);
  result["message"] = d.message;
  result["horizontal_force"] = Eigen::VectorXd(d.horizontal_force_n);
  result["vertical_force_b"] = Eigen::VectorXd(d.vertical_force_b_n);
  result["tension_b"] = Eigen::VectorXd(d.tension_b_n);
  result["iterations"] = d.iterations;
  result["inner_solves"] = d.inner_solves;
  result["last_step"] = d.last_step_n;
  py::list violated;
  for (int i = 0; i < d.violated_count; ++i) {
    const ViolatedBound& v = d.violated[static_cast<std::size_t>(i)];
    violated.append(py::make_tuple(v.cable, v.upper ? "max" : "min", v.excess_n));
  }
  result["violated"] = violated;
  py::dict c;
  c["model"] = chosen->checked_with == CableModel::kLinearized ? "linearized" : "catenary";
  c["force_residual"] = check.force_residual_n;
  c["moment_residual"] = check.moment_residual_n_m;
  c["largest_bound_excess"] = check.largest_bound_excess_n;
  c["violated_count"] = check.violated_count;
  c["max_tension"] = check.max_tension_n;
  result["check"] = c;
  return result;
}

}  // namespace

void RegisterTension(py::module_& m) {
  py::list names;
  for (const Method& method : kMethods) names.append(method.name);
  m.attr("METHODS") = py::tuple(names);
  m.attr("DEFAULT_TOLERANCE") = IterationOptions{}.tolerance_n;  // N, alpha of papers/001 step 5
  m.attr("DEFAULT_MAX_ITERATIONS") = IterationOptions{}.max_iterations;
  m.def("distribute", &Distribute, py::arg("robot"), py::arg("position"), py::arg("rotation"), py::arg("mass"),
        py::arg("method"), py::arg("inner"), py::arg("tolerance"), py::arg("max_iterations"),
        py::arg("weight_per_length"), py::arg("tension_min"), py::arg("tension_max"));
}

}  // namespace cdpr::python
