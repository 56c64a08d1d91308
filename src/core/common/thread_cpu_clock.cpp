#include "ascent_planner/common/thread_cpu_clock.h"

#include <ctime>

namespace ascent_planner {

double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace ascent_planner
