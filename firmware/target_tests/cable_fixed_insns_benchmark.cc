// Instructions per cable evaluation on the Cortex-M3 without an FPU (QEMU mps2-an385, -icount shift=0), one
// run, side by side on the same CoGiRo inputs as the M4F benchmark:
//   fixed      cdpr::cable_fixed::Evaluate, order 3: L0, tan(beta) at both ends, nu, eta (integers only);
//   softfloat  cdpr::cable::Evaluate<float>, order 3, compiled -mfloat-abi=soft: every operation a libgcc
//              call, newlib's soft-float sqrtf/expf;
//   literal    cdpr::cable::literal::Evaluate<float>, order 3, soft-float.
// The last line is `insns_per_eval fixed=<N> softfloat=<M> literal=<K>`; scripts/insns_benchmark.sh checks it.
#include <cstdint>

#include "board/console.h"
#include "board/stack_usage.h"
#include "board/systick.h"
#include "cable/catenary.h"
#include "cable_fixed/fixed_catenary.h"
#include "cable_reference/literal_catenary.h"
#include "insns_counter.h"

namespace cdpr::target_tests {
namespace {

struct FloatInput {
  float tbx, xb, zb;
};
struct FixedInput {
  std::int32_t tbx_q16, xb_q20, zb_q20;
};

constexpr int kInputs = 8;
constexpr std::uint32_t kCalls = 2048;

}  // namespace

// Not static and not const, so the compiler cannot fold the evaluations into constants.
extern cable::CableProperties<float> bench_cable;
extern cable_fixed::CableProperties bench_cable_fixed;
extern FloatInput bench_cogiro[kInputs];
extern FixedInput bench_cogiro_fixed[kInputs];
cable::CableProperties<float> bench_cable{0.62784f, 35e9f * 8.2051e-6f};  // ../shared/data/cogiro.json
cable_fixed::CableProperties bench_cable_fixed{10533407, 287179};         // the same in Q24 N/m and N
// The inputs of cable_insns_benchmark.cc (6-9 m span, 3-5 m drop, 300-2500 N: nu ~ 0.002-0.02).
FloatInput bench_cogiro[kInputs] = {{300.0f, 8.2f, -4.4f},  {520.0f, 7.6f, -3.9f},  {800.0f, 6.9f, -4.8f},
                                    {1100.0f, 8.9f, -3.5f}, {1500.0f, 7.1f, -4.1f}, {1900.0f, 6.4f, -3.7f},
                                    {2200.0f, 8.4f, -4.6f}, {2500.0f, 7.8f, -3.3f}};
// The same points in Q16 N and Q20 m (round(value * 2^F)).
FixedInput bench_cogiro_fixed[kInputs] = {{300 << 16, 8598323, -4613734},  {520 << 16, 7969178, -4089446},
                                          {800 << 16, 7235174, -5033165},  {1100 << 16, 9332326, -3670016},
                                          {1500 << 16, 7444890, -4299162}, {1900 << 16, 6710886, -3879731},
                                          {2200 << 16, 8808038, -4823450}, {2500 << 16, 8178893, -3460301}};

namespace {

struct FloatSink {
  float values[6];
  cable::Status status;
};
struct FixedSink {
  std::int32_t values[5];
  cable::Status status;
};
volatile FloatSink float_sink;
volatile FixedSink fixed_sink;

void StoreFloat(float a, float b, float c, float d, float e, float f, cable::Status s) {
  float_sink.values[0] = a;
  float_sink.values[1] = b;
  float_sink.values[2] = c;
  float_sink.values[3] = d;
  float_sink.values[4] = e;
  float_sink.values[5] = f;
  float_sink.status = s;
}

void StoreFixed(std::int32_t a, std::int32_t b, std::int32_t c, std::int32_t d, std::int32_t e, cable::Status s) {
  fixed_sink.values[0] = a;
  fixed_sink.values[1] = b;
  fixed_sink.values[2] = c;
  fixed_sink.values[3] = d;
  fixed_sink.values[4] = e;
  fixed_sink.status = s;
}

__attribute__((noinline)) void EmptyFloat(const FloatInput& in) {
  StoreFloat(in.tbx, in.xb, in.zb, bench_cable.weight_per_length_n_per_m, bench_cable.axial_stiffness_n, 0.0f,
             cable::Status::kOk);
}

__attribute__((noinline)) void EmptyFixed(const FixedInput& in) {
  StoreFixed(in.tbx_q16, in.xb_q20, in.zb_q20, bench_cable_fixed.weight_per_length_q24,
             bench_cable_fixed.axial_stiffness_n, cable::Status::kOk);
}

__attribute__((noinline)) void Fixed(const FixedInput& in) {
  cable_fixed::CableEvaluation e{};
  const cable::Status s = cable_fixed::Evaluate(in.tbx_q16, cable_fixed::PlaneEndpoint{in.xb_q20, in.zb_q20},
                                                bench_cable_fixed, cable::SeriesOrder::kThirdOrder, &e);
  StoreFixed(e.unstrained_length_q20, e.tan_beta_b_q22, e.tan_beta_a_q22, e.nu_q28, e.eta_q31, s);
}

__attribute__((noinline)) void SoftFloat(const FloatInput& in) {
  cable::CableEvaluation<float> e{};
  const cable::Status s = cable::Evaluate(in.tbx, cable::PlaneEndpoint<float>{in.xb, in.zb}, bench_cable,
                                          cable::SeriesOrder::kThirdOrder, &e);
  StoreFloat(e.unstrained_length_m, e.tan_beta_b, e.tan_beta_a, e.nu, e.eta, e.max_tension_n, s);
}

__attribute__((noinline)) void Literal(const FloatInput& in) {
  const auto r = cable::literal::Evaluate<float>(in.tbx, in.xb, in.zb, bench_cable.weight_per_length_n_per_m,
                                                 bench_cable.axial_stiffness_n, cable::SeriesOrder::kThirdOrder);
  StoreFloat(r.unstrained_length_m, r.tan_beta_b, r.tan_beta_a, r.nu, r.eta, r.c1, cable::Status::kOk);
}

int Run() {
  board::systick::Start();
  if (!CalibrateInstructionCounter()) {
    board::PutString("FAIL: SysTick is not counting 40 instructions per tick; run with -icount shift=0\n");
    return 1;
  }
  // The fixed-point model must succeed on every input, or the count would be that of an early return.
  for (const FixedInput& in : bench_cogiro_fixed) {
    cable_fixed::CableEvaluation e{};
    if (cable_fixed::Evaluate(in.tbx_q16, cable_fixed::PlaneEndpoint{in.xb_q20, in.zb_q20}, bench_cable_fixed,
                              cable::SeriesOrder::kThirdOrder, &e) != cable::Status::kOk) {
      board::PutString("FAIL: a benchmark input is refused by the fixed-point model\n");
      return 1;
    }
  }
  const std::uint32_t fixed = CentiInstructionsPerCall(Fixed, EmptyFixed, bench_cogiro_fixed, kInputs, kCalls);
  const std::uint32_t soft = CentiInstructionsPerCall(SoftFloat, EmptyFloat, bench_cogiro, kInputs, kCalls);
  const std::uint32_t literal = CentiInstructionsPerCall(Literal, EmptyFloat, bench_cogiro, kInputs, kCalls);
  board::PutString("inputs per set: ");
  board::PutUnsigned(kInputs);
  board::PutString(", calls per figure: ");
  board::PutUnsigned(kCalls);
  board::PutString(" (empty-wrapper loop subtracted)\n");
  board::PutString("cortex-m3 cogiro (nu 0.002-0.02): fixed ");
  PutCenti(fixed);
  board::PutString(", float soft-float ");
  PutCenti(soft);
  board::PutString(", literal soft-float ");
  PutCenti(literal);
  board::PutString(" instructions per evaluation; softfloat / fixed = ");
  board::PutRatio(soft, fixed == 0 ? 1 : fixed, 2);
  board::PutString("\n");
  board::PutString("stack high-water mark: ");
  board::PutUnsigned(board::StackHighWaterBytes());
  board::PutString(" bytes\n");
  board::PutString("insns_per_eval fixed=");
  board::PutUnsigned(RoundedCenti(fixed));
  board::PutString(" softfloat=");
  board::PutUnsigned(RoundedCenti(soft));
  board::PutString(" literal=");
  board::PutUnsigned(RoundedCenti(literal));
  board::PutString("\n");
  return 0;
}

}  // namespace
}  // namespace cdpr::target_tests

int main() { return cdpr::target_tests::Run(); }
