#include "coordinator/pose_csv.h"

#include <array>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace cdpr::coordinator {
namespace {

// The seven quantities, each with the unit spellings accepted and their factor to SI.
struct ColumnKind {
  const char* quantity;
  std::array<std::pair<const char*, double>, 2> spellings;
};
constexpr double kDegree = 3.14159265358979323846 / 180.0;
constexpr std::array<ColumnKind, 7> kColumns{{
    {"time", {{{"t_s", 1.0}, {"time_s", 1.0}}}},
    {"x", {{{"x_m", 1.0}, {"x_mm", 1e-3}}}},
    {"y", {{{"y_m", 1.0}, {"y_mm", 1e-3}}}},
    {"z", {{{"z_m", 1.0}, {"z_mm", 1e-3}}}},
    {"roll", {{{"roll_deg", kDegree}, {"roll_rad", 1.0}}}},
    {"pitch", {{{"pitch_deg", kDegree}, {"pitch_rad", 1.0}}}},
    {"yaw", {{{"yaw_deg", kDegree}, {"yaw_rad", 1.0}}}},
}};

std::string Trim(std::string_view s) {
  const std::size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string_view::npos) return "";
  const std::size_t b = s.find_last_not_of(" \t\r");
  return std::string(s.substr(a, b - a + 1));
}

std::vector<std::string> Fields(std::string_view line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(
        Trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) return fields;
    start = comma + 1;
  }
}

// strtod also takes hexadecimal ("0x1p3"), which no CSV writer means; refused with its own message.
bool Hexadecimal(const std::string& text) { return text.find_first_of("xX") != std::string::npos; }

// A finite decimal number ("inf" and "nan", which strtod takes too, are not finite).
bool ParseNumber(const std::string& text, double* out) {
  if (text.empty() || Hexadecimal(text)) return false;
  char* end = nullptr;
  *out = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && std::isfinite(*out);
}

// The header line's columns: which field holds each quantity and its factor to SI units. false with
// `message` for an unknown or repeated column or a missing quantity.
bool ReadHeader(const std::vector<std::string>& fields, const std::string& line, std::array<int, 7>* column,
                std::array<double, 7>* to_si_factor, std::string* message) {
  std::array<int, 7>& column_of = *column;
  std::array<double, 7>& factor = *to_si_factor;
  column_of.fill(-1);
  for (std::size_t f = 0; f < fields.size(); ++f) {
    bool known = false;
    for (std::size_t q = 0; q < kColumns.size(); ++q) {
      for (const auto& [name, to_si] : kColumns[q].spellings) {
        if (fields[f] != name) continue;
        if (column_of[q] >= 0) {
          *message = "two columns for " + std::string(kColumns[q].quantity);
          return false;
        }
        column_of[q] = static_cast<int>(f);
        factor[q] = to_si;
        known = true;
      }
    }
    if (!known) {
      *message = "unknown column '" + fields[f] +
                 "' (expected t_s, x_m|x_mm, y_m|y_mm, z_m|z_mm, roll_deg|roll_rad, pitch_deg|pitch_rad, "
                 "yaw_deg|yaw_rad)";
      return false;
    }
  }
  for (std::size_t q = 0; q < kColumns.size(); ++q) {
    if (column_of[q] < 0) {
      *message = std::string("no column for ") + kColumns[q].quantity + " (" + kColumns[q].spellings[0].first + " or " +
                 kColumns[q].spellings[1].first + ") in the header '" + line + "'";
      return false;
    }
  }
  return true;
}

}  // namespace

bool ParsePoseCsv(std::string_view text, const std::string& source_name, std::vector<PoseSample>* out,
                  std::string* error) {
  auto fail = [&](int line, const std::string& message) {
    *error = source_name + ":" + std::to_string(line) + ": " + message;
    return false;
  };
  std::vector<PoseSample> samples;
  std::array<int, 7> column_of{};  // field index of each quantity
  std::array<double, 7> factor{};
  std::size_t field_count = 0;
  std::vector<std::string> header;
  bool have_header = false;
  int line_number = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t eol = text.find('\n', pos);
    const std::string_view raw = text.substr(pos, eol == std::string_view::npos ? std::string_view::npos : eol - pos);
    pos = eol == std::string_view::npos ? text.size() + 1 : eol + 1;
    ++line_number;
    const std::string line = Trim(raw);
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> fields = Fields(line);
    if (!have_header) {
      std::string message;
      if (!ReadHeader(fields, line, &column_of, &factor, &message)) return fail(line_number, message);
      field_count = fields.size();
      header = fields;
      have_header = true;
      continue;
    }
    if (fields.size() != field_count) {
      return fail(line_number,
                  std::to_string(fields.size()) + " fields, the header has " + std::to_string(field_count));
    }
    std::array<double, 7> v{};
    for (std::size_t q = 0; q < kColumns.size(); ++q) {
      const std::string& field = fields[static_cast<std::size_t>(column_of[q])];
      if (Hexadecimal(field)) {
        return fail(line_number, "column " + header[static_cast<std::size_t>(column_of[q])] + ": '" + field +
                                     "' is hexadecimal; write it in decimal");
      }
      if (!ParseNumber(field, &v[q])) {
        return fail(line_number, "column " + header[static_cast<std::size_t>(column_of[q])] + ": '" + field +
                                     "' is not a finite number");
      }
      v[q] *= factor[q];
    }
    if (v[0] < 0) return fail(line_number, "t = " + fields[static_cast<std::size_t>(column_of[0])] + " s is negative");
    if (!samples.empty() && !(v[0] > samples.back().time_s)) {
      return fail(line_number, "t = " + fields[static_cast<std::size_t>(column_of[0])] +
                                   " s is not after the previous row's (line " + std::to_string(samples.back().line) +
                                   ")");
    }
    PoseSample s;
    s.time_s = v[0];
    s.position_m = robot::Vector3(v[1], v[2], v[3]);
    s.xyz_euler_rad = robot::Vector3(v[4], v[5], v[6]);
    s.line = line_number;
    samples.push_back(s);
  }
  if (!have_header) return fail(line_number, "no header line (t_s, x_m, y_m, z_m, roll_deg, pitch_deg, yaw_deg)");
  if (samples.size() < 2)
    return fail(line_number, "a trajectory needs at least two rows, this file has " + std::to_string(samples.size()));
  *out = std::move(samples);
  return true;
}

bool LoadPoseCsv(const std::string& path, std::vector<PoseSample>* out, std::string* error) {
  std::ifstream file(path);
  if (!file) {
    *error = "cannot read the trajectory file '" + path + "'";
    return false;
  }
  std::stringstream text;
  text << file.rdbuf();
  return ParsePoseCsv(text.str(), path, out, error);
}

}  // namespace cdpr::coordinator
