// Status of the exact elastic catenary solver. Outputs are written only on kOk.
#pragma once

namespace cdpr::catenary {

enum class [[nodiscard]] Status{
    kOk = 0,
    kNotFinite,                   // NaN or infinity where a finite value is needed
    kSpanNotPositive,             // X <= 0 (papers/000 (16a))
    kLengthNotPositive,           // L0 <= 0
    kWeightNotPositive,           // w <= 0
    kStiffnessNotPositive,        // EA <= 0 (EA = +inf is allowed: inextensible cable)
    kHorizontalForceNotPositive,  // H <= 0 (16b)
    kTensionNotPositive,          // requested end tension <= 0
    kNoSolution,                  // no catenary fits, e.g. an inextensible cable shorter than the chord, or an
                                  // end tension below the least tension any cable between A and B can have
    kNotConverged,                // Newton did not reach the tolerance in the allowed iterations
    kNullOutput,
};

constexpr const char* Name(Status s) {
  switch (s) {
    case Status::kOk: return "ok";
    case Status::kNotFinite: return "not_finite";
    case Status::kSpanNotPositive: return "span_not_positive";
    case Status::kLengthNotPositive: return "length_not_positive";
    case Status::kWeightNotPositive: return "weight_not_positive";
    case Status::kStiffnessNotPositive: return "stiffness_not_positive";
    case Status::kHorizontalForceNotPositive: return "horizontal_force_not_positive";
    case Status::kTensionNotPositive: return "tension_not_positive";
    case Status::kNoSolution: return "no_solution";
    case Status::kNotConverged: return "not_converged";
    case Status::kNullOutput: return "null_output";
  }
  return "unknown";
}

}  // namespace cdpr::catenary
