// Status codes of tension distribution (host). Every result also carries a message naming the value at fault.
#pragma once

namespace cdpr::tension {

enum class [[nodiscard]] Status{
    kOk = 0,
    kBadInput,               // a problem field out of range (message names it)
    kSingularWrenchMatrix,   // rank W < n: the pose cannot balance a general wrench
    kInfeasible,             // no tension vector meets the bounds; the result names the violated bounds
    kUnsupportedRedundancy,  // m - n larger than the method handles ((a)'s polygon centroid: m - n <= 2)
    kSlopeUndefined,         // an iterate left the catenary's domain (tbx <= 0 or nu too large) at some cable
    kIterateInfeasible,      // (b): the frozen-slope problem of an iterate has no solution within the bounds, so
                             // the fixed-point iteration cannot go on (the coupled problem itself may be feasible)
    kDiverged,               // the iteration's steps grew without bound
    kNotConverged,           // the iteration limit was reached with the steps still above the tolerance
};

constexpr const char* Name(Status s) {
  switch (s) {
    case Status::kOk: return "ok";
    case Status::kBadInput: return "bad_input";
    case Status::kSingularWrenchMatrix: return "singular_wrench_matrix";
    case Status::kInfeasible: return "infeasible";
    case Status::kUnsupportedRedundancy: return "unsupported_redundancy";
    case Status::kSlopeUndefined: return "slope_undefined";
    case Status::kIterateInfeasible: return "iterate_infeasible";
    case Status::kDiverged: return "diverged";
    case Status::kNotConverged: return "not_converged";
  }
  return "unknown";
}

}  // namespace cdpr::tension
