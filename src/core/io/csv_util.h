// Internal helper (not installed): the CSV splitting shared by the trajectory and profile readers.
#pragma once

#include <cmath>
#include <exception>
#include <sstream>
#include <string>
#include <vector>

namespace ascent_planner {
namespace detail {

/// `s` without leading and trailing blanks (spaces, tabs, a CR).
inline std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r"), e = s.find_last_not_of(" \t\r");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

/// A line the readers skip: only blanks, or a comment starting with '#'.
inline bool isBlankOrComment(const std::string& line) { return trim(line).empty() || line[0] == '#'; }

/// Splits one CSV line at commas and trims blanks (and a trailing CR) from each field; a trailing
/// comma gives a last, empty field.
inline std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string field;
  while (std::getline(ss, field, ',')) out.push_back(trim(field));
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
