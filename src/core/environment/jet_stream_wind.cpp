#include "ascent_planner/environment/jet_stream_wind.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "ascent_planner/math/polynomial.h"

namespace ascent_planner {

JetStreamWind::JetStreamWind(const JetStreamParameters& p) : p_(p) {
  if (!(p_.std_altitude_m > 0.0)) throw std::invalid_argument("jet_stream.std_altitude_m must be positive");
  if (!(p_.valid_max_m > p_.valid_min_m))
    throw std::invalid_argument("jet_stream.valid_max_m must exceed jet_stream.valid_min_m");
}

WindSample JetStreamWind::at(double h) const {
  const bool outside = h < p_.valid_min_m || h > p_.valid_max_m;
  const double hc = std::min(std::max(h, p_.valid_min_m), p_.valid_max_m);
  const double hb = (hc - p_.mean_altitude_m) / p_.std_altitude_m, inv = 1.0 / p_.std_altitude_m;
  WindSample s;
  const PolynomialSample e = polynomialWithDerivatives(p_.east, hb), n = polynomialWithDerivatives(p_.north, hb);
  s.east_mps = e.value;
  s.north_mps = n.value;
  if (!outside) {
    s.deast_dh = e.d1 * inv;
    s.dnorth_dh = n.d1 * inv;
    s.d2east_dh2 = e.d2 * inv * inv;
    s.d2north_dh2 = n.d2 * inv * inv;
  }
  return s;
}

}  // namespace ascent_planner
