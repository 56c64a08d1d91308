// Internal helper (not installed): the CSV splitting shared by the trajectory and profile readers.
#pragma once

#include <cmath>
#include <exception>
#include <sstream>
#include <string>
#include <vector>

namespace ascent_planner {
namespace detail {

/// Splits one CSV line at commas and trims blanks (and a trailing CR) from each field; a trailing
/// comma gives a last, empty field.
inline std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string field;
  while (std::getline(ss, field, ',')) {
    const auto b = field.find_first_not_of(" \t\r"), e = field.find_last_not_of(" \t\r");
    out.push_back(b == std::string::npos ? "" : field.substr(b, e - b + 1));
  }
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

/// Parses the whole of `s` as a finite number; false for blanks, text, trailing characters or
/// infinities (the caller names the file, line and column).
inline bool parseNumber(const std::string& s, double& v) {
  std::size_t used = 0;
  try {
    v = std::stod(s, &used);
  } catch (const std::exception&) {
    return false;
  }
  return used == s.size() && std::isfinite(v);
}

}  // namespace detail
}  // namespace ascent_planner
