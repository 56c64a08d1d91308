/// @file wind_profile_loader.h
/// @brief Wind profiles from files: University of Wyoming TEXT:LIST soundings and plain CSV.
#pragma once

#include <string>
#include <vector>

#include "ascent_planner/io/config_loader.h"

namespace ascent_planner {

/// A profile read from a file, with what was skipped and the optional thermodynamic columns.
struct LoadedWindProfile {
  WindProfileData wind;               ///< altitude above the launch site (m), east and north (m/s)
  std::vector<double> temperature_k;  ///< empty when the file has none
  std::vector<double> pressure_pa;    ///< empty when the file has none
  int skipped_rows = 0;               ///< data rows with a missing field
  int duplicate_rows = 0;             ///< rows at an altitude already seen (dropped)
  std::string source;                 ///< file name and format
  double reference_altitude_m = 0.0;  ///< what was subtracted from the file's heights (station elevation)
};

/// University of Wyoming "TEXT:LIST" sounding: columns PRES HGHT TEMP DWPT RELH MIXR DRCT SKNT
/// THTA THTE THTV in 7-character fields. DRCT is where the wind blows FROM (deg), SKNT its speed in
/// knots; Eq. 15 turns them into w_E = -w sin(DRCT), w_N = -w cos(DRCT) (from 270 deg: toward east).
/// Heights are taken above the station ("Station elevation" or the first level). Levels missing
/// HGHT, DRCT or SKNT are skipped and counted.
/// @throws InputError naming the line for text in a numeric column, a truncated row,
///         decreasing heights, or a file with fewer than two usable levels.
LoadedWindProfile parseSounding(const std::string& text, const std::string& source);

/// CSV with header `altitude_m,wind_east_mps,wind_north_mps` (optionally `temperature_k,pressure_pa`),
/// altitudes above the launch site. Rows with an empty field are skipped and counted.
/// @throws InputError naming the line, as above.
LoadedWindProfile parseCsvProfile(const std::string& text, const std::string& source);

/// Reads a file and picks the format from its content (a PRES/HGHT header means a sounding).
/// @throws InputError for a file that cannot be read or parsed.
LoadedWindProfile loadWindProfile(const std::string& path);

}  // namespace ascent_planner
