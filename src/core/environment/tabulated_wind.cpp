#include "ascent_planner/environment/tabulated_wind.h"


namespace ascent_planner {

TabulatedWind::TabulatedWind(std::string name, std::vector<double> altitude_m, std::vector<double> east_mps,
                             std::vector<double> north_mps)
    : name_(std::move(name)),
      east_(altitude_m, std::move(east_mps)),
      north_(std::move(altitude_m), std::move(north_mps)) {}

WindSample TabulatedWind::at(double h) const {
  const CurveSample e = east_.evaluate(h), n = north_.evaluate(h);
  WindSample s;
  s.east_mps = e.value;
  s.deast_dh = e.d1;
  s.d2east_dh2 = e.d2;
  s.north_mps = n.value;
  s.dnorth_dh = n.d1;
  s.d2north_dh2 = n.d2;
  return s;
}

}  // namespace ascent_planner
