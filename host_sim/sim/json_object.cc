#include "json_object.h"

#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

namespace cdpr::sim {
namespace {

// Optimal string alignment distance: insertions, deletions, substitutions and swaps of neighbours (the usual
// typing slips) cost 1 each.
std::size_t EditDistance(std::string_view a, std::string_view b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t k = 0; k <= b.size(); ++k) d[0][k] = k;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    for (std::size_t k = 1; k <= b.size(); ++k) {
      const std::size_t cost = a[i - 1] == b[k - 1] ? 0 : 1;
      d[i][k] = std::min({d[i - 1][k] + 1, d[i][k - 1] + 1, d[i - 1][k - 1] + cost});
      if (i > 1 && k > 1 && a[i - 1] == b[k - 2] && a[i - 2] == b[k - 1])
        d[i][k] = std::min(d[i][k], d[i - 2][k - 2] + 1);
    }
  }
  return d[a.size()][b.size()];
}

}  // namespace

std::string Format(double v) {
  std::ostringstream o;
  o << std::setprecision(10) << v;
  return o.str();
}

std::string DidYouMean(std::string_view key, const std::vector<std::string_view>& known) {
  std::string_view best;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  const std::size_t near = std::max<std::size_t>(2, key.size() / 3);
  for (std::string_view k : known) {
    // The distance is at least the lengths' difference: skip what cannot be near (and a huge key's matrix).
    if (key.size() > k.size() + near) continue;
    // A name without its unit suffix ("mass" for "mass_kg") is the commonest slip of all.
    const bool unit_dropped = k.size() > key.size() && k.substr(0, key.size()) == key && k[key.size()] == '_' &&
                              k.find('_', key.size() + 1) == std::string_view::npos;
    const std::size_t d = unit_dropped ? 1 : EditDistance(key, k);
    if (d < best_distance) {
      best_distance = d;
      best = k;
    }
  }
  if (!best.empty() && best_distance <= near) {
    return " (did you mean '" + std::string(best) + "'?)";
  }
  std::string list;
  for (std::string_view k : known) list += (list.empty() ? "" : ", ") + std::string(k);
  return known.empty() ? std::string() : " (known: " + list + ")";
}

bool Number(const Object& o, const NumberKey& k, std::string* error) {
  const Json* v = o.Get(k.key);
  if (v == nullptr) return true;  // optional: keep the default
  if (!v->is_number()) {
    *error = o.prefix() + "'" + k.key + "' is not a number";
    return false;
  }
  const double x = v->get<double>();
  if (!std::isfinite(x) || (k.min_open ? !(x > k.min) : !(x >= k.min)) || !(x <= k.max)) {
    *error = o.prefix() + "'" + k.key + "' = " + Format(x) +
             (std::isinf(k.max)
                  ? std::string(k.min_open ? " must be > " : " must be >= ") + Format(k.min)
                  : " is outside " + std::string(k.min_open ? "(" : "[") + Format(k.min) + ", " + Format(k.max) + "]");
    return false;
  }
  *k.out = x;
  return true;
}

bool Numbers(const Object& o, std::initializer_list<NumberKey> keys, std::string* error) {
  for (const NumberKey& k : keys) {
    if (!Number(o, k, error)) return false;
  }
  return true;
}

}  // namespace cdpr::sim
