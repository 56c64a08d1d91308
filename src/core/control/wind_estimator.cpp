#include "ascent_planner/control/wind_estimator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ascent_planner {

WindEstimator::WindEstimator(WindModelPtr prior, double bin_m, double fade_m, double prior_weight)
    : prior_(std::move(prior)), bin_m_(bin_m), fade_m_(fade_m), prior_weight_(prior_weight) {
  if (!prior_) throw std::invalid_argument("WindEstimator: no prior wind");
  if (!(bin_m_ > 0.0 && std::isfinite(bin_m_))) throw std::invalid_argument("WindEstimator: bin must be positive");
  if (!(fade_m_ > 0.0 && std::isfinite(fade_m_))) throw std::invalid_argument("WindEstimator: fade must be positive");
  if (!(prior_weight_ >= 0.0 && std::isfinite(prior_weight_)))
    throw std::invalid_argument("WindEstimator: prior weight must be >= 0");
}

double WindEstimator::strength() const {
  if (bins_.empty()) return 1.0;
  double pp = 0.0, mp = 0.0, mm = 0.0;  // sums over the bins of p.p, m.p, m.m, (m/s)^2
  for (const auto& [k, b] : bins_) {
    const WindSample p = prior_->at((k + 0.5) * bin_m_);
    pp += p.east_mps * p.east_mps + p.north_mps * p.north_mps;
    mp += b.east * p.east_mps + b.north * p.north_mps;
    mm += b.east * b.east + b.north * b.north;
  }
  const auto ratio = [&](double w) { return pp + w > 0.0 ? std::clamp((mp + w) / (pp + w), 0.0, kMaxStrength) : 1.0; };
  // The bins' error is what the scaled prior leaves unexplained, per component, when that is
  // more than the kBinErrorMps the prior weight assumes: a prior whose shape the measurements do
  // not follow (a sounding's low-level wind against a forecast's jet) says little about its
  // strength, and its ratio is shrunk harder.
  const double s = ratio(prior_weight_);
  const double residual = std::max(0.0, mm - 2.0 * s * mp + s * s * pp) / (2.0 * static_cast<double>(bins_.size()));
  return ratio(prior_weight_ * std::max(1.0, residual / (kBinErrorMps * kBinErrorMps)));
}

void WindEstimator::setPrior(WindModelPtr prior) {
  if (!prior) throw std::invalid_argument("WindEstimator: no prior wind");
  prior_ = std::move(prior);
}

void WindEstimator::add(double h, double east, double north) {
  if (!std::isfinite(h) || !std::isfinite(east) || !std::isfinite(north)) return;
  Bin& b = bins_[static_cast<long>(std::floor(h / bin_m_))];
  ++b.count;
  b.east += (east - b.east) / b.count;  // running mean
  b.north += (north - b.north) / b.count;
}

WindProfileData WindEstimator::profile(double h0, double h1, const std::string& name) const {
  WindProfileData p;
  p.name = name;
  const long k0 = static_cast<long>(std::floor(h0 / bin_m_)), k1 = static_cast<long>(std::ceil(h1 / bin_m_));
  const double s = strength();
  for (long k = k0; k <= k1; ++k) {
    const double h = (k + 0.5) * bin_m_;
    const WindSample w = prior_->at(h);
    double east = s * w.east_mps, north = s * w.north_mps;
    const auto it = bins_.find(k);
    if (it != bins_.end()) {
      east = it->second.east;
      north = it->second.north;
    } else if (!bins_.empty()) {  // the nearest measured bin's offset, fading with distance
      auto above = bins_.lower_bound(k);
      auto nearest = above;
      if (above == bins_.end() || (above != bins_.begin() && k - std::prev(above)->first < above->first - k))
        nearest = std::prev(above);
      const double hn = (nearest->first + 0.5) * bin_m_;
      const double weight = std::max(0.0, 1.0 - std::abs(h - hn) / fade_m_);
      const WindSample wn = prior_->at(hn);
      east += weight * (nearest->second.east - s * wn.east_mps);
      north += weight * (nearest->second.north - s * wn.north_mps);
    }
    p.altitude_m.push_back(h);
    p.east_mps.push_back(east);
    p.north_mps.push_back(north);
  }
  return p;
}

}  // namespace ascent_planner
