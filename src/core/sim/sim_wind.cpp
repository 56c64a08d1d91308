#include "ascent_planner/sim/sim_wind.h"

#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>

#include "ascent_planner/common/types.h"

namespace ascent_planner {

TurbulentWind::TurbulentWind(WindModelPtr base, const TurbulenceParameters& p) : base_(std::move(base)), p_(p) {
  if (!base_) throw std::invalid_argument("TurbulentWind: no base wind");
  if (!(std::isfinite(p.rms_mps) && p.rms_mps >= 0.0)) throw std::invalid_argument("turbulence RMS must be >= 0");
  if (!(p.min_wavelength_m > 0.0 && p.max_wavelength_m > p.min_wavelength_m && std::isfinite(p.max_wavelength_m)))
    throw std::invalid_argument("turbulence wavelengths must satisfy 0 < min < max");
  if (p.modes < 1 || p.modes > 10000) throw std::invalid_argument("turbulence modes must be in [1, 10000]");
  std::mt19937_64 rng(p.seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const double lk0 = std::log(2.0 * kPi / p.max_wavelength_m), lk1 = std::log(2.0 * kPi / p.min_wavelength_m);
  double weight_sum = 0.0;
  modes_.resize(p.modes);
  for (int i = 0; i < p.modes; ++i) {
    Mode& m = modes_[i];
    m.k = std::exp(lk0 + (lk1 - lk0) * (i + U(rng)) / p.modes);
    const double weight = std::pow(m.k, -2.0 / 3.0);
    weight_sum += weight;
    m.east_amplitude = m.north_amplitude = weight;  // normalised below
    m.east_phase = 2.0 * kPi * U(rng);
    m.north_phase = 2.0 * kPi * U(rng);
  }
  // Variance of sum a_i cos(.) with independent phases is sum a_i^2 / 2.
  for (Mode& m : modes_) {
    const double a = p.rms_mps * std::sqrt(2.0 * m.east_amplitude / weight_sum);
    m.east_amplitude = m.north_amplitude = a;
  }
}

WindSample TurbulentWind::at(double h) const {
  WindSample w = base_->at(h);
  for (const Mode& m : modes_) {
    const double ce = std::cos(m.k * h + m.east_phase), se = std::sin(m.k * h + m.east_phase);
    const double cn = std::cos(m.k * h + m.north_phase), sn = std::sin(m.k * h + m.north_phase);
    w.east_mps += m.east_amplitude * ce;
    w.deast_dh -= m.east_amplitude * m.k * se;
    w.d2east_dh2 -= m.east_amplitude * m.k * m.k * ce;
    w.north_mps += m.north_amplitude * cn;
    w.dnorth_dh -= m.north_amplitude * m.k * sn;
    w.d2north_dh2 -= m.north_amplitude * m.k * m.k * cn;
  }
  return w;
}

std::string TurbulentWind::name() const {
  std::ostringstream s;
  s << base_->name() << " + turbulence " << p_.rms_mps << " m/s (seed " << p_.seed << ")";
  return s.str();
}

WindModelPtr makeSimWind(const WindConfig& config, const SimWindSpec& spec) {
  if (!(std::isfinite(spec.scale) && spec.scale >= 0.0))
    throw std::invalid_argument("wind scale must be finite and >= 0");
  if (!(std::isfinite(spec.turbulence_rms_mps) && spec.turbulence_rms_mps >= 0.0))
    throw std::invalid_argument("turbulence RMS must be finite and >= 0");
  WindModelPtr w = makeWind(config, spec.source);  // the planner's reader: the same errors
  if (spec.scale != 1.0) w = std::make_shared<ScaledWind>(w, spec.scale);
  if (spec.turbulence_rms_mps > 0.0) {
    TurbulenceParameters p;
    p.rms_mps = spec.turbulence_rms_mps;
    p.seed = spec.seed;
    w = std::make_shared<TurbulentWind>(w, p);
  }
  return w;
}

}  // namespace ascent_planner
