// Writes the test vectors of the on-target cable-model test (firmware/target_tests/cable_vectors_test.cc):
// points of the cable model's accuracy envelope (its corners and a seeded log-uniform sweep) for the
// CoGiRo and the camera-robot cable, with the expected L0 (orders 1-3), tan(beta) at both ends, nu and eta
// from the LITERAL formulas (15), (17), (31) of papers/000 evaluated in __float128 (113-bit significand) --
// not the reformulated code under test. As a guard on the oracle itself, every point is also evaluated by
// the reformulated model in long double, and the generator fails if the two disagree beyond long double
// rounding (a cancellation the quad precision did not absorb would show there first).
//   cable_vectors_gen <points per cable> <output.inc>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "cable/catenary.h"
#include "cable_reference/envelope.h"
#include "cable_reference/float128_math.h"
#include "cable_reference/literal_catenary.h"

namespace {

using cdpr::cable::CableEvaluation;
using cdpr::cable::CableProperties;
using cdpr::cable::PlaneEndpoint;
using cdpr::cable::SeriesOrder;
using cdpr::cable::Status;
using cdpr::cable_reference::EnvelopePoint;
using cdpr::cable_reference::Quad;
using cdpr::cable_reference::SteelCable;

constexpr SteelCable kCables[] = {cdpr::cable_reference::kCogiroCable, cdpr::cable_reference::kCameraRobotCable};
// Points with eta this close to 1 are left out: which side of the kStrainTooLarge limit a float evaluation
// falls on is then a matter of rounding.
constexpr double kEtaMargin = 1e-4;

struct Row {
  EnvelopePoint p;
  int cable;
  Status status;
  double length[3], tan_b, tan_a, nu, eta;
};

double LengthBound(double length_m) { return 4e-6 + 2e-7 * length_m; }
double SlopeBound(double tan_beta) { return 2e-6 * (1.0 + std::fabs(tan_beta)); }

// Relative agreement expected between the long double reformulation and the quad literal formulas.
bool Agrees(long double ours, Quad reference, double scale) {
  const double diff = std::fabs(double(Quad(ours) - reference));
  return diff <= 1e-15 * (scale + std::fabs(double(reference)));
}

bool MakeRow(const EnvelopePoint& p, int cable_index, Row* row) {
  const SteelCable& c = kCables[cable_index];
  row->p = p;
  row->cable = cable_index;
  cdpr::cable::literal::LiteralEvaluation<Quad> ref[3];
  for (int order = 1; order <= 3; ++order) {
    ref[order - 1] = cdpr::cable::literal::Evaluate<Quad>(p.horizontal_force_n, p.span_m, p.height_m,
                                                          Quad(c.weight_per_length_n_per_m), Quad(c.axial_stiffness_n),
                                                          static_cast<SeriesOrder>(order));
    row->length[order - 1] = double(ref[order - 1].unstrained_length_m);
  }
  const auto& r3 = ref[2];
  row->tan_b = double(r3.tan_beta_b);
  row->tan_a = double(r3.tan_beta_a);
  row->nu = double(r3.nu);
  row->eta = double(r3.eta);
  if (std::fabs(row->eta - 1.0) < kEtaMargin) return false;
  row->status = row->eta >= 1.0 ? Status::kStrainTooLarge : Status::kOk;
  if (row->status != Status::kOk) return true;

  const CableProperties<long double> props{c.weight_per_length_n_per_m, c.axial_stiffness_n};
  for (int order = 1; order <= 3; ++order) {
    CableEvaluation<long double> e;
    const Status s =
        cdpr::cable::Evaluate<long double>(p.horizontal_force_n, PlaneEndpoint<long double>{p.span_m, p.height_m},
                                           props, static_cast<SeriesOrder>(order), &e);
    const auto& r = ref[order - 1];
    if (s != Status::kOk || !Agrees(e.unstrained_length_m, r.unstrained_length_m, 0.0) ||
        !Agrees(e.tan_beta_b, r.tan_beta_b, 1.0) || !Agrees(e.tan_beta_a, r.tan_beta_a, 1.0)) {
      std::fprintf(stderr,
                   "cable_vectors_gen: oracle check failed (%s) at tbx=%a xb=%a zb=%a order %d: status %s, "
                   "L0 %.21Lg vs %.21g, tan_b %.21Lg vs %.21g\n",
                   c.name, double(p.horizontal_force_n), double(p.span_m), double(p.height_m), order,
                   cdpr::cable::Name(s), e.unstrained_length_m, double(r.unstrained_length_m), e.tan_beta_b,
                   double(r.tan_beta_b));
      std::exit(1);
    }
  }
  return true;
}

void PrintDouble(std::FILE* f, double v) { std::fprintf(f, "%a", v); }

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s <sampled points per cable> <output.inc>\n", argv[0]);
    return 2;
  }
  const int per_cable = std::atoi(argv[1]);
  std::vector<Row> rows;
  int left_out = 0;
  for (int ci = 0; ci < 2; ++ci) {
    std::vector<EnvelopePoint> points = cdpr::cable_reference::EnvelopeCorners();
    cdpr::cable_reference::EnvelopeSampler sampler(0x7A96E7u + static_cast<unsigned>(ci));
    for (int i = 0; i < per_cable; ++i) points.push_back(sampler.Next());
    for (const EnvelopePoint& p : points) {
      Row row;
      if (MakeRow(p, ci, &row)) {
        rows.push_back(row);
      } else {
        ++left_out;
      }
    }
  }

  // The host's float evaluation of the same vectors (glibc libm), for comparison with the target's.
  double host_length[3] = {0, 0, 0}, host_tan_b = 0, host_tan_a = 0, host_length_ratio = 0, host_tan_ratio = 0;
  for (const Row& row : rows) {
    if (row.status != Status::kOk) continue;
    const SteelCable& c = kCables[row.cable];
    const CableProperties<float> props{c.weight_per_length_n_per_m, c.axial_stiffness_n};
    for (int order = 1; order <= 3; ++order) {
      CableEvaluation<float> e;
      const Status s =
          cdpr::cable::Evaluate<float>(row.p.horizontal_force_n, PlaneEndpoint<float>{row.p.span_m, row.p.height_m},
                                       props, static_cast<SeriesOrder>(order), &e);
      if (s != Status::kOk) {
        host_length_ratio = INFINITY;
        continue;
      }
      const double el = std::fabs(double(e.unstrained_length_m) - row.length[order - 1]);
      host_length[order - 1] = std::fmax(host_length[order - 1], el);
      host_length_ratio = std::fmax(host_length_ratio, el / LengthBound(row.length[order - 1]));
      if (order == 3) {
        const double eb = std::fabs(double(e.tan_beta_b) - row.tan_b);
        const double ea = std::fabs(double(e.tan_beta_a) - row.tan_a);
        host_tan_b = std::fmax(host_tan_b, eb);
        host_tan_a = std::fmax(host_tan_a, ea);
        host_tan_ratio = std::fmax(host_tan_ratio, std::fmax(eb / SlopeBound(row.tan_b), ea / SlopeBound(row.tan_a)));
      }
    }
  }

  std::FILE* f = std::fopen(argv[2], "w");
  if (f == nullptr) {
    std::perror(argv[2]);
    return 1;
  }
  std::fprintf(f, "// Generated by tests/target/cable_vectors_gen.cc (%d sampled points per cable); do not edit.\n",
               per_cable);
  std::fprintf(f, "// %zu vectors, %d left out with |eta - 1| < %g.\n", rows.size(), left_out, kEtaMargin);
  std::fprintf(f, "namespace cdpr::target_tests {\n\n");
  std::fprintf(f, "inline constexpr CableVectorCable kVectorCables[] = {\n");
  for (const SteelCable& c : kCables) {
    std::fprintf(f, "    {\"%s\", %af, %af},\n", c.name, double(c.weight_per_length_n_per_m),
                 double(c.axial_stiffness_n));
  }
  std::fprintf(f, "};\n\n");
  std::fprintf(f, "inline constexpr HostFloatErrors kHostFloatErrors = {{");
  for (int o = 0; o < 3; ++o) {
    PrintDouble(f, host_length[o]);
    std::fprintf(f, o < 2 ? ", " : "}, ");
  }
  PrintDouble(f, host_tan_b);
  std::fprintf(f, ", ");
  PrintDouble(f, host_tan_a);
  std::fprintf(f, ", ");
  PrintDouble(f, host_length_ratio);
  std::fprintf(f, ", ");
  PrintDouble(f, host_tan_ratio);
  std::fprintf(f, "};\n\n");
  std::fprintf(f, "inline constexpr CableVector kCableVectors[] = {\n");
  for (const Row& r : rows) {
    std::fprintf(f, "    {%af, %af, %af, %d, %d, {", double(r.p.horizontal_force_n), double(r.p.span_m),
                 double(r.p.height_m), r.cable, static_cast<int>(r.status));
    for (int o = 0; o < 3; ++o) {
      PrintDouble(f, r.length[o]);
      std::fprintf(f, o < 2 ? ", " : "}, ");
    }
    PrintDouble(f, r.tan_b);
    std::fprintf(f, ", ");
    PrintDouble(f, r.tan_a);
    std::fprintf(f, ", ");
    PrintDouble(f, r.nu);
    std::fprintf(f, ", ");
    PrintDouble(f, r.eta);
    std::fprintf(f, "},\n");
  }
  std::fprintf(f, "};\n\n}  // namespace cdpr::target_tests\n");
  if (std::fclose(f) != 0) {
    std::perror(argv[2]);
    return 1;
  }
  std::printf(
      "cable_vectors_gen: %zu vectors (%d left out near eta = 1); host float max |error|: L0 %.3g %.3g %.3g m "
      "(orders 1-3), tan_b %.3g, tan_a %.3g, worst error/bound L0 %.3f tan %.3f\n",
      rows.size(), left_out, host_length[0], host_length[1], host_length[2], host_tan_b, host_tan_a, host_length_ratio,
      host_tan_ratio);
  return 0;
}
