#include "ascent_planner/environment/flight_environment.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace ascent_planner {

void checkSiteElevation(double h, const std::string& field) {
  if (std::isfinite(h) && h >= kMinSiteElevationM && h <= kMaxSiteElevationM) return;
  std::ostringstream m;
  m << field << " must be finite and in [" << kMinSiteElevationM << ", " << kMaxSiteElevationM
    << "] m above sea level (got " << h << ")";
  throw std::invalid_argument(m.str());
}

}  // namespace ascent_planner
