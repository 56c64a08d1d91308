#include "ascent_planner/transcription/timed_multipliers.h"

#include <algorithm>
#include <numeric>

namespace ascent_planner {

void TimedMultipliers::add(Kinds& kinds, int kind, double time_s, double density) {
  Series& s = kinds[kind];
  s.time_s.push_back(time_s);
  s.density.push_back(density);
}

void TimedMultipliers::sortByTime() {
  for (Kinds* kinds : {&rows, &lower, &upper})
    for (auto& [kind, s] : *kinds) {
      std::vector<std::size_t> order(s.time_s.size());
      std::iota(order.begin(), order.end(), std::size_t{0});
      std::stable_sort(order.begin(), order.end(),
                       [&](std::size_t a, std::size_t b) { return s.time_s[a] < s.time_s[b]; });
      Series sorted;
      for (std::size_t k : order) {
        sorted.time_s.push_back(s.time_s[k]);
        sorted.density.push_back(s.density[k]);
      }
      s = std::move(sorted);
    }
}

double TimedMultipliers::at(const Kinds& kinds, int kind, double t) {
  const auto it = kinds.find(kind);
  if (it == kinds.end() || it->second.time_s.empty()) return 0.0;
  const std::vector<double>& ts = it->second.time_s;
  const std::vector<double>& v = it->second.density;
  if (t <= ts.front()) return v.front();
  if (t >= ts.back()) return v.back();
  const std::size_t k = std::upper_bound(ts.begin(), ts.end(), t) - ts.begin();  // ts[k-1] <= t < ts[k]
  const double w = (t - ts[k - 1]) / (ts[k] - ts[k - 1]);
  return (1.0 - w) * v[k - 1] + w * v[k];
}

TimedMultipliers TimedMultipliers::shifted(double dt) const {
  TimedMultipliers out = *this;
  for (Kinds* kinds : {&out.rows, &out.lower, &out.upper})
    for (auto& [kind, series] : *kinds)
      for (double& t : series.time_s) t -= dt;
  return out;
}

}  // namespace ascent_planner
