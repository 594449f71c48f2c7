// Status codes of the cable model. Every entry point that can receive bad input returns one of these
// instead of a NaN; the output is left untouched unless the status is kOk.
#pragma once

#include <cstdint>

namespace cdpr::cable {

enum class [[nodiscard]] Status : std::uint8_t{
    kOk = 0,
    kSpanNotPositive,             // xb <= 0: violates (16a) of papers/000
    kHorizontalForceNotPositive,  // tbx <= 0: violates (16b); a cable cannot push
    kWeightNotPositive,           // w <= 0 (a massless cable needs no catenary: use MasslessLength)
    kStiffnessNotPositive,        // EA <= 0
    kNotFinite,                   // NaN or infinity in an input
    kTooSlack,                    // nu = w xb / tbx above kMaxNu: the hyperbolic terms would overflow
    kOverflow,                    // a result is not representable in the scalar type
    kStrainTooLarge,              // eta = max tension / EA0 >= 1: the series (31) in R diverges
    kInvalidOrder,                // series order not 1, 2 or 3
    kTensionNotPositive,          // measured tension magnitude <= 0 (slack cable)
    kLengthNotPositive,           // unstrained length <= 0
    kSlopeNotBelowVertical,       // |slope| infinite: a vertical tangent at the exit point has no catenary plane
    kNullOutput,                  // output pointer is null
};

// Every enum of the project prints the same way: a constexpr Name() overload next to the enum (found by
// argument-dependent lookup, so `Name(status)` prints any of them; the DBC's enums get theirs from
// firmware/protocol/generate_codec.py), a switch over every enumerator (-Wswitch flags a missing one) and
// "unknown" for a value outside the enum.
constexpr const char* Name(Status status) {
  switch (status) {
    case Status::kOk: return "ok";
    case Status::kSpanNotPositive: return "span_not_positive";
    case Status::kHorizontalForceNotPositive: return "horizontal_force_not_positive";
    case Status::kWeightNotPositive: return "weight_not_positive";
    case Status::kStiffnessNotPositive: return "stiffness_not_positive";
    case Status::kNotFinite: return "not_finite";
    case Status::kTooSlack: return "too_slack";
    case Status::kOverflow: return "overflow";
    case Status::kStrainTooLarge: return "strain_too_large";
    case Status::kInvalidOrder: return "invalid_order";
    case Status::kTensionNotPositive: return "tension_not_positive";
    case Status::kLengthNotPositive: return "length_not_positive";
    case Status::kSlopeNotBelowVertical: return "slope_not_below_vertical";
    case Status::kNullOutput: return "null_output";
  }
  return "unknown";
}

}  // namespace cdpr::cable
