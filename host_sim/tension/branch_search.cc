// Which equilibrium (b) and (c) return: continuation in the cable weight from the straight-line solution, or
// one direct run labelled against it (tension/catenary_distribution.h, BranchSearch).
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "catenary_solve.h"
#include "tension/catenary_distribution.h"
#include "tension/check.h"
#include "violation_message.h"

namespace cdpr::tension {
namespace {

constexpr double kFirstFraction = 1.0 / 16;  // the first stage's weight: near the straight-line limit
constexpr double kLargestFraction = 1.0 / 8;
constexpr double kSmallestFraction = 1.0 / 4096;
// Along a branch, H changes smoothly with the weight; a larger change in one stage is a jump to another
// equilibrium (or a fold), and the stage is retried with half the weight step.
constexpr double kLargestRelativeJump = 0.1;
// Two results are the same equilibrium within the methods' tolerances (1e-7 N on H of order 1e3 N).
constexpr double kSameEquilibrium = 1e-6;

double LargestEntry(const CableVector& v) { return v.cwiseAbs().maxCoeff(); }

Status Continue(const TensionProblem& p, const IterationOptions& options, SolveFrom solve, Distribution* out) {
  Distribution& d = *out;
  d = Distribution{};
  if ((d.status = ValidateCatenaryProblem(p, &d.message)) != Status::kOk) return d.status;
  TensionProblem stage = p;
  CableVector h;
  bool have_stage = false;
  double done = 0, step = kFirstFraction;  // fractions of the weight: sums of powers of 2, exact in binary
  int iterations = 0, inner_solves = 0, steps = 0;
  Distribution trial;
  while (done < 1) {
    const double next = std::min(1.0, done + step);
    stage.weight_per_length_n_per_m = p.weight_per_length_n_per_m * next;
    const Status s = solve(stage, options, have_stage ? &h : nullptr, &trial);
    iterations += trial.iterations;
    inner_solves += trial.inner_solves;
    const bool continuous = s == Status::kOk && (!have_stage || LargestEntry(trial.horizontal_force_n - h) <=
                                                                    kLargestRelativeJump * LargestEntry(h));
    if (continuous) {
      done = next;
      h = trial.horizontal_force_n;
      have_stage = true;
      ++steps;
      step = std::min(2 * step, kLargestFraction);
      continue;
    }
    if (step > kSmallestFraction) {
      step /= 2;
      continue;
    }
    d = trial;
    d.iterations = iterations;
    d.inner_solves = inner_solves;
    d.continuation_steps = steps;
    d.status = s == Status::kOk ? Status::kNotConverged : s;
    d.message = "continuation from the straight-line solution stops at " + Num(100 * next) +
                " % of the cable weight: " +
                (s == Status::kOk ? "H jumps by " + Num(LargestEntry(trial.horizontal_force_n - h)) +
                                        " N in a step of " + Num(100 * step) + " % (a fold of the branch)"
                                  : trial.message);
    return d.status;
  }
  d = trial;
  d.iterations = iterations;
  d.inner_solves = inner_solves;
  d.continuation_steps = steps;
  d.branch = Branch::kContinuedFromStraightLine;
  return d.status;
}

}  // namespace

Status DistributeOnBranch(const TensionProblem& p, const IterationOptions& options, SolveFrom solve,
                          Distribution* out) {
  if (options.branch == BranchSearch::kContinueFromStraightLine) return Continue(p, options, solve, out);
  const Status s = solve(p, options, nullptr, out);
  if (s != Status::kOk) return s;
  // The reference: (c)'s continuation, the most robust way to the main branch, with the same objective.
  Distribution main;
  IterationOptions reference = options;
  reference.branch = BranchSearch::kContinueFromStraightLine;
  reference.trace = nullptr;  // the trace stays that of the run being labelled
  if (Continue(p, reference, &NewtonFrom, &main) != Status::kOk) {
    out->branch = Branch::kUnchecked;
    return s;
  }
  const double gap = LargestEntry(out->horizontal_force_n - main.horizontal_force_n);
  out->branch = gap <= kSameEquilibrium * LargestEntry(main.horizontal_force_n) ? Branch::kContinuedFromStraightLine
                                                                                : Branch::kSecondary;
  return s;
}

int FindEquilibria(const TensionProblem& p, const IterationOptions& options, int start_count, Distribution* out,
                   int capacity) {
  if (capacity < 1) return 0;
  IterationOptions o = options;
  o.branch = BranchSearch::kContinueFromStraightLine;
  o.trace = nullptr;
  if (Continue(p, o, &NewtonFrom, &out[0]) != Status::kOk) return 0;
  int found = 1;
  const CableVector& main = out[0].horizontal_force_n;
  std::uint32_t state = 0x9e3779b9u;  // xorshift32: a fixed, portable sequence of starts
  const auto uniform = [&state]() {
    state ^= state << 13;
    state ^= state >> 17;
    state ^= state << 5;
    return static_cast<double>(state) / 4294967296.0;
  };
  Distribution trial;
  for (int k = 0; k < start_count && found < capacity; ++k) {
    CableVector start = main;
    for (int i = 0; i < p.cable_count; ++i) start(i) *= std::exp2(6 * uniform() - 3);
    if (NewtonFrom(p, o, &start, &trial) != Status::kOk) continue;
    if (!Passes(CheckDistribution(p, CableModel::kCatenary, trial.horizontal_force_n), 1e-6)) continue;
    bool known = false;
    for (int j = 0; j < found && !known; ++j) {
      known = LargestEntry(trial.horizontal_force_n - out[j].horizontal_force_n) <=
              kSameEquilibrium * LargestEntry(out[j].horizontal_force_n);
    }
    if (known) continue;
    trial.branch = Branch::kSecondary;
    out[found++] = trial;
  }
  return found;
}

}  // namespace cdpr::tension
