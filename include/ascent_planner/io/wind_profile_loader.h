/// @file wind_profile_loader.h
/// @brief Wind profiles from files: University of Wyoming TEXT:LIST soundings and plain CSV.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "ascent_planner/environment/sounding_atmosphere.h"
#include "ascent_planner/io/config_loader.h"

namespace ascent_planner {

/// A profile read from a file, with what was skipped and the optional thermodynamic levels.
struct LoadedWindProfile {
  /// East and north (m/s) over altitude (m): above sea level for a sounding, above the launch site
  /// for a CSV profile (see altitudes_above_sea_level).
  WindProfileData wind;
  bool altitudes_above_sea_level = false;
  /// Levels with pressure and temperature (same altitude reference as `wind`); empty when the file
  /// has none. They may include levels without wind and miss levels that have it.
  SoundingLevels air;
  /// A sounding's "Station elevation" (m above sea level), or its first level's height when that
  /// line is missing; empty for a CSV profile.
  std::optional<double> station_elevation_m;
  int skipped_rows = 0;    ///< data rows without a usable wind (a missing height, direction or speed)
  int duplicate_rows = 0;  ///< wind rows at an altitude already seen (dropped)
  std::string source;      ///< file name and format
};

/// University of Wyoming "TEXT:LIST" sounding: columns PRES HGHT TEMP DWPT RELH MIXR DRCT SKNT
/// THTA THTE THTV in 7-character fields. DRCT is where the wind blows FROM (deg), SKNT its speed in
/// knots; Eq. 15 turns them into w_E = -w sin(DRCT), w_N = -w cos(DRCT) (from 270 deg: toward east).
/// Heights stay above sea level (HGHT). Levels missing HGHT, DRCT or SKNT are skipped for the wind
/// and counted; levels with HGHT, PRES and TEMP (and DWPT when given) make the air levels.
/// @throws InputError naming the line for text in a numeric column, a truncated row, decreasing
///         heights, a pressure that does not decrease, an implausible value (wind above 150 m/s,
///         PRES outside (0, 1100] hPa, TEMP outside [-123, 77] deg C, DWPT above TEMP), or a file
///         with fewer than two usable wind levels.
LoadedWindProfile parseSounding(const std::string& text, const std::string& source);

/// CSV with header `altitude_m,wind_east_mps,wind_north_mps` (optionally `temperature_k,pressure_pa`
/// and `dew_point_k`), altitudes above the launch site. Rows with an empty wind field are skipped
/// and counted. @throws InputError naming the line, as above.
LoadedWindProfile parseCsvProfile(const std::string& text, const std::string& source);

/// Writes a profile as the CSV that parseCsvProfile reads (altitude_m,wind_east_mps,wind_north_mps):
/// e.g. the wind a tracking controller measured, for the planner. @throws InputError if the file
/// cannot be written.
void writeWindProfileCsv(const std::string& path, const WindProfileData& profile);

/// Reads a file and picks the format from its content (a PRES/HGHT header means a sounding).
/// @throws InputError for a file that cannot be read or parsed.
LoadedWindProfile loadWindProfile(const std::string& path);

}  // namespace ascent_planner
