#include "plan_json.h"

#include <chrono>
#include <cstdio>
#include <ostream>

namespace ascent_planner {
namespace cli {

nlohmann::json planJson(const PlanResult& r) {
  const VerificationReport& v = r.verification;
  nlohmann::json stages = nlohmann::json::array();
  for (const StageReport& s : r.stages)
    stages.push_back({{"name", s.name},
                      {"status", s.status},
                      {"detail", s.detail},
                      {"nodes", s.nodes},
                      {"steps", s.steps},
                      {"rows", s.rows},
                      {"iterations", s.iterations},
                      {"final_time_s", s.final_time_s},
                      {"max_violation", s.max_violation},
                      {"solve_time_s", s.solve_time_s}});
  return {{"scenario", r.scenario.name},
          {"success", r.success},
          {"status", toString(r.status)},
          {"solver", toString(r.backend)},
          {"solver_status", toString(r.solver_status)},
          {"message", r.message},
          {"wind", r.scenario.wind},
          {"xi", r.scenario.xi},
          {"eta", r.scenario.eta},
          {"gamma_limit", r.scenario.gamma_limit},
          {"power_limit", r.scenario.power_limit},
          {"final_time_s", r.final_time_s},
          {"final_time_h", r.final_time_s / 3600.0},
          {"energy", r.energy},
          {"cost", r.cost},
          {"max_violation", v.max_violation},
          {"worst_constraint", v.worst_constraint},
          {"terminal_position_error_m", v.terminal_position_error_m},
          {"terminal_altitude_error_m", v.terminal_altitude_error_m},
          {"terminal_gamma_error_deg", v.terminal_gamma_error_deg},
          {"terminal_heading_error_deg", v.terminal_heading_error_deg},
          {"max_north_m", v.max_north_m},
          {"min_north_m", v.min_north_m},
          {"max_east_m", v.max_east_m},
          {"min_east_m", v.min_east_m},
          {"max_altitude_m", v.max_altitude_m},
          {"max_climb_rate_mps", v.max_climb_rate_mps},
          {"max_descent_rate_mps", v.max_descent_rate_mps},
          {"max_speed_mps", v.max_speed_mps},
          {"max_abs_gamma_deg", v.max_abs_gamma_deg},
          {"max_power_w", v.max_power_w},
          {"kkt_residual", r.kkt_residual},
          {"first_order_optimal", r.first_order_optimal},
          {"nodes", r.nodes},
          {"steps", r.steps},
          {"iterations", r.iterations},
          {"evaluations", r.evaluations},
          {"solve_time_s", r.solve_time_s},
          {"stages", stages}};
}

std::function<bool(const IterationInfo&)> progressPrinter(std::ostream& out) {
  // The stages' own clocks restart; the throttle runs on one clock from the first report.
  const auto start = std::chrono::steady_clock::now();
  auto last = std::make_shared<double>(-1.0);
  return [&out, last, start](const IterationInfo& i) {
    const double now = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (now - *last >= 0.5) {
      *last = now;
      char buf[200];
      std::snprintf(buf, sizeof buf, "[%s] iter %4d  evals %5d  cost %.6f  violation %.3e  elapsed %.2f s\n",
                    i.stage.c_str(), i.iteration, i.evaluations, i.objective, i.max_violation, now);
      out << buf << std::flush;
    }
    return true;
  };
}

}  // namespace cli
}  // namespace ascent_planner
