// Speed of the host physics, side by side: exact catenary forward and inverse (cold and warm start), the
// firmware's closed form (31) at order 3 for the same cable, and forward statics of CoGiRo (warm).
// Goals: inverse catenary <= 1 us warm; forward statics <= 200 us warm.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>

#include "cable/catenary.h"
#include "catenary/catenary.h"
#include "robot/inverse_kinematics.h"
#include "statics/forward_statics.h"

namespace {

using cdpr::catenary::CatenarySolution;

// A CoGiRo cable (E A0 = 35 GPa x 8.2051e-6 m^2, w = 0.62784 N/m) from an exit point to the platform near the
// workspace centre: 9 m span, 4.4 m drop, 1500 N horizontal force.
constexpr double kSpan = 9.0, kHeight = -4.4, kH = 1500.0, kW = 0.62784, kEa = 35e9 * 8.2051e-6;
const cdpr::catenary::CableProperties<double> kCable{kW, kEa};

// The benchmarks' fixed cable has a solution; if that ever changes they must stop, not time a failure.
void Require(cdpr::catenary::Status s, const char* what) {
  if (s != cdpr::catenary::Status::kOk) {
    std::fprintf(stderr, "physics_benchmark: %s: %s\n", what, cdpr::catenary::Name(s));
    std::exit(1);
  }
}

double ReferenceLength() {
  CatenarySolution<double> s;
  Require(cdpr::catenary::SolveInverse<double>({kSpan, kHeight}, kH, kCable, nullptr, &s), "reference length");
  return s.unstrained_length_m;
}

// The end point moves by a tenth of a millimetre per call, as between two control cycles.
double Jitter(int64_t i) { return 1e-4 * static_cast<double>(i % 16); }

void BM_CatenaryInverseCold(benchmark::State& state) {
  int64_t i = 0;
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): the benchmark loop idiom
    CatenarySolution<double> s;
    benchmark::DoNotOptimize(
        cdpr::catenary::SolveInverse<double>({kSpan + Jitter(i++), kHeight}, kH, kCable, nullptr, &s));
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_CatenaryInverseCold);

void BM_CatenaryInverseWarm(benchmark::State& state) {
  CatenarySolution<double> prev;
  Require(cdpr::catenary::SolveInverse<double>({kSpan, kHeight}, kH, kCable, nullptr, &prev), "warm start");
  int64_t i = 0;
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): the benchmark loop idiom
    CatenarySolution<double> s;
    benchmark::DoNotOptimize(
        cdpr::catenary::SolveInverse<double>({kSpan + Jitter(i++), kHeight}, kH, kCable, &prev, &s));
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_CatenaryInverseWarm);

void BM_CatenaryForwardCold(benchmark::State& state) {
  const double l0 = ReferenceLength();
  int64_t i = 0;
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): the benchmark loop idiom
    CatenarySolution<double> s;
    benchmark::DoNotOptimize(
        cdpr::catenary::SolveForward<double>({kSpan + Jitter(i++), kHeight}, l0, kCable, nullptr, &s));
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_CatenaryForwardCold);

void BM_CatenaryForwardWarm(benchmark::State& state) {
  const double l0 = ReferenceLength();
  CatenarySolution<double> prev;
  Require(cdpr::catenary::SolveForward<double>({kSpan, kHeight}, l0, kCable, nullptr, &prev), "warm start");
  int64_t i = 0;
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): the benchmark loop idiom
    CatenarySolution<double> s;
    benchmark::DoNotOptimize(
        cdpr::catenary::SolveForward<double>({kSpan + Jitter(i++), kHeight}, l0, kCable, &prev, &s));
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_CatenaryForwardWarm);

