// Reading the simulator's JSON inputs (scenarios, tolerance envelopes): an object that knows its keys and
// refuses the others with the nearest known one, and number keys with their ranges. Private to cdpr_sim_lib.
#pragma once

#include <algorithm>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "sim/scenario.h"  // DidYouMean

namespace cdpr::sim {

using Json = nlohmann::json;

// A number as the messages print it: up to 10 significant digits.
std::string Format(double v);

// A JSON object with the keys its level knows. Every read names a listed key (a read of an
// unlisted one throws std::logic_error, a bug of the loader that any test loading a scenario finds), so the
// list that unknown keys are checked against is the list of what is read.
class Object {
 public:
  Object(const Json& j, std::string prefix, std::vector<std::string_view> known)
      : j_(j), prefix_(std::move(prefix)), known_(std::move(known)) {}

  // The value of `key`, nullptr when absent.
  const Json* Get(std::string_view key) const {
    if (std::find(known_.begin(), known_.end(), key) == known_.end()) {
      throw std::logic_error("json reader: '" + std::string(key) + "' is read but not listed as known");
    }
    const auto it = j_.find(std::string(key));
    return it == j_.end() ? nullptr : &*it;
  }
  bool Has(std::string_view key) const { return Get(key) != nullptr; }
  const std::string& prefix() const { return prefix_; }

  // false with `error` naming the first of `keys` present with a value that is not a string, so that the
  // typed reads after it cannot meet one.
  bool RefuseNonStrings(std::initializer_list<std::string_view> keys, std::string* error) const {
    for (const std::string_view key : keys) {
      const Json* v = Get(key);
      if (v == nullptr || v->is_string()) continue;
      const std::string value = v->is_null() ? "" : " " + v->dump().substr(0, 40);
      *error = prefix_ + "'" + std::string(key) + "' must be a string, not " + v->type_name() + value;
      return false;
    }
    return true;
  }

  // false with `error` for the first key that is not listed, with the nearest listed one.
  bool RefuseUnknownKeys(std::string* error) const {
    for (const auto& it : j_.items()) {
      if (std::find(known_.begin(), known_.end(), it.key()) != known_.end()) continue;
      *error = prefix_ + "unknown key '" + it.key() + "'" + DidYouMean(it.key(), known_);
      return false;
    }
    return true;
  }

 private:
  const Json& j_;
  std::string prefix_;
  std::vector<std::string_view> known_;
};

// A number key, its valid range, and where it goes.
struct NumberKey {
  const char* key;
  double* out;
  double min, max;
  bool min_open;  // (min, max] rather than [min, max]
};

// false with `error` when `k.key` is present and not a finite number inside its range; absent: kept.
bool Number(const Object& o, const NumberKey& k, std::string* error);
bool Numbers(const Object& o, std::initializer_list<NumberKey> keys, std::string* error);

}  // namespace cdpr::sim
