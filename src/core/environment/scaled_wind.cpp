#include "ascent_planner/environment/scaled_wind.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace ascent_planner {

ScaledWind::ScaledWind(WindModelPtr base, double factor) : base_(std::move(base)), factor_(factor) {
  if (!base_) throw std::invalid_argument("ScaledWind: no base wind");
  if (!std::isfinite(factor_)) throw std::invalid_argument("ScaledWind: factor must be finite");
}

WindSample ScaledWind::at(double h) const {
  WindSample w = base_->at(h);
  w.east_mps *= factor_;
  w.north_mps *= factor_;
  w.deast_dh *= factor_;
  w.dnorth_dh *= factor_;
  w.d2east_dh2 *= factor_;
  w.d2north_dh2 *= factor_;
  return w;
}

std::string ScaledWind::name() const {
  std::ostringstream s;
  s << base_->name() << " x" << factor_;
  return s.str();
}

BlendedWind::BlendedWind(WindModelPtr from, WindModelPtr to, double lambda)
    : from_(std::move(from)), to_(std::move(to)), lambda_(lambda) {
  if (!from_ || !to_) throw std::invalid_argument("BlendedWind: no wind to blend");
  if (!std::isfinite(lambda_)) throw std::invalid_argument("BlendedWind: lambda must be finite");
}

WindSample BlendedWind::at(double h) const {
  const WindSample a = from_->at(h), b = to_->at(h);
  const auto mix = [this](double x, double y) { return (1.0 - lambda_) * x + lambda_ * y; };
  return {mix(a.east_mps, b.east_mps),   mix(a.north_mps, b.north_mps),   mix(a.deast_dh, b.deast_dh),
          mix(a.dnorth_dh, b.dnorth_dh), mix(a.d2east_dh2, b.d2east_dh2), mix(a.d2north_dh2, b.d2north_dh2)};
}

std::string BlendedWind::name() const {
  std::ostringstream s;
  s << from_->name() << " -> " << to_->name() << " at " << lambda_;
  return s.str();
}

double maxWindDifference(const WindModel& a, const WindModel& b, double h0, double h1, double step) {
  double d = 0.0;
  for (double h = h0; h <= h1 + 1e-9; h += step) {
    const WindSample x = a.at(h), y = b.at(h);
    d = std::max({d, std::abs(x.east_mps - y.east_mps), std::abs(x.north_mps - y.north_mps)});
  }
  return d;
}

}  // namespace ascent_planner