// The firmware's closed form, same cable and H: the time ratio to BM_CatenaryInverseWarm / Cold is the
// figure the issue asks for.
void BM_FirmwareClosedFormOrder3(benchmark::State& state) {
  int64_t i = 0;
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): the benchmark loop idiom
    cdpr::cable::CableEvaluation<double> e;
    benchmark::DoNotOptimize(cdpr::cable::Evaluate<double>(kH, {kSpan + Jitter(i++), kHeight}, {kW, kEa},
                                                           cdpr::cable::SeriesOrder::kThirdOrder, &e));
    benchmark::DoNotOptimize(e);
  }
}
BENCHMARK(BM_FirmwareClosedFormOrder3);

// Forward statics of CoGiRo near the workspace centre, 500 kg, warm-started from the previous equilibrium
// while one cable length changes by 0.1 mm per call.
void BM_ForwardStaticsCogiroWarm(benchmark::State& state) {
  cdpr::robot::RobotModel m;
  std::string error;
  if (cdpr::robot::LoadRobotModel(cdpr::robot::SharedDataPath("cogiro.json"), &m, &error) != cdpr::robot::Status::kOk) {
    state.SkipWithError(error.c_str());
    return;
  }
  const cdpr::robot::Pose pose{cdpr::robot::Vector3(0.5, -0.5, 1.0), cdpr::robot::Matrix3::Identity()};
  cdpr::robot::CableGeometries g;
  if (cdpr::robot::InverseKinematics(m, pose, &g) != cdpr::robot::Status::kOk) {
    state.SkipWithError("inverse kinematics failed at the benchmark pose");
    return;
  }
  cdpr::robot::CableVector l0(m.cable_count);
  for (int i = 0; i < m.cable_count; ++i) l0(i) = g[i].chord_m * (1 - 8e-3);  // stretched by ~2 kN each
  cdpr::robot::MassProperties body;
  body.mass_kg = 500;
  cdpr::statics::Equilibrium eq;
  if (cdpr::statics::SolveForwardStatics(m, l0, body, pose, nullptr, &eq, &error) != cdpr::statics::Status::kOk) {
    state.SkipWithError(error.c_str());
    return;
  }
  int64_t i = 0;
  int64_t iterations = 0;
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): the benchmark loop idiom
    cdpr::robot::CableVector l = l0;
    l(0) += Jitter(i++);
    cdpr::statics::Equilibrium next;
    benchmark::DoNotOptimize(cdpr::statics::SolveForwardStatics(m, l, body, pose, &eq, &next));
    iterations += next.iterations;
    benchmark::DoNotOptimize(next);
  }
  state.counters["newton_iterations"] =
      benchmark::Counter(static_cast<double>(iterations), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_ForwardStaticsCogiroWarm)->Unit(benchmark::kMicrosecond);

void BM_ForwardStaticsCogiroCold(benchmark::State& state) {
  cdpr::robot::RobotModel m;
  std::string error;
  if (cdpr::robot::LoadRobotModel(cdpr::robot::SharedDataPath("cogiro.json"), &m, &error) != cdpr::robot::Status::kOk) {
    state.SkipWithError(error.c_str());
    return;
  }
  const cdpr::robot::Pose pose{cdpr::robot::Vector3(0.5, -0.5, 1.0), cdpr::robot::Matrix3::Identity()};
  cdpr::robot::CableGeometries g;
  if (cdpr::robot::InverseKinematics(m, pose, &g) != cdpr::robot::Status::kOk) {
    state.SkipWithError("inverse kinematics failed at the benchmark pose");
    return;
  }
  cdpr::robot::CableVector l0(m.cable_count);
  for (int i = 0; i < m.cable_count; ++i) l0(i) = g[i].chord_m * (1 - 8e-3);
  cdpr::robot::MassProperties body;
  body.mass_kg = 500;
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): the benchmark loop idiom
    cdpr::statics::Equilibrium eq;
    benchmark::DoNotOptimize(cdpr::statics::SolveForwardStatics(m, l0, body, pose, nullptr, &eq));
    benchmark::DoNotOptimize(eq);
  }
}
BENCHMARK(BM_ForwardStaticsCogiroCold)->Unit(benchmark::kMicrosecond);

}  // namespace
