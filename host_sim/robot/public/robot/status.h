// Status codes of the host robot model. Host code also gets a message naming the bad value.
#pragma once

namespace cdpr::robot {

enum class [[nodiscard]] Status{
    kOk = 0,
    kFileNotReadable,  // the JSON file could not be opened
    kParseError,       // not JSON
    kMissingKey,       // a required key is absent
    kBadValue,         // a value out of its physical range (message names it)
    kTooManyCables,    // more than kMaxCables
    kBadPose,          // non-finite position or rotation not orthonormal
    kVerticalCable,    // a cable with span (horizontal distance A->B) <= 0: no vertical plane
    kSizeMismatch,     // a per-cable vector with the wrong length
};

constexpr const char* Name(Status s) {
  switch (s) {
    case Status::kOk: return "ok";
    case Status::kFileNotReadable: return "file_not_readable";
    case Status::kParseError: return "parse_error";
    case Status::kMissingKey: return "missing_key";
    case Status::kBadValue: return "bad_value";
    case Status::kTooManyCables: return "too_many_cables";
    case Status::kBadPose: return "bad_pose";
    case Status::kVerticalCable: return "vertical_cable";
    case Status::kSizeMismatch: return "size_mismatch";
  }
  return "unknown";
}

}  // namespace cdpr::robot
