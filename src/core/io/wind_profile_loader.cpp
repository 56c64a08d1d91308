#include "ascent_planner/io/wind_profile_loader.h"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "ascent_planner/common/types.h"
#include "ascent_planner/environment/tabulated_wind.h"
#include "csv_util.h"

namespace ascent_planner {

namespace {

constexpr double kKnot = 0.514444;   // m/s
constexpr double kCelsius = 273.15;  // K

[[noreturn]] void fail(const std::string& source, int line, const std::string& what) {
  throw InputError(source + (line > 0 ? ":" + std::to_string(line) : "") + ": " + what);
}

std::string str(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

/// Parses a whole field as a finite number; false for blank; throws for text.
bool number(const std::string& field, double& v, const std::string& source, int line, const char* column) {
  const std::string s = detail::trim(field);
  if (s.empty()) return false;
  if (!detail::parseNumber(s, v)) fail(source, line, std::string("column ") + column + " is not a number: '" + s + "'");
  return true;
}

void plausibleWind(double v, const std::string& source, int line, const std::string& what) {
  if (std::abs(v) > kMaxPlausibleWindMps)
    fail(source, line, what + " = " + str(v) + " m/s is outside +-" + str(kMaxPlausibleWindMps) + " m/s");
}

/// Appends a wind level; drops an altitude already seen, rejects a lower one.
void addLevel(LoadedWindProfile& p, const std::string& source, double h, double east, double north, int line) {
  if (std::abs(h) > kMaxPlausibleAltitudeM)
    fail(source, line, "altitude " + str(h) + " m is outside +-" + str(kMaxPlausibleAltitudeM) + " m");
  if (!p.wind.altitude_m.empty()) {
    const double last = p.wind.altitude_m.back();
    if (h == last) {
      ++p.duplicate_rows;
      return;
    }
    if (h < last) fail(source, line, "heights must increase (" + str(h) + " m after " + str(last) + " m)");
  }
  p.wind.altitude_m.push_back(h);
  p.wind.east_mps.push_back(east);
  p.wind.north_mps.push_back(north);
}

/// Appends an air level (p in Pa, T and the dew point in K, NaN: none) after checking it.
/// Column names and the units their limits are quoted in.
struct AirColumns {
  const char *pressure, *temperature, *dew_point, *pressure_range, *temperature_range;
};
const AirColumns kSoundingColumns{"PRES", "TEMP", "DWPT", "(0, 1100] hPa", "[-123.15, 76.85] deg C"};
const AirColumns kCsvColumns{"pressure_pa", "temperature_k", "dew_point_k", "(0, 110000] Pa", "[150, 350] K"};

void addAir(LoadedWindProfile& p, const std::string& source, double h, double pres, double T, double Td, int line,
            const AirColumns& c) {
  SoundingLevels& a = p.air;
  if (!(pres > 0.0) || pres > 110000.0)
    fail(source, line, std::string(c.pressure) + " must lie in " + c.pressure_range);
  if (T < 150.0 || T > 350.0) fail(source, line, std::string(c.temperature) + " must lie in " + c.temperature_range);
  if (!std::isnan(Td) && Td > T)
    fail(source, line,
         std::string(c.dew_point) + " must not exceed " + c.temperature + " (" + str(Td) + " K > " + str(T) + " K)");
  if (!std::isnan(Td) && !(virtualTemperature(T, pres, Td) >= T))
    fail(source, line, std::string(c.dew_point) + " gives a vapour pressure at or above " + c.pressure);
  if (!a.altitude_m.empty()) {
    if (h == a.altitude_m.back()) return;  // a repeated level: keep the first
    if (h < a.altitude_m.back())
      fail(source, line, "heights must increase (" + str(h) + " m after " + str(a.altitude_m.back()) + " m)");
    if (!(pres < a.pressure_pa.back())) fail(source, line, std::string(c.pressure) + " must decrease with height");
  }
  a.altitude_m.push_back(h);
  a.pressure_pa.push_back(pres);
  a.temperature_k.push_back(T);
  a.dew_point_k.push_back(Td);
}

void finish(LoadedWindProfile& p, const std::string& source) {
  if (p.wind.altitude_m.size() < 2)
    fail(source, 0, "needs at least two usable levels (found " + std::to_string(p.wind.altitude_m.size()) + ")");
  if (p.air.size() < 2) p.air = SoundingLevels();  // one level cannot make an atmosphere
}

}  // namespace

LoadedWindProfile parseSounding(const std::string& text, const std::string& source) {
  LoadedWindProfile p;
  p.source = source + " (Wyoming TEXT:LIST sounding)";
  p.wind.name = source;
  p.altitudes_above_sea_level = true;
  std::istringstream in(text);
  std::string line;
  int n = 0, header_line = 0;
  bool in_data = false, table_done = false;
  std::vector<std::string> data_lines;
  std::vector<int> data_numbers;
  while (std::getline(in, line)) {
    ++n;
    if (!header_line && line.find("PRES") != std::string::npos && line.find("HGHT") != std::string::npos) {
      header_line = n;
      continue;
    }
    if (header_line && !in_data && !table_done) {  // the units line, then the dashed line before the rows
      if (line.find("-----") != std::string::npos) in_data = true;
      continue;
    }
    if (in_data) {
      if (detail::trim(line).empty() || line.find(':') != std::string::npos ||
          line.find("Station") != std::string::npos || line.find('<') != std::string::npos) {
        in_data = false;  // end of the table
        table_done = true;
      } else {
        data_lines.push_back(line);
        data_numbers.push_back(n);
        continue;
      }
    }
    const auto pos = line.find("Station elevation:");
    if (pos != std::string::npos) {
      double v;
      if (number(line.substr(pos + 18), v, source, n, "Station elevation")) {
        try {
          checkSiteElevation(v, "Station elevation");
        } catch (const std::invalid_argument& e) {
          fail(source, n, e.what());
        }
        p.station_elevation_m = v;
      }
    }
  }
  if (!header_line) fail(source, 0, "no sounding header (PRES HGHT TEMP ... DRCT SKNT) found");
  if (data_lines.empty()) fail(source, 0, "the sounding has no data rows");
  constexpr int kWidth = 7, kColumns = 11;
  std::optional<double> first_height;
  for (std::size_t r = 0; r < data_lines.size(); ++r) {
    std::string l = data_lines[r];
    while (!l.empty() && (l.back() == '\r' || l.back() == ' ')) l.pop_back();
    const int ln = data_numbers[r];
    if (l.size() > static_cast<std::size_t>(kWidth * kColumns + 2))
      fail(source, ln, "row longer than the 11 columns of a sounding");
    auto field = [&](int c) {
      return static_cast<std::size_t>(c * kWidth) < l.size() ? l.substr(c * kWidth, kWidth) : std::string();
    };
    // Fields are right-aligned in 7-character columns: a row whose last character does not end a
    // column was cut off (a truncated download or a hand edit).
    if (l.size() % kWidth != 0) fail(source, ln, "truncated row (ends inside a column)");
    double pres, hght, temp, dwpt, drct, sknt;
    const bool has_p = number(field(0), pres, source, ln, "PRES");
    const bool has_h = number(field(1), hght, source, ln, "HGHT");
    const bool has_t = number(field(2), temp, source, ln, "TEMP");
    const bool has_td = number(field(3), dwpt, source, ln, "DWPT");
    for (int c = 4; c < 6; ++c) {
      double dummy;
      number(field(c), dummy, source, ln, c == 4 ? "RELH" : "MIXR");
    }
    const bool has_d = number(field(6), drct, source, ln, "DRCT");
    const bool has_s = number(field(7), sknt, source, ln, "SKNT");
    for (int c = 8; c < 11; ++c) {
      double dummy;
      number(field(c), dummy, source, ln, c == 8 ? "THTA" : c == 9 ? "THTE" : "THTV");
    }
    if (has_h && !first_height) first_height = hght;
    if (has_h && has_p && has_t)
      addAir(p, source, hght, pres * 100.0, temp + kCelsius, has_td ? dwpt + kCelsius : NAN, ln, kSoundingColumns);
    if (!has_h || !has_d || !has_s) {
      ++p.skipped_rows;
      continue;
    }
    if (drct < 0.0 || drct > 360.0) fail(source, ln, "DRCT must be in [0, 360] deg");
    if (sknt < 0.0) fail(source, ln, "SKNT must not be negative");
    const double w = sknt * kKnot, d = deg2rad(drct);
    plausibleWind(w, source, ln, "SKNT " + str(sknt) + " kt");
    addLevel(p, source, hght, -w * std::sin(d), -w * std::cos(d), ln);  // Eq. 15
  }
  finish(p, source);
  if (!p.station_elevation_m) p.station_elevation_m = first_height;
  return p;
}

LoadedWindProfile parseCsvProfile(const std::string& text, const std::string& source) {
  LoadedWindProfile p;
  p.source = source + " (CSV profile)";
  p.wind.name = source;
  std::istringstream in(text);
  std::string line;
  int n = 0;
  std::vector<std::string> header;
  while (std::getline(in, line)) {
    ++n;
    if (detail::isBlankOrComment(line)) continue;
    header = detail::splitCsv(line);
    break;
  }
  if (header.empty()) fail(source, 0, "empty file (expected header altitude_m,wind_east_mps,wind_north_mps)");
  auto col = [&](const char* name) {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<int>(i);
    return -1;
  };
  const int ch = col("altitude_m"), ce = col("wind_east_mps"), cn = col("wind_north_mps"), ct = col("temperature_k"),
            cp = col("pressure_pa"), cd = col("dew_point_k");
  if (ch < 0 || ce < 0 || cn < 0) fail(source, n, "header must contain altitude_m, wind_east_mps and wind_north_mps");
  if ((ct < 0) != (cp < 0)) fail(source, n, "temperature_k and pressure_pa come together");
  if (cd >= 0 && ct < 0) fail(source, n, "dew_point_k needs temperature_k and pressure_pa");
  const bool thermo = ct >= 0 && cp >= 0;
  while (std::getline(in, line)) {
    ++n;
    if (detail::isBlankOrComment(line)) continue;
    const std::vector<std::string> f = detail::splitCsv(line);
    if (f.size() != header.size())
      fail(source, n, "expected " + std::to_string(header.size()) + " fields, found " + std::to_string(f.size()));
    double h, e, no, t = NAN, pr = NAN, td = NAN;
    const bool has_h = number(f[ch], h, source, n, "altitude_m");
    const bool ok =
        has_h & number(f[ce], e, source, n, "wind_east_mps") & number(f[cn], no, source, n, "wind_north_mps");
    if (thermo) {
      const bool has_t = number(f[ct], t, source, n, "temperature_k"),
                 has_p = number(f[cp], pr, source, n, "pressure_pa");
      if (cd >= 0 && !number(f[cd], td, source, n, "dew_point_k")) td = NAN;
      if (has_h && has_t && has_p) addAir(p, source, h, pr, t, td, n, kCsvColumns);
    }
    if (!ok) {
      ++p.skipped_rows;
      continue;
    }
    plausibleWind(e, source, n, "wind_east_mps");
    plausibleWind(no, source, n, "wind_north_mps");
    addLevel(p, source, h, e, no, n);
  }
  finish(p, source);
  return p;
}

LoadedWindProfile loadWindProfile(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw InputError(path + ": cannot open file");
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string text = ss.str();
  const bool sounding = text.find("PRES") != std::string::npos && text.find("HGHT") != std::string::npos;
  return sounding ? parseSounding(text, path) : parseCsvProfile(text, path);
}

void writeWindProfileCsv(const std::string& path, const WindProfileData& p) {
  std::ofstream f(path);
  if (!f) throw InputError(path + ": cannot open for writing");
  f << "altitude_m,wind_east_mps,wind_north_mps\n" << std::setprecision(10);
  for (std::size_t i = 0; i < p.altitude_m.size(); ++i)
    f << p.altitude_m[i] << ',' << p.east_mps[i] << ',' << p.north_mps[i] << '\n';
  if (!f) throw InputError(path + ": write failed");
}

}  // namespace ascent_planner
