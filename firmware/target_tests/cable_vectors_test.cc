// The float cable model on the Cortex-M4F (newlib libm, single-precision FPU) against the generated vectors:
// L0 at every order within 4 um + 2e-7 L0, tan(beta) at both ends within 2e-6 (1 + |tan|) (the promise of
// docs/cable_model_numerics.md), nu and eta, the kStrainTooLarge rejections, and bad inputs that must each get their
// own status. Prints the worst errors beside the host's (glibc) on the same vectors; exits 0 only if every check
// passes.
#include <cstdint>
#include <limits>

#include "board/console.h"
#include "board/stack_usage.h"
#include "cable/catenary.h"
#include "cable/status.h"
#include "cable_reference/literal_catenary.h"
#include "cable_vector.h"
#include "status_check.h"

// Generated from the host (needs the vector types above).
#include "cable_vectors.inc"

namespace cdpr::target_tests {
namespace {

using cable::CableEvaluation;
using cable::CableProperties;
using cable::PlaneEndpoint;
using cable::SeriesOrder;
using cable::Status;

constexpr int kMaxReportedFailures = 10;
int failures = 0;

double Abs(double x) { return x < 0 ? -x : x; }
double Max(double a, double b) { return a > b ? a : b; }
double LengthBound(double length_m) { return 4e-6 + 2e-7 * length_m; }
double SlopeBound(double tan_beta) { return 2e-6 * (1.0 + Abs(tan_beta)); }

void Fail(const char* what, const CableVector& v, int order, double got, double expected) {
  if (++failures > kMaxReportedFailures) return;
  using namespace board;
  PutString("FAIL ");
  PutString(what);
  PutString(" cable=");
  PutString(kVectorCables[v.cable].name);
  PutString(" tbx=");
  PutScientific(static_cast<double>(v.horizontal_force_n), 9);
  PutString(" xb=");
  PutScientific(static_cast<double>(v.span_m), 9);
  PutString(" zb=");
  PutScientific(static_cast<double>(v.height_m), 9);
  PutString(" order=");
  PutSigned(order);
  PutString(" got=");
  PutScientific(got, 10);
  PutString(" expected=");
  PutScientific(expected, 10);
  PutString("\n");
}

struct Worst {
  double length[3] = {0, 0, 0};
  double tan_b = 0, tan_a = 0;
  double length_ratio = 0, tan_ratio = 0, other_ratio = 0;  // max |error| / bound
};

// |got - expected| against its bound; records the worst ratio and fails the vector above the bound.
double Check(const char* what, const CableVector& v, int order, float got, double expected, double bound,
             double* worst_ratio) {
  const double error = Abs(static_cast<double>(got) - expected);
  *worst_ratio = Max(*worst_ratio, error / bound);
  if (!(error <= bound)) Fail(what, v, order, static_cast<double>(got), expected);
  return error;
}

void CheckVector(const CableVector& v, Worst* worst, int* evaluated) {
  const CableVectorCable& c = kVectorCables[v.cable];
  const CableProperties<float> props{c.weight_per_length_n_per_m, c.axial_stiffness_n};
  for (int order = 1; order <= 3; ++order) {
    CableEvaluation<float> e{};
    const Status s = cable::Evaluate(v.horizontal_force_n, PlaneEndpoint<float>{v.span_m, v.height_m}, props,
                                     static_cast<SeriesOrder>(order), &e);
    if (s != static_cast<Status>(v.expected_status)) {
      Fail(cable::Name(s), v, order, static_cast<double>(s), v.expected_status);
      continue;
    }
    if (s != Status::kOk) continue;
    ++*evaluated;
    const double l0 = v.unstrained_length_m[order - 1];
    worst->length[order - 1] = Max(worst->length[order - 1], Check("L0", v, order, e.unstrained_length_m, l0,
                                                                   LengthBound(l0), &worst->length_ratio));
    if (order != 3) continue;
    worst->tan_b = Max(worst->tan_b, Check("tan_beta_b", v, order, e.tan_beta_b, v.tan_beta_b, SlopeBound(v.tan_beta_b),
                                           &worst->tan_ratio));
    worst->tan_a = Max(worst->tan_a, Check("tan_beta_a", v, order, e.tan_beta_a, v.tan_beta_a, SlopeBound(v.tan_beta_a),
                                           &worst->tan_ratio));
    // nu is one product and one quotient, eta one square root more: a few float roundings.
    Check("nu", v, order, e.nu, v.nu, 2e-7 * v.nu, &worst->other_ratio);
    Check("eta", v, order, e.eta, v.eta, 4e-7 * v.eta, &worst->other_ratio);
  }
}

// The control: the literal float transcription must miss the L0 bound on many of the same vectors, or the
// table and the checks above could not tell a good evaluation from a bad one.
void CheckLiteralFails() {
  int checked = 0, outside = 0;
  double worst_error = 0;
  for (const CableVector& v : kCableVectors) {
    if (v.expected_status != 0) continue;
    const CableVectorCable& c = kVectorCables[v.cable];
    const auto lit =
        cable::literal::Evaluate<float>(v.horizontal_force_n, v.span_m, v.height_m, c.weight_per_length_n_per_m,
                                        c.axial_stiffness_n, SeriesOrder::kThirdOrder);
    const double error = Abs(static_cast<double>(lit.unstrained_length_m) - v.unstrained_length_m[2]);
    ++checked;
    if (!(error <= LengthBound(v.unstrained_length_m[2]))) ++outside;  // NaN counts as outside
    if (error > worst_error) worst_error = error;
  }
  board::PutString("control: literal float L0 order 3 outside the bound on ");
  board::PutUnsigned(static_cast<std::uint64_t>(outside));
  board::PutString(" of ");
  board::PutUnsigned(static_cast<std::uint64_t>(checked));
  board::PutString(" vectors, worst finite |error| ");
  board::PutScientific(worst_error, 3);
  board::PutString(" m\n");
  if (outside * 4 < checked) {
    ++failures;
    board::PutString("FAIL control: the literal transcription passes too often; the check cannot discriminate\n");
  }
}

struct BadInput {
  const char* what;
  float tbx, xb, zb, w, ea;
  int order;
  Status expected;
};

// Expected statuses from the specification (status.h), one per kind of bad input.
void CheckBadInputs() {
  constexpr float kNan = std::numeric_limits<float>::quiet_NaN();
  constexpr float kInf = std::numeric_limits<float>::infinity();
  constexpr float w = 0.62784f, ea = 35e9f * 8.2051e-6f;
  static constexpr BadInput cases[] = {
      {"xb = 0 (16a)", 1000.0f, 0.0f, 1.0f, w, ea, 3, Status::kSpanNotPositive},
      {"xb < 0 (16a)", 1000.0f, -2.0f, 1.0f, w, ea, 3, Status::kSpanNotPositive},
      {"tbx = 0 (16b)", 0.0f, 5.0f, 1.0f, w, ea, 3, Status::kHorizontalForceNotPositive},
      {"tbx < 0 (16b)", -10.0f, 5.0f, 1.0f, w, ea, 3, Status::kHorizontalForceNotPositive},
      {"w = 0", 1000.0f, 5.0f, 1.0f, 0.0f, ea, 3, Status::kWeightNotPositive},
      {"w < 0", 1000.0f, 5.0f, 1.0f, -w, ea, 3, Status::kWeightNotPositive},
      {"EA = 0", 1000.0f, 5.0f, 1.0f, w, 0.0f, 3, Status::kStiffnessNotPositive},
      {"tbx NaN", kNan, 5.0f, 1.0f, w, ea, 3, Status::kNotFinite},
      {"xb inf", 1000.0f, kInf, 1.0f, w, ea, 3, Status::kNotFinite},
      {"zb -inf", 1000.0f, 5.0f, -kInf, w, ea, 3, Status::kNotFinite},
      {"w NaN", 1000.0f, 5.0f, 1.0f, kNan, ea, 3, Status::kNotFinite},
      {"EA inf", 1000.0f, 5.0f, 1.0f, w, kInf, 3, Status::kNotFinite},
      {"nu = 1.9e4 (very slack)", 1e-3f, 30.0f, 1.0f, w, ea, 3, Status::kTooSlack},
      {"zb / xb overflows", 1000.0f, 1e-38f, 15.0f, w, ea, 3, Status::kOverflow},
      {"tension > EA0", 1e6f, 5.0f, 1.0f, w, ea, 3, Status::kStrainTooLarge},
      {"order 0", 1000.0f, 5.0f, 1.0f, w, ea, 0, Status::kInvalidOrder},
      {"order 4", 1000.0f, 5.0f, 1.0f, w, ea, 4, Status::kInvalidOrder},
  };
  for (const BadInput& b : cases) {
    CableEvaluation<float> e{};
    const Status s = cable::Evaluate(b.tbx, PlaneEndpoint<float>{b.xb, b.zb}, CableProperties<float>{b.w, b.ea},
                                     static_cast<SeriesOrder>(b.order), &e);
    ExpectStatus(b.what, s, b.expected, &failures);
  }
  const Status null_out = cable::Evaluate(1000.0f, PlaneEndpoint<float>{5.0f, 1.0f}, CableProperties<float>{w, ea},
                                          SeriesOrder::kThirdOrder, static_cast<CableEvaluation<float>*>(nullptr));
  ExpectStatus("null output pointer", null_out, Status::kNullOutput, &failures);
  float c1 = 0.0f;
  const Status c1_span = cable::IntegrationConstantC1(1000.0f, PlaneEndpoint<float>{0.0f, 1.0f}, w, &c1);
  if (c1_span != Status::kSpanNotPositive) {
    ++failures;
    board::PutString("FAIL C1 with xb = 0: got ");
    board::PutString(cable::Name(c1_span));
    board::PutString("\n");
  }
  board::PutString("bad inputs: ");
  board::PutUnsigned(sizeof(cases) / sizeof(cases[0]) + 2);
  board::PutString(" cases checked\n");
}

void PutErrors(const char* who, const double length[3], double tan_b, double tan_a, double length_ratio,
               double tan_ratio) {
  using namespace board;
  PutString(who);
  PutString(" float max |error|: L0 order1 ");
  PutScientific(length[0], 3);
  PutString(" order2 ");
  PutScientific(length[1], 3);
  PutString(" order3 ");
  PutScientific(length[2], 3);
  PutString(" m, tan_beta_b ");
  PutScientific(tan_b, 3);
  PutString(", tan_beta_a ");
  PutScientific(tan_a, 3);
  PutString("; worst error/bound: L0 ");
  PutScientific(length_ratio, 3);
  PutString(", tan ");
  PutScientific(tan_ratio, 3);
  PutString("\n");
}

int Run() {
  Worst worst;
  int evaluated = 0;
  int rejected = 0;
  for (const CableVector& v : kCableVectors) {
    CheckVector(v, &worst, &evaluated);
    if (v.expected_status != 0) ++rejected;
  }
  board::PutString("cable vectors: ");
  board::PutUnsigned(sizeof(kCableVectors) / sizeof(kCableVectors[0]));
  board::PutString(" points x 3 orders, ");
  board::PutUnsigned(static_cast<std::uint64_t>(evaluated));
  board::PutString(" evaluations checked, ");
  board::PutUnsigned(static_cast<std::uint64_t>(rejected));
  board::PutString(" points with eta >= 1 rejected as expected\n");
  PutErrors("target", worst.length, worst.tan_b, worst.tan_a, worst.length_ratio, worst.tan_ratio);
  const HostFloatErrors& h = kHostFloatErrors;
  PutErrors("host  ", h.unstrained_length_m, h.tan_beta_b, h.tan_beta_a, h.length_ratio, h.tan_ratio);
  board::PutString("target nu/eta worst error/bound ");
  board::PutScientific(worst.other_ratio, 3);
  board::PutString("\n");
  CheckLiteralFails();
  CheckBadInputs();
  board::PutString("stack high-water mark: ");
  board::PutUnsigned(board::StackHighWaterBytes());
  board::PutString(" bytes\n");
  board::PutString(failures == 0 ? "PASS" : "FAIL");
  board::PutString(" cable_vectors_test: ");
  board::PutUnsigned(static_cast<std::uint64_t>(failures));
  board::PutString(" failures\n");
  return failures == 0 ? 0 : 1;
}

}  // namespace
}  // namespace cdpr::target_tests

int main() { return cdpr::target_tests::Run(); }
