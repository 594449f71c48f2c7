// Instructions per cable evaluation on the Cortex-M4F under QEMU -icount shift=0 (a benchmark, not a timing
// test: instruction counts are deterministic, but they are not cycles). Per evaluation:
//   ours     cdpr::cable::Evaluate<float>, order 3: L0, tan(beta) at both ends, forces, nu, eta;
//   literal  cdpr::cable::literal::Evaluate<float>, order 3: the transcription of (15), (17), (31);
//   c1       cdpr::cable::IntegrationConstantC1<float>.
// Each is called kCalls times through the same non-inlined wrapper shape over a set of inputs and timed with
// SysTick (insns_counter.h; an empty wrapper's loop is subtracted). Resolution: 40 / kCalls instructions.
// The last line is `insns_per_eval ours=<N> literal=<M> c1=<K>` for the CoGiRo inputs.
#include <cstdint>

#include "board/console.h"
#include "board/stack_usage.h"
#include "board/systick.h"
#include "cable/catenary.h"
#include "cable_reference/literal_catenary.h"
#include "insns_counter.h"

namespace cdpr::target_tests {
namespace {

using cable::CableEvaluation;
using cable::CableProperties;
using cable::PlaneEndpoint;
using cable::SeriesOrder;
using cable::Status;

struct Input {
  float tbx, xb, zb;
};

constexpr int kInputs = 8;
constexpr std::uint32_t kCalls = 4096;

}  // namespace

// Not static and not const, so the compiler cannot fold the evaluations into constants.
extern CableProperties<float> bench_cable;
extern Input bench_cogiro[kInputs];
extern Input bench_large_sag[kInputs];
CableProperties<float> bench_cable{0.62784f, 35e9f * 8.2051e-6f};  // ../shared/data/cogiro.json
// CoGiRo cables from a winch exit point (z ~ 5.4 m) to the platform: 6-9 m span, 3-5 m drop, 300-2500 N
// horizontal force: nu ~ 0.002-0.02, the series branch of the sag terms (h < 1).
Input bench_cogiro[kInputs] = {{300.0f, 8.2f, -4.4f},  {520.0f, 7.6f, -3.9f},  {800.0f, 6.9f, -4.8f},
                               {1100.0f, 8.9f, -3.5f}, {1500.0f, 7.1f, -4.1f}, {1900.0f, 6.4f, -3.7f},
                               {2200.0f, 8.4f, -4.6f}, {2500.0f, 7.8f, -3.3f}};
// Very slack: nu from 2.5 to 4.4 (h > 1, the exp branch), far outside the model's validity but valid input.
Input bench_large_sag[kInputs] = {{6.0f, 25.0f, -4.0f}, {5.0f, 24.0f, 2.0f}, {4.0f, 22.0f, -1.0f}, {6.5f, 28.0f, 5.0f},
                                  {5.5f, 26.0f, -6.0f}, {4.5f, 20.0f, 0.5f}, {6.0f, 29.0f, -3.0f}, {5.0f, 21.0f, 1.5f}};

namespace {

struct Sink {
  float values[6];
  Status status;
};
volatile Sink sink;

void Store(float a, float b, float c, float d, float e, float f, Status s) {
  sink.values[0] = a;
  sink.values[1] = b;
  sink.values[2] = c;
  sink.values[3] = d;
  sink.values[4] = e;
  sink.values[5] = f;
  sink.status = s;
}

__attribute__((noinline)) void Empty(const Input& in) {
  Store(in.tbx, in.xb, in.zb, bench_cable.weight_per_length_n_per_m, bench_cable.axial_stiffness_n, 0.0f, Status::kOk);
}

__attribute__((noinline)) void Ours(const Input& in) {
  CableEvaluation<float> e{};
  const Status s =
      cable::Evaluate(in.tbx, PlaneEndpoint<float>{in.xb, in.zb}, bench_cable, SeriesOrder::kThirdOrder, &e);
  Store(e.unstrained_length_m, e.tan_beta_b, e.tan_beta_a, e.nu, e.eta, e.max_tension_n, s);
}

__attribute__((noinline)) void Literal(const Input& in) {
  const auto r = cable::literal::Evaluate<float>(in.tbx, in.xb, in.zb, bench_cable.weight_per_length_n_per_m,
                                                 bench_cable.axial_stiffness_n, SeriesOrder::kThirdOrder);
  Store(r.unstrained_length_m, r.tan_beta_b, r.tan_beta_a, r.nu, r.eta, r.c1, Status::kOk);
}

__attribute__((noinline)) void C1(const Input& in) {
  float c1 = 0.0f;
  const Status s = cable::IntegrationConstantC1(in.tbx, PlaneEndpoint<float>{in.xb, in.zb},
                                                bench_cable.weight_per_length_n_per_m, &c1);
  Store(c1, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, s);
}

// Pieces of Ours, for the breakdown line: where the instructions go.
__attribute__((noinline)) void ValidateOnly(const Input& in) {
  float nu = 0.0f;
  const Status s = cable::ValidateShapeInputs(in.tbx, PlaneEndpoint<float>{in.xb, in.zb}, bench_cable, &nu);
  Store(nu, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, s);
}

__attribute__((noinline)) void SagTermsOnly(const Input& in) {
  // in.tbx stands in for nu / 2 scaled into the series branch; the quotient zb / xb is part of the piece.
  const cable::SagTerms<float> t = cable::ComputeSagTerms(in.tbx * 1e-5f, in.zb / in.xb);
  Store(t.sinhc_half_nu, t.sinh_half_nu, t.cosh_half_nu, t.midspan_slope, t.cosh_midspan, t.half_nu, Status::kOk);
}

__attribute__((noinline)) void SlopesAndLengthOnly(const Input& in) {
  // Sag terms of a small-sag cable, built without the library so only the two functions are counted.
  const cable::SagTerms<float> t{in.tbx * 1e-5f, 1.0f, in.tbx * 1e-5f, 1.0f, in.zb / in.xb, 1.2f};
  const cable::EndSlopes<float> slopes = cable::SlopesFromSagTerms(t);
  const float l0 = cable::UnstrainedLengthFromSagTerms(t, in.xb, in.tbx * 3e-6f, SeriesOrder::kThirdOrder);
  Store(slopes.tan_beta_a, slopes.tan_beta_b, l0, 0.0f, 0.0f, 0.0f, Status::kOk);
}

std::uint32_t CentiInstructionsPerCall(void (*f)(const Input&), const Input* inputs) {
  return target_tests::CentiInstructionsPerCall(f, Empty, inputs, kInputs, kCalls);
}

struct Figures {
  std::uint32_t ours, literal, c1;  // hundredths of an instruction
};

Figures Measure(const char* label, const Input* inputs) {
  const Figures f{CentiInstructionsPerCall(Ours, inputs), CentiInstructionsPerCall(Literal, inputs),
                  CentiInstructionsPerCall(C1, inputs)};
  board::PutString(label);
  board::PutString(": ours ");
  PutCenti(f.ours);
  board::PutString(", literal ");
  PutCenti(f.literal);
  board::PutString(", c1 ");
  PutCenti(f.c1);
  board::PutString(" instructions per evaluation; literal / ours = ");
  board::PutRatio(f.literal, f.ours == 0 ? 1 : f.ours, 2);
  board::PutString("\n");
  return f;
}

int Run() {
  board::systick::Start();
  if (!CalibrateInstructionCounter()) {
    board::PutString("FAIL: SysTick is not counting 40 instructions per tick; run with -icount shift=0\n");
    return 1;
  }
  board::PutString("inputs per set: ");
  board::PutUnsigned(kInputs);
  board::PutString(", calls per figure: ");
  board::PutUnsigned(kCalls);
  board::PutString(" (empty-wrapper loop subtracted)\n");
  Measure("large sag (nu 2.5-4.4, h > 1)", bench_large_sag);
  const Figures cogiro = Measure("cogiro (nu 0.002-0.02, h < 1)", bench_cogiro);
  board::PutString("breakdown (cogiro inputs, each with its own call): ValidateShapeInputs ");
  PutCenti(CentiInstructionsPerCall(ValidateOnly, bench_cogiro));
  board::PutString(", zb/xb + ComputeSagTerms ");
  PutCenti(CentiInstructionsPerCall(SagTermsOnly, bench_cogiro));
  board::PutString(", SlopesFromSagTerms + UnstrainedLengthFromSagTerms ");
  PutCenti(CentiInstructionsPerCall(SlopesAndLengthOnly, bench_cogiro));
  board::PutString("; the rest of Evaluate (forces, tensions, nu, eta, output checks) is ours minus these\n");
  board::PutString("stack high-water mark: ");
  board::PutUnsigned(board::StackHighWaterBytes());
  board::PutString(" bytes\n");
  board::PutString("insns_per_eval ours=");
  board::PutUnsigned(RoundedCenti(cogiro.ours));
  board::PutString(" literal=");
  board::PutUnsigned(RoundedCenti(cogiro.literal));
  board::PutString(" c1=");
  board::PutUnsigned(RoundedCenti(cogiro.c1));
  board::PutString("\n");
  return 0;
}

}  // namespace
}  // namespace cdpr::target_tests

int main() { return cdpr::target_tests::Run(); }
