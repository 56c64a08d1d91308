#include "ascent_planner/environment/scaled_wind.h"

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

}  // namespace ascent_planner
