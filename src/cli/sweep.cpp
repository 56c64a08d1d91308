// ascent_plan sweep: requests the paper never made, generated reproducibly, each planned and
// re-checked; the table of docs/BENCHMARKS.md.
#include "sweep.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <ostream>
#include <random>
#include <sstream>

#include "ascent_planner/planner/trajectory_verifier.h"

namespace ascent_planner {
namespace cli {

namespace {

struct Request {
  std::string category;
  Scenario scenario;
  std::optional<WarmStart> warm;
};

struct Outcome {
  Request request;
  PlanResult result;
  bool recheck_ok = false;  ///< the verifier again, and the controls 4x finer within 50 m
};

/// A success re-checked from scratch: the verifier on the returned steps, and a 4x finer
/// integration of the returned controls ending within 50 m (horizontal and vertical) of the target.
bool recheck(const AirshipDynamics& model, const PlanResult& r) {
  if (!verifyPlan(model, r.scenario, r.schedule, r.steps).ok()) return false;
  const VerificationReport fine = verifyPlan(model, r.scenario, r.schedule, 4 * r.steps);
  const State& xf = fine.trajectory.states.back();
  const BoundaryConditions& bc = r.scenario.boundary;
  return std::hypot(xf(kNorth) - bc.target_north_m, xf(kEast) - bc.target_east_m) <= 50.0 &&
         std::abs(xf(kAltitude) - bc.target_altitude_m) <= 50.0;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(std::floor(p * (v.size() - 1) + 0.5)))];
}

}  // namespace

