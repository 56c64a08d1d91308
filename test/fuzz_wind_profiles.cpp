// libFuzzer target over the sounding and CSV profile parsers (scripts/fuzz builds and runs it).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "ascent_planner/environment/sounding_atmosphere.h"
#include "ascent_planner/environment/tabulated_wind.h"
#include "ascent_planner/io/wind_profile_loader.h"

using namespace ascent_planner;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (int format = 0; format < 2; ++format) {
    try {
      const LoadedWindProfile p = format == 0 ? parseSounding(text, "fuzz") : parseCsvProfile(text, "fuzz");
      // Whatever parses is plausible and makes valid, finite interpolants, raw and smoothed.
      for (std::size_t i = 0; i < p.wind.altitude_m.size(); ++i)
        if (!(std::abs(p.wind.east_mps[i]) <= kMaxPlausibleWindMps) ||
            !(std::abs(p.wind.north_mps[i]) <= kMaxPlausibleWindMps))
          __builtin_trap();
      const TabulatedWind w("fuzz", p.wind.altitude_m, p.wind.east_mps, p.wind.north_mps, 1000.0);
      const double mid = 0.5 * (p.wind.altitude_m.front() + p.wind.altitude_m.back());
      const WindSample s = w.at(mid), r = w.rawAt(mid);
      if (!std::isfinite(s.east_mps) || !std::isfinite(s.dnorth_dh) || !std::isfinite(r.east_mps)) __builtin_trap();
      if (p.air.size() >= 2) {
        const SoundingAtmosphere a("fuzz", p.air);
        const AtmosphereSample x = a.at(0.5 * (p.air.altitude_m.front() + p.air.altitude_m.back()));
        if (!(x.density_kgpm3 > 0.0) || !std::isfinite(x.ddensity_dh)) __builtin_trap();
      }
    } catch (const InputError&) {
    } catch (const std::invalid_argument&) {
    }
  }
  return 0;
}
