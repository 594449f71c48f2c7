// Tension distribution per pose, side by side: (a) feasible-polygon centroid of the linearized model (20),
// (b) Liu & Qiu's fixed-point iteration, (c) Newton, on CoGiRo's 12 table1_static_poses_com_m (210 kg), the
// argument being the pose index; and the camera robot at the start of its line. The problem (inverse
// kinematics and wrench) is built once outside the timed loop. Goal: (a) <= 10 us for 8 cables.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "robot/robot_model.h"
#include "tension/catenary_distribution.h"
#include "tension/linearized_distribution.h"
#include "tension/position_list.h"

namespace cdpr::tension {
namespace {

const robot::RobotModel& Robot(const std::string& name) {
  static robot::RobotModel cogiro, camera;
  static bool loaded = false;
  if (!loaded) {
    std::string error;
    for (auto [file, model] : {std::pair{"cogiro.json", &cogiro}, std::pair{"camera_robot.json", &camera}}) {
      if (robot::LoadRobotModel(robot::SharedDataPath(file), model, &error) != robot::Status::kOk) {
        std::fprintf(stderr, "tension_benchmark: %s: %s\n", file, error.c_str());
        std::exit(1);
      }
    }
    loaded = true;
  }
  return name == "cogiro" ? cogiro : camera;
}

bool CogiroProblem(benchmark::State& state, TensionProblem* p) {
  std::vector<robot::Vector3> poses;
  std::string error;
  if (!ReadPositionList(robot::SharedDataPath("cogiro.json"), "table1_static_poses_com_m", &poses, &error) ||
      ProblemAtCenterOfMass(Robot("cogiro"), poses.at(static_cast<std::size_t>(state.range(0))), 210.0, p, &error) !=
          Status::kOk) {
    state.SkipWithError(error.c_str());
    return false;
  }
  return true;
}

void Report(benchmark::State& state, const Distribution& d) {
  if (d.status != Status::kOk) state.SkipWithError(d.message.c_str());
  state.counters["iterations"] = d.iterations;
}

void BM_A_PolygonCentroid_Cogiro(benchmark::State& state) {
  TensionProblem p;
  if (!CogiroProblem(state, &p)) return;
  Distribution d;
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): the benchmark loop idiom
    (void)DistributeLinearized(p, PolygonObjective::kCentroid, &d);  // d.status, which Report checks after the loop
    benchmark::DoNotOptimize(d.horizontal_force_n.data());
  }
  Report(state, d);
}

void BM_A_PolygonMinimumNorm_Cogiro(benchmark::State& state) {
  TensionProblem p;
  if (!CogiroProblem(state, &p)) return;
  Distribution d;
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): the benchmark loop idiom
    (void)DistributeLinearized(p, PolygonObjective::kMinimumNorm, &d);  // d.status, which Report checks after the loop
    benchmark::DoNotOptimize(d.horizontal_force_n.data());
  }
  Report(state, d);
}

void BM_B_LiuQiu_Cogiro(benchmark::State& state) {
  TensionProblem p;
  if (!CogiroProblem(state, &p)) return;
  Distribution d;
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): the benchmark loop idiom
    (void)DistributeLiuQiu(p, IterationOptions{}, &d);  // d.status, which Report checks after the loop
    benchmark::DoNotOptimize(d.horizontal_force_n.data());
  }
  Report(state, d);
}

void BM_C_Newton_Cogiro(benchmark::State& state) {
  TensionProblem p;
  if (!CogiroProblem(state, &p)) return;
  Distribution d;
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): the benchmark loop idiom
    (void)DistributeNewton(p, IterationOptions{}, &d);  // d.status, which Report checks after the loop
    benchmark::DoNotOptimize(d.horizontal_force_n.data());
  }
  Report(state, d);
}

void CameraCase(benchmark::State& state, int method) {
  TensionProblem p;
  std::string error;
  if (ProblemAtCenterOfMass(Robot("camera"), robot::Vector3(25, 25, 5), 50.0, &p, &error) != Status::kOk) {
    state.SkipWithError(error.c_str());
    return;
  }
  Distribution d;
  // 3, 4: (b), (c) run once from the straight line (BranchSearch::kDirect), the baseline of the continuation
  // that 1, 2 run by default (and, for 4, the labelling continuation it also runs).
  IterationOptions direct;
  direct.branch = BranchSearch::kDirect;
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): the benchmark loop idiom
    // Each status is d.status, which Report checks after the loop.
    if (method == 0) (void)DistributeLinearized(p, PolygonObjective::kCentroid, &d);
    if (method == 1) (void)DistributeLiuQiu(p, IterationOptions{}, &d);
    if (method == 2) (void)DistributeNewton(p, IterationOptions{}, &d);
    if (method == 3) (void)DistributeLiuQiu(p, direct, &d);
    if (method == 4) (void)DistributeNewton(p, direct, &d);
    benchmark::DoNotOptimize(d.horizontal_force_n.data());
  }
  Report(state, d);
}
void BM_A_PolygonCentroid_Camera(benchmark::State& state) { CameraCase(state, 0); }
void BM_B_LiuQiu_Camera(benchmark::State& state) { CameraCase(state, 1); }
void BM_C_Newton_Camera(benchmark::State& state) { CameraCase(state, 2); }
void BM_B_LiuQiuDirect_Camera(benchmark::State& state) { CameraCase(state, 3); }
void BM_C_NewtonDirect_Camera(benchmark::State& state) { CameraCase(state, 4); }

BENCHMARK(BM_A_PolygonCentroid_Cogiro)->DenseRange(0, 11)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_A_PolygonMinimumNorm_Cogiro)->DenseRange(0, 11)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_B_LiuQiu_Cogiro)->DenseRange(0, 11)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_C_Newton_Cogiro)->DenseRange(0, 11)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_A_PolygonCentroid_Camera)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_B_LiuQiu_Camera)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_C_Newton_Camera)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_B_LiuQiuDirect_Camera)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_C_NewtonDirect_Camera)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace cdpr::tension
