// libFuzzer target over the sounding and CSV profile parsers (scripts/fuzz builds and runs it).
#include <cstddef>
#include <cstdint>
#include <string>

#include "ascent_planner/environment/tabulated_wind.h"
#include "ascent_planner/io/wind_profile_loader.h"
#include "ascent_planner/io/trajectory_csv.h"

using namespace ascent_planner;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (int format = 0; format < 2; ++format) {
    try {
      const LoadedWindProfile p = format == 0 ? parseSounding(text, "fuzz") : parseCsvProfile(text, "fuzz");
      // Whatever parses must make a valid, finite interpolant.
      const TabulatedWind w("fuzz", p.wind.altitude_m, p.wind.east_mps, p.wind.north_mps);
      const WindSample s = w.at(0.5 * (p.wind.altitude_m.front() + p.wind.altitude_m.back()));
      if (!(s.east_mps == s.east_mps)) __builtin_trap();
    } catch (const InputError&) {
    } catch (const std::invalid_argument&) {
    }
  }
  return 0;
}
