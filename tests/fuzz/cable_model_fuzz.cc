// Fuzzes every entry point of the float cable model with arbitrary bit patterns. Properties: no crash, no UB
// (ASan + UBSan), no NaN or infinity in any output of a kOk result, outputs untouched on error, and statuses
// consistent with the inputs (a non-finite input always gives kNotFinite, a non-positive span kSpanNotPositive).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "cable/catenary.h"
#include "cable/forward_model.h"

namespace {

using namespace cdpr::cable;

float TakeFloat(const std::uint8_t*& data, std::size_t& size) {
  float v = 0.0f;
  if (size >= sizeof v) {
    std::memcpy(&v, data, sizeof v);
    data += sizeof v;
    size -= sizeof v;
  }
  return v;
}

void RequireAt(bool property, int line) {
  if (!property) {
    std::fprintf(stderr, "cable_model_fuzz: property at line %d violated\n", line);
    std::abort();
  }
}
#define Require(property) RequireAt((property), __LINE__)

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const float tbx = TakeFloat(data, size);
  const float xb = TakeFloat(data, size);
  const float zb = TakeFloat(data, size);
  const float w = TakeFloat(data, size);
  const float ea = TakeFloat(data, size);
  const int order = size > 0 ? int(data[0] % 5) : 3;  // includes the invalid orders 0 and 4
  const PlaneEndpoint<float> end{xb, zb};
  const CableProperties<float> cable{w, ea};
  const bool any_not_finite =
      !std::isfinite(tbx) || !std::isfinite(xb) || !std::isfinite(zb) || !std::isfinite(w) || !std::isfinite(ea);

  CableEvaluation<float> e{};
  const CableEvaluation<float> before = e;
  const Status s = Evaluate(tbx, end, cable, static_cast<SeriesOrder>(order), &e);
  if (s == Status::kOk) {
    Require(std::isfinite(e.unstrained_length_m) && e.unstrained_length_m > 0 && std::isfinite(e.tan_beta_a) &&
            std::isfinite(e.tan_beta_b) && std::isfinite(e.vertical_force_b_n) && std::isfinite(e.tension_b_n) &&
            std::isfinite(e.max_tension_n) && std::isfinite(e.nu) && std::isfinite(e.eta) && e.eta < 1.0f);
    Require(!any_not_finite && xb > 0 && tbx > 0 && w > 0 && ea > 0 && order >= 1 && order <= 3);
  } else {
    Require(std::memcmp(&e, &before, sizeof e) == 0);
    if (order >= 1 && order <= 3 && any_not_finite) Require(s == Status::kNotFinite);
    if (order >= 1 && order <= 3 && !any_not_finite && !(xb > 0)) Require(s == Status::kSpanNotPositive);
  }

  float c1 = 0;
  if (IntegrationConstantC1(tbx, end, w, &c1) == Status::kOk) Require(std::isfinite(c1));
  EndSlopes<float> slopes{};
  if (Slopes(tbx, end, w, &slopes) == Status::kOk) {
    Require(std::isfinite(slopes.tan_beta_a) && std::isfinite(slopes.tan_beta_b));
  }
  float value = 0;
  if (LinearizedVerticalForce(tbx, end, w, &value) == Status::kOk) Require(std::isfinite(value));
  if (ElasticOnlyLength(end, tbx, ea, &value) == Status::kOk) Require(std::isfinite(value) && value > 0);
  if (MaximumTension(tbx, zb, xb, w, &value) == Status::kOk) Require(std::isfinite(value));
  if (MinimumHorizontalForce(xb, w, zb, &value) == Status::kOk) Require(std::isfinite(value));

  // Forward model: the same bits read as tension, slope, length.
  CableEndEstimate<float> estimate{};
  if (EstimateCableEnd(tbx, zb, xb, cable, &estimate) == Status::kOk) {
    Require(std::isfinite(estimate.end.span_m) && std::isfinite(estimate.end.height_m) &&
            std::isfinite(estimate.horizontal_force_n) && std::isfinite(estimate.vertical_force_b_n) &&
            std::isfinite(estimate.tension_b_n));
  }
  return 0;
}
