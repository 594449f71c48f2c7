// ns per cable evaluation on the host: the reformulated model in float and double beside the literal
// transcription in the same run (the baseline), on CoGiRo-like inputs.
#include <array>

#include "benchmark/benchmark.h"
#include "cable/catenary.h"
#include "cable_reference/literal_catenary.h"

namespace cdpr::cable {
namespace {

template <typename T>
struct Input {
  T tbx, xb, zb;
};

template <typename T>
std::array<Input<T>, 64> Inputs() {
  std::array<Input<T>, 64> in{};
  for (int i = 0; i < 64; ++i) {
    in[i] = {T(200 + 90 * i), T(2 + 0.4 * i), T(-5 + 0.15 * i)};
  }
  return in;
}

template <typename T>
void BM_Evaluate(benchmark::State& state) {
  const auto in = Inputs<T>();
  const CableProperties<T> cable{T(0.62784), T(35e9 * 8.2051e-6)};
  std::size_t i = 0;
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): the benchmark loop idiom
    const auto& p = in[i++ & 63];
    CableEvaluation<T> e;
    benchmark::DoNotOptimize(Evaluate(p.tbx, PlaneEndpoint<T>{p.xb, p.zb}, cable, SeriesOrder::kThirdOrder, &e));
    benchmark::DoNotOptimize(e);
  }
}

template <typename T>
void BM_Literal(benchmark::State& state) {
  const auto in = Inputs<T>();
  std::size_t i = 0;
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): the benchmark loop idiom
    const auto& p = in[i++ & 63];
    auto r = literal::Evaluate<T>(p.tbx, p.xb, p.zb, T(0.62784), T(35e9 * 8.2051e-6), SeriesOrder::kThirdOrder);
    benchmark::DoNotOptimize(r);
  }
}

BENCHMARK(BM_Evaluate<float>);
BENCHMARK(BM_Evaluate<double>);
BENCHMARK(BM_Literal<float>);
BENCHMARK(BM_Literal<double>);

}  // namespace
}  // namespace cdpr::cable
