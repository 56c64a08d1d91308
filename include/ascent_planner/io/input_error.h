/// @file input_error.h
/// @brief The one error type of every input format the core reads (YAML configuration and
///        scenarios, soundings, CSV profiles, control schedules, trajectory files).
#pragma once

#include <stdexcept>

namespace ascent_planner {

/// An unreadable, malformed or out-of-range input; the message names the file and the key or
/// line, e.g. "via200.yaml: airship.volume_m3: must be positive (got -1)".
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace ascent_planner
