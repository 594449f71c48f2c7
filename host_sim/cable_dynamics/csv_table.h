// Test support: a numeric CSV file with a header row, read into named columns.
#pragma once

#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace cdpr::cable_dynamics::testing {

using CsvTable = std::map<std::string, std::vector<double>>;

// Empty on a missing file; every row must have one number per header name.
inline CsvTable ReadCsv(const std::string& path) {
  CsvTable table;
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line)) return table;
  std::vector<std::string> names;
  std::stringstream header(line);
  for (std::string name; std::getline(header, name, ',');) names.push_back(name);
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string cell;
    for (const std::string& name : names) {
      if (!std::getline(row, cell, ',')) return {};
      table[name].push_back(std::stod(cell));
    }
  }
  return table;
}

}  // namespace cdpr::cable_dynamics::testing
