// The fixed-point cable model on the Cortex-M3 (no FPU, mps2-an385) against the generated vectors: L0 at
// every order within 10 um + 1e-6 L0 and tan(beta) at both ends within 1e-5 (1 + |tan|) of the exact values
// (fixed_catenary.h), every output bit-identical to the host's evaluation of the same integer code, the
// kStrainTooLarge rejections, and one bad input of each kind with its status. No float anywhere in this image:
// errors are compared in output units and the worst error / bound is printed in thousandths.
#include <cstdint>

#include "board/console.h"
#include "board/stack_usage.h"
#include "cable/status.h"
#include "cable_fixed/fixed_catenary.h"
#include "cable_fixed_vector.h"
#include "status_check.h"

// Generated from the host (needs the vector types above).
#include "cable_fixed_vectors.inc"

namespace cdpr::target_tests {
namespace {

using cable::Status;
using cable_fixed::CableEvaluation;
using cable_fixed::CableProperties;
using cable_fixed::PlaneEndpoint;
using cable_fixed::SeriesOrder;

constexpr int kMaxReportedFailures = 10;
int failures = 0;

void Fail(const char* what, const FixedVector& v, int order, std::int64_t got, std::int64_t expected) {
  if (++failures > kMaxReportedFailures) return;
  using namespace board;
  PutString("FAIL ");
  PutString(what);
  PutString(" cable=");
  PutString(kFixedVectorCables[v.cable].name);
  PutString(" tbx_q16=");
  PutSigned(v.horizontal_force_q16);
  PutString(" xb_q20=");
  PutSigned(v.span_q20);
  PutString(" zb_q20=");
  PutSigned(v.height_q20);
  PutString(" order=");
  PutSigned(order);
  PutString(" got=");
  PutSigned(got);
  PutString(" expected=");
  PutSigned(expected);
  PutString("\n");
}

// Worst |error| / bound in thousandths (bounds are at least 6 units, so the ratio is well resolved).
struct Worst {
  std::uint64_t length_permille = 0, tan_permille = 0;
  std::int64_t length_units = 0, tan_units = 0;
};

void CheckBound(const char* what, const FixedVector& v, int order, std::int32_t got, std::int32_t expected,
                std::int32_t bound, std::uint64_t* worst_permille, std::int64_t* worst_units) {
  const std::int64_t difference = static_cast<std::int64_t>(got) - expected;
  const std::int64_t error = difference < 0 ? -difference : difference;
  const std::uint64_t permille = static_cast<std::uint64_t>(error) * 1000 / static_cast<std::uint64_t>(bound);
  if (permille > *worst_permille) *worst_permille = permille;
  if (error > *worst_units) *worst_units = error;
  if (error > bound) Fail(what, v, order, got, expected);
}

void CheckSame(const char* what, const FixedVector& v, int order, std::int32_t got, std::int32_t host) {
  if (got != host) Fail(what, v, order, got, host);
}

void CheckVector(const FixedVector& v, Worst* worst, int* evaluated) {
  const FixedVectorCable& c = kFixedVectorCables[v.cable];
  const CableProperties props{c.weight_per_length_q24, c.axial_stiffness_n};
  for (int order = 1; order <= 3; ++order) {
    CableEvaluation e{};
    const Status s = cable_fixed::Evaluate(v.horizontal_force_q16, PlaneEndpoint{v.span_q20, v.height_q20}, props,
                                           static_cast<SeriesOrder>(order), &e);
    if (s != static_cast<Status>(v.expected_status)) {
      Fail(cable::Name(s), v, order, static_cast<int>(s), v.expected_status);
      continue;
    }
    if (s != Status::kOk) continue;
    ++*evaluated;
    CheckBound("L0", v, order, e.unstrained_length_q20, v.length_q20[order - 1], v.length_bound[order - 1],
               &worst->length_permille, &worst->length_units);
    CheckSame("L0 differs from the host's", v, order, e.unstrained_length_q20, v.host[0][order - 1]);
    if (order != 3) continue;
    CheckBound("tan_beta_b", v, order, e.tan_beta_b_q22, v.tan_beta_b_q22, v.tan_b_bound, &worst->tan_permille,
               &worst->tan_units);
    CheckBound("tan_beta_a", v, order, e.tan_beta_a_q22, v.tan_beta_a_q22, v.tan_a_bound, &worst->tan_permille,
               &worst->tan_units);
    CheckSame("tan_beta_b differs from the host's", v, order, e.tan_beta_b_q22, v.host[1][0]);
    CheckSame("tan_beta_a differs from the host's", v, order, e.tan_beta_a_q22, v.host[1][1]);
    CheckSame("nu differs from the host's", v, order, e.nu_q28, v.host[1][2]);
    CheckSame("eta differs from the host's", v, order, e.eta_q31, v.host[2][0]);
  }
}

struct BadInput {
  const char* what;
  std::int32_t tbx, xb, zb, w, ea;
  int order;
  Status expected;
};

// One per kind of bad input (status.h), in the model's formats: Q16 N, Q20 m, Q24 N/m, N.
void CheckBadInputs() {
  constexpr std::int32_t w = 10533407, ea = 287179, m = 1 << 20, n = 1 << 16;
  static constexpr BadInput cases[] = {
      {"xb = 0 (16a)", 1000 * n, 0, m, w, ea, 3, Status::kSpanNotPositive},
      {"xb < 0 (16a)", 1000 * n, -2 * m, m, w, ea, 3, Status::kSpanNotPositive},
      {"tbx = 0 (16b)", 0, 5 * m, m, w, ea, 3, Status::kHorizontalForceNotPositive},
      {"tbx < 0 (16b)", -10 * n, 5 * m, m, w, ea, 3, Status::kHorizontalForceNotPositive},
      {"w = 0", 1000 * n, 5 * m, m, 0, ea, 3, Status::kWeightNotPositive},
      {"w < 0", 1000 * n, 5 * m, m, -w, ea, 3, Status::kWeightNotPositive},
      {"EA = 0", 1000 * n, 5 * m, m, w, 0, 3, Status::kStiffnessNotPositive},
      {"nu = 19 (beyond the limit nu < 4)", 1 * n, 30 * m, m, w, ea, 3, Status::kTooSlack},
      {"|zb / xb| = 1500 (k beyond Q23)", 1000 * n, m / 100, 15 * m, w, ea, 3, Status::kOverflow},
      {"L0 beyond 2048 m", 30000 * n, 2000 * m, 2000 * m, 1024, 2'000'000'000, 3, Status::kOverflow},
      {"tension > EA0", 30000 * n, 5 * m, m, w, ea / 100, 3, Status::kStrainTooLarge},
      {"order 0", 1000 * n, 5 * m, m, w, ea, 0, Status::kInvalidOrder},
      {"order 4", 1000 * n, 5 * m, m, w, ea, 4, Status::kInvalidOrder},
  };
  for (const BadInput& b : cases) {
    CableEvaluation e{};
    const Status s = cable_fixed::Evaluate(b.tbx, PlaneEndpoint{b.xb, b.zb}, CableProperties{b.w, b.ea},
                                           static_cast<SeriesOrder>(b.order), &e);
    ExpectStatus(b.what, s, b.expected, &failures);
  }
  const Status null_out = cable_fixed::Evaluate(1000 * n, PlaneEndpoint{5 * m, m}, CableProperties{w, ea},
                                                SeriesOrder::kThirdOrder, nullptr);
  ExpectStatus("null output pointer", null_out, Status::kNullOutput, &failures);
  board::PutString("bad inputs: ");
  board::PutUnsigned(sizeof(cases) / sizeof(cases[0]) + 1);
  board::PutString(" cases checked\n");
}

int Run() {
  Worst worst;
  int evaluated = 0, rejected = 0;
  for (const FixedVector& v : kFixedVectors) {
    CheckVector(v, &worst, &evaluated);
    if (v.expected_status != 0) ++rejected;
  }
  using namespace board;
  PutString("fixed cable vectors: ");
  PutUnsigned(sizeof(kFixedVectors) / sizeof(kFixedVectors[0]));
  PutString(" points x 3 orders, ");
  PutUnsigned(static_cast<std::uint64_t>(evaluated));
  PutString(" evaluations checked (bit-identical to the host's), ");
  PutUnsigned(static_cast<std::uint64_t>(rejected));
  PutString(" points beyond nu < 4 or eta <= 1/8 rejected as expected\n");
  PutString("target fixed max |error|: L0 ");
  PutUnsigned(static_cast<std::uint64_t>(worst.length_units));
  PutString(" units of 2^-20 m, tan ");
  PutUnsigned(static_cast<std::uint64_t>(worst.tan_units));
  PutString(" units of 2^-22; worst error/bound: L0 ");
  PutRatio(worst.length_permille, 1000, 3);
  PutString(", tan ");
  PutRatio(worst.tan_permille, 1000, 3);
  PutString("\n");
  CheckBadInputs();
  PutString("stack high-water mark: ");
  PutUnsigned(StackHighWaterBytes());
  PutString(" bytes\n");
  PutString(failures == 0 ? "PASS" : "FAIL");
  PutString(" cable_fixed_vectors_test: ");
  PutUnsigned(static_cast<std::uint64_t>(failures));
  PutString(" failures\n");
  return failures == 0 ? 0 : 1;
}

}  // namespace
}  // namespace cdpr::target_tests

int main() { return cdpr::target_tests::Run(); }