int runSweep(const PlannerConfig& config, const ScenarioSet& scenarios, const PlanOptions& options,
             const SweepOptions& sw, std::ostream& out) {
  std::mt19937 rng(sw.seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const Scenario& base = scenarios.get(sw.scenario);  // case2 by default: the paper's constraints, the gamma limit on
  const double etas[] = {0.0, 0.0, 1.0, 10.0, 100.0};
  std::vector<Request> requests;
  // A station 15-23 km up within +-60 km, any arrival heading, any launch heading, a weight from
  // the list, with and without the jet stream.
  auto station = [&](const std::string& category, const std::string& wind, int k) {
    Request q{category, base, std::nullopt};
    Scenario& s = q.scenario;
    s.name = category + "_" + std::to_string(k);
    s.wind = wind;
    s.eta = etas[k % 5];
    BoundaryConditions& bc = s.boundary;
    bc.target_altitude_m = 15000.0 + 8000.0 * U(rng);
    bc.target_north_m = -60000.0 + 120000.0 * U(rng);
    bc.target_east_m = -60000.0 + 120000.0 * U(rng);
    bc.target_heading_rad = 2.0 * kPi * U(rng);
    bc.initial(kHeading) = 2.0 * kPi * U(rng);
    return q;
  };
  for (int k = 0; k < sw.count; ++k)
    requests.push_back(station(k % 2 ? "station_calm" : "station_jet", k % 2 ? "none" : "jet_stream", k));
  for (const std::string& file : sw.soundings) {
    for (const char* name : {"case2", "case3", "case4"}) {
      Request q{"sounding", scenarios.get(name), std::nullopt};
      q.scenario.name = std::string(name) + "_sounding";
      q.scenario.wind = "file:" + file;
      requests.push_back(q);
    }
    for (int k = 0; k < 4; ++k) requests.push_back(station("sounding", "file:" + file, 1000 + k));
  }

  std::vector<Outcome> outcomes;
  int replan_sources = 0;
  for (std::size_t q = 0; q < requests.size(); ++q) {
    Outcome o{requests[q], {}, false};
    Scenario& s = o.request.scenario;
    PlanOptions po = options;
    po.warm_start = o.request.warm;
    try {
      validateScenario(s, config);
      const AirshipDynamics model(config.model, makeEnvironment(config, s));
      o.result = planAscent(model, s, po);
      o.recheck_ok = o.result.success && recheck(model, o.result);
    } catch (const std::exception& e) {
      o.result.scenario = s;
      o.result.status = PlanStatus::kInvalidRequest;
      o.result.message = e.what();
    }
    // Mid-flight replans from the first verified jet-stream plans: the state a quarter, half and
    // three quarters into the plan, warm-started from the plan shifted to it.
    if (o.result.success && o.request.category == "station_jet" && replan_sources < 4) {
      ++replan_sources;
      const Trajectory& tr = o.result.trajectory;
      for (double f : {0.25, 0.5, 0.75}) {
        const std::size_t k = static_cast<std::size_t>(f * (tr.size() - 1));
        Request r{"replan", o.result.scenario, std::nullopt};
        r.scenario.name = s.name + "_replan_" + std::to_string(static_cast<int>(100 * f));
        r.scenario.boundary.initial = tr.states[k];
        r.warm = shiftedWarmStart(o.result, tr.states[k]);
        requests.push_back(r);
      }
    }
    if (sw.progress)
      std::cerr << "[sweep] " << q + 1 << "/" << requests.size() << " " << s.name << ": " << toString(o.result.status)
                << (o.result.success && !o.recheck_ok ? " (re-check FAILED)" : "") << " in " << o.result.solve_time_s
                << " s (" << stagesSummary(o.result.stages) << ")" << std::endl;
    outcomes.push_back(std::move(o));
  }

  // Summary per category and in all.
  struct Tally {
    int n = 0, ok = 0, false_success = 0;
    std::vector<double> times;
  };
  std::map<std::string, Tally> by;
  for (const Outcome& o : outcomes)
    for (const std::string& key : {o.request.category, std::string("all")}) {
      Tally& t = by[key];
      ++t.n;
      t.ok += o.recheck_ok;
      t.false_success += o.result.success && !o.recheck_ok;
      t.times.push_back(o.result.solve_time_s);
    }
  out << "| requests | count | planned and verified | success rate | false successes | median (s) | p90 (s) | max (s) "
         "|\n|---|---|---|---|---|---|---|---|\n";
  char buf[256];
  for (const auto& [key, t] : by) {
    std::snprintf(buf, sizeof buf, "| %s | %d | %d | %.0f %% | %d | %.3f | %.3f | %.3f |\n", key.c_str(), t.n, t.ok,
                  100.0 * t.ok / std::max(t.n, 1), t.false_success, percentile(t.times, 0.5), percentile(t.times, 0.9),
                  percentile(t.times, 1.0));
    out << buf;
  }
  out << "\nsolver " << toString(options.backend) << ", " << options.nodes << " nodes, >= " << options.min_total_steps
      << " RK4 steps, refine " << options.refine_steps_factor << ", seed " << sw.seed << ", stations from "
      << sw.scenario << "\n";
  bool any = false;
  for (std::size_t q = 0; q < outcomes.size(); ++q) {
    const Outcome& o = outcomes[q];
    if (o.recheck_ok) continue;
    if (!any) out << "\nFailures:\n";
    any = true;
    const BoundaryConditions& bc = o.request.scenario.boundary;
    std::snprintf(buf, sizeof buf,
                  "- %s (wind %s, eta %g, station %.1f km up, %.1f km N, %.1f km E, arriving %.0f deg, launched %.0f "
                  "deg): %s%s",
                  o.request.scenario.name.c_str(), o.request.scenario.wind.c_str(), o.request.scenario.eta,
                  bc.target_altitude_m / 1000.0, bc.target_north_m / 1000.0, bc.target_east_m / 1000.0,
                  rad2deg(bc.target_heading_rad), rad2deg(bc.initial(kHeading)), toString(o.result.status),
                  o.result.success ? " but the re-check failed" : "");
    out << buf << ": " << o.result.message << "\n";
  }
  if (!sw.csv.empty()) {
    std::ofstream f(sw.csv);
    if (!f) throw InputError(sw.csv + ": cannot open for writing");
    f << "name,category,wind,eta,target_altitude_m,target_north_m,target_east_m,target_heading_deg,"
         "initial_heading_deg,success,verified,status,final_time_h,solve_time_s,iterations\n";
    // The request's columns to the last digit that tells doubles apart: a row is the request
    // (a planner's outcome can hang on the last digits of a station); the results to 6 digits.
    const int request_digits = std::numeric_limits<double>::max_digits10, result_digits = 6;
    for (const Outcome& o : outcomes) {
      const Scenario& s = o.request.scenario;
      const BoundaryConditions& bc = s.boundary;
      f << std::setprecision(request_digits) << s.name << ',' << o.request.category << ',' << s.wind << ',' << s.eta
        << ',' << bc.target_altitude_m << ',' << bc.target_north_m << ',' << bc.target_east_m << ','
        << rad2deg(bc.target_heading_rad) << ',' << rad2deg(bc.initial(kHeading)) << ','
        << std::setprecision(result_digits) << o.result.success << ',' << o.recheck_ok << ','
        << toString(o.result.status) << ',' << o.result.final_time_s / 3600.0 << ',' << o.result.solve_time_s << ','
        << o.result.iterations << '\n';
    }
  }
  // Exit status 1 when a plan that claimed success failed its re-check: a planner bug.
  return by["all"].false_success > 0 ? 1 : 0;
}

}  // namespace cli
}  // namespace ascent_planner
