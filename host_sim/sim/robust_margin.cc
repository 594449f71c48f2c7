#include "sim/robust_margin.h"

#include <cstdio>
#include <vector>

namespace cdpr::sim {
namespace {

struct Corner {
  robot::RobotModel plant;
  double mass_factor = 1;
  std::string name;
};

std::string Factor(double f) {
  char text[32];
  std::snprintf(text, sizeof text, "x%.3g", f);
  return text;
}

// The cables' EA0 patterns at the corners of [lo, hi]^m that matter most for a loop gain: all at one end, and
// one cable against all the others (the null space's modes weigh a few cables most).
std::vector<std::pair<std::vector<double>, std::string>> StiffnessPatterns(int m, double lo, double hi) {
  std::vector<std::pair<std::vector<double>, std::string>> patterns;
  patterns.push_back({std::vector<double>(static_cast<std::size_t>(m), lo), "every EA0 " + Factor(lo)});
  if (hi != lo) {
    patterns.push_back({std::vector<double>(static_cast<std::size_t>(m), hi), "every EA0 " + Factor(hi)});
    for (int i = 0; i < m; ++i) {
      for (const auto& [alone, others] : {std::pair<double, double>{hi, lo}, std::pair<double, double>{lo, hi}}) {
        std::vector<double> f(static_cast<std::size_t>(m), others);
        f[static_cast<std::size_t>(i)] = alone;
        patterns.push_back(
            {f, "cable " + std::to_string(i + 1) + " EA0 " + Factor(alone) + ", the others " + Factor(others)});
      }
    }
  }
  return patterns;
}

}  // namespace

bool ComputeRobustFeedbackMargin(const robot::RobotModel& model, const robot::MassProperties& body,
                                 const coordinator::PosePlan& plan, const FeedbackLoopParameters& p,
                                 const ToleranceEnvelope& envelope, RobustMargin* out, std::string* error) {
  const int m = model.cable_count;
  const ToleranceRange& ea = envelope.axial_stiffness_factor;
  const ToleranceRange& mass = envelope.mass_factor;
  std::vector<Corner> corners;
  corners.push_back({model, 1.0, "the nominal point"});
  const std::vector<double> masses =
      mass.min == mass.max ? std::vector<double>{mass.min} : std::vector<double>{mass.min, mass.max};
  for (const auto& [factors, name] : StiffnessPatterns(m, ea.min, ea.max)) {
    for (const double mf : masses) {
      Corner c{model, mf, name + ", mass " + Factor(mf)};
      for (int i = 0; i < m; ++i) c.plant.axial_stiffness_factor(i) = factors[static_cast<std::size_t>(i)];
      corners.push_back(c);
    }
  }
  out->corners = 0;
  for (const Corner& c : corners) {
    robot::MassProperties plant_body = body;
    plant_body.mass_kg *= c.mass_factor;
    FeedbackMargin margin;
    if (!ComputeFeedbackMargin(model, c.plant, plant_body, plan, p, &margin, error)) {
      *error = "robust feedback margin at " + c.name + ": " + *error;
      return false;
    }
    if (out->corners == 0 || margin.least_damping_ratio < out->worst.least_damping_ratio) {
      out->worst = margin;
      out->corner = c.name;
    }
    ++out->corners;
  }
  return true;
}

}  // namespace cdpr::sim
