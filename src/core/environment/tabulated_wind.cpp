#include "ascent_planner/environment/tabulated_wind.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace ascent_planner {

namespace {

[[noreturn]] void bad(const std::string& field, std::size_t i, const std::string& what) {
  throw std::invalid_argument(field + "[" + std::to_string(i) + "] " + what);
}

WindSample combine(const CurveSample& e, const CurveSample& n) {
  WindSample s;
  s.east_mps = e.value;
  s.deast_dh = e.d1;
  s.d2east_dh2 = e.d2;
  s.north_mps = n.value;
  s.dnorth_dh = n.d1;
  s.d2north_dh2 = n.d2;
  return s;
}

}  // namespace

void validateWindProfile(const std::vector<double>& h, const std::vector<double>& e, const std::vector<double>& n,
                         const WindProfileFields& f) {
  if (h.size() < 2) throw std::invalid_argument(f.altitude + " needs at least two levels");
  if (e.size() != h.size()) throw std::invalid_argument(f.east + " must have as many entries as " + f.altitude);
  if (n.size() != h.size()) throw std::invalid_argument(f.north + " must have as many entries as " + f.altitude);
  auto wind = [&](const std::string& field, std::size_t i, double v) {
    if (!std::isfinite(v)) bad(field, i, "is not finite");
    if (std::abs(v) > kMaxPlausibleWindMps) {
      std::ostringstream m;
      m << "= " << v << " m/s is outside +-" << kMaxPlausibleWindMps << " m/s";
      bad(field, i, m.str());
    }
  };
  for (std::size_t i = 0; i < h.size(); ++i) {
    if (!std::isfinite(h[i])) bad(f.altitude, i, "is not finite");
    if (std::abs(h[i]) > kMaxPlausibleAltitudeM) {
      std::ostringstream m;
      m << "= " << h[i] << " m is outside +-" << kMaxPlausibleAltitudeM << " m";
      bad(f.altitude, i, m.str());
    }
    if (i > 0 && !(h[i] > h[i - 1])) bad(f.altitude, i, "must exceed the entry before (altitudes strictly increase)");
    wind(f.east, i, e[i]);
    wind(f.north, i, n[i]);
  }
}

TabulatedWind::TabulatedWind(std::string name, std::vector<double> altitude_m, std::vector<double> east_mps,
                             std::vector<double> north_mps, double smoothing_scale_m)
    : name_(std::move(name)), smoothing_scale_m_(smoothing_scale_m) {
  validateWindProfile(altitude_m, east_mps, north_mps);
  if (!std::isfinite(smoothing_scale_m) || smoothing_scale_m < 0.0)
    throw std::invalid_argument("wind smoothing scale must be finite and >= 0 m");
  double closest = altitude_m[1] - altitude_m[0];
  for (std::size_t i = 2; i < altitude_m.size(); ++i) closest = std::min(closest, altitude_m[i] - altitude_m[i - 1]);
  east_ = MonotoneCubic(altitude_m, std::move(east_mps));
  north_ = MonotoneCubic(std::move(altitude_m), std::move(north_mps));
  if (smoothing_scale_m > 0.0 && closest < smoothing_scale_m) {
    smooth_east_ = SmoothingSpline(east_, smoothing_scale_m);
    smooth_north_ = SmoothingSpline(north_, smoothing_scale_m);
  }
}

WindSample TabulatedWind::at(double h) const {
  if (smooth_east_.empty()) return rawAt(h);
  return combine(smooth_east_.evaluate(h), smooth_north_.evaluate(h));
}

WindSample TabulatedWind::rawAt(double h) const { return combine(east_.evaluate(h), north_.evaluate(h)); }

}  // namespace ascent_planner
