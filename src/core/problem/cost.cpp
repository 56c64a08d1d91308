#include "ascent_planner/problem/cost.h"

namespace ascent_planner {

double controlEnergy(const ControlSchedule& s) {
  double e = 0.0;
  const std::vector<double>& t = s.times();
  const std::vector<Control>& u = s.controls();
  for (std::size_t k = 0; k + 1 < t.size(); ++k) e += intervalEnergy(u[k], u[k + 1], t[k + 1] - t[k]);
  return e;
}

}  // namespace ascent_planner
