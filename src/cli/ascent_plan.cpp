// ascent_plan: the command line over the ascent_planner core library. It needs no ROS master.
#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "ascent_planner/dynamics/control_schedule.h"
#include "ascent_planner/dynamics/simulation.h"
#include "ascent_planner/environment/tabulated_wind.h"
#include "ascent_planner/io/planner_defaults.h"
#include "ascent_planner/io/scenario_loader.h"
#include "ascent_planner/io/trajectory_csv.h"
#include "ascent_planner/io/wind_profile_loader.h"
#include "ascent_planner/planner/ascent_planner.h"
#include "ascent_planner/vehicle/trim_solver.h"
#include "model_report.h"
#include "plan_json.h"
#include "sweep.h"

using namespace ascent_planner;
using nlohmann::json;

namespace {

struct CommonOptions {
  std::string config;
  std::string wind;
};

/// --config, which every subcommand takes.
void addConfig(CLI::App* sub, CommonOptions& o) {
  sub->add_option("--config", o.config, "model configuration YAML (default: the package's config/via200.yaml)")
      ->check(CLI::ExistingFile);
}

/// --config, --wind and --wind-profile: for the subcommands that fly or print one wind (bench and
/// sweep plan the scenarios' own winds and take --config only).
void addCommon(CLI::App* sub, CommonOptions& o) {
  addConfig(sub, o);
  sub->add_option("--wind", o.wind,
                  "wind model: none, jet_stream, profile:<name> or file:<path> (default: the config's wind.default)");
  sub->add_option_function<std::string>(
         "--wind-profile", [&o](const std::string& f) { o.wind = "file:" + f; },
         "wind from a Wyoming TEXT:LIST sounding or a CSV altitude_m,wind_east_mps,wind_north_mps")
      ->check(CLI::ExistingFile);
}

std::string configPath(const CommonOptions& o) {
  return o.config.empty() ? cli::defaultConfigDir() + "/via200.yaml" : o.config;
}

/// --site-elevation-m: empty unless given (then the sounding's station or config site.elevation_m).
void addSite(CLI::App* sub, std::optional<double>& site) {
  sub->add_option_function<double>(
      "--site-elevation-m", [&site](double v) { site = v; },
      "launch site, m above sea level; altitudes are above it (default: the sounding's station elevation, else "
      "the config's site.elevation_m)");
}

/// The environment of a subcommand: its wind (or the config's default) and site.
FlightEnvironment environmentOf(const PlannerConfig& c, const CommonOptions& o, std::optional<double> site) {
  return makeEnvironment(c, o.wind.empty() ? c.wind.default_model : o.wind, site);
}

int runTrim(const CommonOptions& o, double h, double gamma_deg, double speed, std::optional<double> site) {
  const PlannerConfig c = loadConfig(configPath(o));
  const FlightEnvironment env = environmentOf(c, o, site);
  // Trimmed flight depends on the air only through its density: trim at the ISA altitude with the
  // local density (h + site in the ISA), as the planner's thrust table is read.
  const double h_asl = h + env.site_elevation_m;
  const DensityAltitude d = env.atmosphere->densityAltitude(h_asl);
  const TrimSolver trim(c.model.airship, c.model.aerodynamics, c.model.atmosphere);
  const TrimPoint p = speed > 0.0 ? trim.solveAtSpeed(d.altitude_m, deg2rad(gamma_deg), speed)
                                  : trim.solve(d.altitude_m, deg2rad(gamma_deg));
  if (!p.converged) {
    std::cerr << "error: trim did not converge at altitude " << h << " m, gamma " << gamma_deg << " deg\n";
    return 3;
  }
  json j = {{"altitude_m", h},
            {"site_elevation_m", env.site_elevation_m},
            {"altitude_asl_m", h_asl},
            {"atmosphere_model", env.atmosphere->name()},
            {"density_kgpm3", env.atmosphere->at(h_asl).density_kgpm3},
            {"gamma_deg", gamma_deg},
            {"speed_mps", p.speed_mps},
            {"alpha_deg", rad2deg(p.alpha_rad)},
            {"thrust_n", p.thrust_n},
            {"thrust_power_w", p.thrust_n * p.speed_mps},
            {"available_thrust_power_w", c.model.airship.propulsivePower()},
            {"climb_rate_mps", p.speed_mps * std::sin(deg2rad(gamma_deg))},
            {"dthrust_dh_n_per_m", p.dthrust_dh * d.daltitude_dh},
            {"dthrust_dgamma_n_per_rad", p.dthrust_dgamma},
            {"iterations", p.iterations}};
  std::cout << j.dump(2) << std::endl;
  return 0;
}

int runEnvironment(const CommonOptions& o, std::optional<double> h_opt, double step_m, std::optional<double> site) {
  if (!h_opt && !(step_m > 0.0)) throw std::invalid_argument("environment needs --altitude-m or --step-m");
  const PlannerConfig c = loadConfig(configPath(o));
  const AirshipDynamics model(c.model, environmentOf(c, o, site));
  const StandardAtmosphere isa(c.model.atmosphere);
  const double site_m = model.siteElevation();
  if (!h_opt) {  // a CSV table over altitude above the site, up to the thrust table's top
    std::printf(
        "altitude_m,altitude_asl_m,density_kgpm3,temperature_k,pressure_pa,isa_density_kgpm3,isa_temperature_k,"
        "isa_pressure_pa\n");
    for (double h = 0.0; h <= c.model.thrust_table.altitude_max_m + 1e-9; h += step_m) {
      const AtmosphereSample a = model.atmosphere().at(h), i = isa.at(h + site_m);
      std::printf("%.1f,%.1f,%.8f,%.4f,%.3f,%.8f,%.4f,%.3f\n", h, h + site_m, a.density_kgpm3, a.temperature_k,
                  a.pressure_pa, i.density_kgpm3, i.temperature_k, i.pressure_pa);
    }
    return 0;
  }
  const double h = *h_opt;
  const AtmosphereSample a = model.atmosphere().at(h), i = isa.at(h + site_m);
  const WindSample w = model.wind().at(h);
  json j = {
      {"altitude_m", h},
      {"site_elevation_m", site_m},
      {"altitude_asl_m", h + site_m},
      {"wind_model", model.wind().name()},
      {"atmosphere_model", model.atmosphere().name()},
      {"density_kgpm3", a.density_kgpm3},
      {"temperature_k", a.temperature_k},
      {"pressure_pa", a.pressure_pa},
      {"ddensity_dh", a.ddensity_dh},
      {"isa", {{"density_kgpm3", i.density_kgpm3}, {"temperature_k", i.temperature_k}, {"pressure_pa", i.pressure_pa}}},
      {"density_vs_isa_percent", 100.0 * (a.density_kgpm3 / i.density_kgpm3 - 1.0)},
      {"wind_east_mps", w.east_mps},
      {"wind_north_mps", w.north_mps},
      {"dwind_east_dh", w.deast_dh},
      {"dwind_north_dh", w.dnorth_dh},
      {"total_mass_kg", model.mass().at(a.density_kgpm3).total_mass_kg},
      {"net_weight_n", model.mass().netWeight()},
      {"max_thrust_level_n", model.thrust().maxThrust(h, 0.0).thrust_n}};
  std::cout << j.dump(2) << std::endl;
  return 0;
}

int runSimulate(const CommonOptions& o, const std::string& controls, const std::string& csv, double dt) {
  const cli::Loaded l = cli::loadModel(configPath(o), o.wind);
  const ControlSchedule schedule = readControlScheduleCsv(controls);
  const double duration = schedule.endTime() - schedule.startTime();
  const int steps = std::max(1, static_cast<int>(std::ceil(duration / dt)));
  const Trajectory traj = simulate(l.model, l.config.boundary.initial, schedule, steps);
  writeTrajectoryCsv(csv, l.model, traj);
  const State& x = traj.states.back();
  json j = {{"csv", csv},
            {"steps", steps},
            {"duration_s", duration},
            {"wind_model", l.model.wind().name()},
            {"final",
             {{"speed_mps", x(kSpeed)},
              {"gamma_deg", rad2deg(x(kGamma))},
              {"heading_deg", rad2deg(x(kHeading))},
              {"north_m", x(kNorth)},
              {"east_m", x(kEast)},
              {"altitude_m", x(kAltitude)}}}};
  std::cout << j.dump(2) << std::endl;
  return 0;
}

/// The defaults of --nodes, --steps, --refine and --max-time-s: config/planner.yaml, shared with the
/// node and the launch file. A broken file ends the program with its message.
const PlanOptions& plannerDefaults() {
  static const PlanOptions d = [] {
    try {
      return loadPlannerDefaults(cli::defaultConfigDir() + "/planner.yaml");
    } catch (const InputError& e) {
      std::cerr << "error: " << e.what() << std::endl;
      std::exit(2);
    }
  }();
  return d;
}

struct SolveOptions {
  std::string scenarios;
  std::string scenario;
  std::string csv;
  std::string solver = toString(plannerDefaults().backend);
  std::string hessian = plannerDefaults().exact_hessian ? "exact" : "limited-memory";
  int nodes = plannerDefaults().nodes;
  int steps = plannerDefaults().min_total_steps;
  int refine = plannerDefaults().refine_steps_factor;
  double max_time_s = plannerDefaults().max_time_s;
  bool quiet = false;
  bool hold_wind = false;
  bool hessian_given = false;  ///< --hessian on the command line (it applies to Ipopt only)
};

/// The options every planning command takes. `solvers` lists what --solver accepts.
void addSolveOptions(CLI::App* sub, SolveOptions& s, const std::vector<std::string>& solvers) {
  sub->add_option("--scenarios", s.scenarios, "scenario YAML (default: the package's config/scenarios.yaml)")
      ->check(CLI::ExistingFile);
  sub->add_option("--solver", s.solver, "NLP backend (default: config/planner.yaml)")
      ->capture_default_str()
      ->check(CLI::IsMember(solvers));
  sub->add_option("--hessian", s.hessian,
                  "ipopt: the Newton Hessian of the Lagrangian or a limited-memory BFGS approximation (default: "
                  "config/planner.yaml)")
      ->capture_default_str()
      ->check(CLI::IsMember({"exact", "limited-memory"}));
  sub->add_option("--nodes", s.nodes, "control nodes of the final grid (default: config/planner.yaml)")
      ->capture_default_str();
  sub->add_option("--steps", s.steps, "RK4 steps of the optimization, at least (default: config/planner.yaml)")
      ->capture_default_str();
  sub->add_option("--refine", s.refine,
                  "the solved plan is polished and returned on this many times more steps (default: "
                  "config/planner.yaml; 1: off)")
      ->capture_default_str();
  sub->add_option("--max-time-s", s.max_time_s, "wall-clock limit of one plan, s (default: config/planner.yaml)")
      ->capture_default_str();
  sub->add_flag("--quiet", s.quiet, "no progress on stderr");
}

std::string scenariosPath(const SolveOptions& s) {
  return s.scenarios.empty() ? cli::defaultConfigDir() + "/scenarios.yaml" : s.scenarios;
}

/// PlanOptions from the command line (the backend given separately: bench runs several).
PlanOptions planOptions(const SolveOptions& s, SolverBackend backend) {
  PlanOptions po = plannerDefaults();
  po.backend = backend;
  if (s.hessian_given && s.solver == "slsqp")
    throw std::invalid_argument("--hessian applies to --solver ipopt only (SLSQP builds its own quasi-Newton model)");
  po.exact_hessian = s.hessian == "exact";
  po.nodes = s.nodes;
  po.min_total_steps = s.steps;
  po.refine_steps_factor = s.refine;
  po.max_time_s = s.max_time_s;
  validate(po);  // a bad flag is an error naming it, before any work
  if (!s.quiet) po.on_iteration = cli::progressPrinter(std::cerr);
  return po;
}

int runSolve(const CommonOptions& o, const SolveOptions& s) {
  const PlannerConfig config = loadConfig(configPath(o));
  const ScenarioSet set = loadScenarios(scenariosPath(s), config);
  Scenario scenario = set.get(s.scenario.empty() ? set.default_name : s.scenario);
  if (!o.wind.empty()) scenario.wind = o.wind;
  scenario.hold_wind_above_profile = s.hold_wind;
  validateScenario(scenario, config);
  const AirshipDynamics model(config.model, makeEnvironment(config, scenario));
  const PlanResult r = planAscent(model, scenario, planOptions(s, parseSolverBackend(s.solver)));
  if (!s.csv.empty() && !r.trajectory.empty()) writeTrajectoryCsv(s.csv, model, r.trajectory);
  std::cout << cli::planJson(r).dump(2) << std::endl;
  return r.success ? 0 : 1;
}

int runWind(const CommonOptions& o, double step_m, std::optional<double> site) {
  const PlannerConfig c = loadConfig(configPath(o));
  const std::string name = o.wind.empty() ? c.wind.default_model : o.wind;
  const FlightEnvironment env = makeEnvironment(c, name, site);
  const double site_m = env.site_elevation_m;
  const auto* table = dynamic_cast<const TabulatedWind*>(env.wind.get());
  double top = 26000.0;
  if (table) top = table->maxAltitude() - site_m;
  if (name.rfind("file:", 0) == 0) {
    const LoadedWindProfile p = loadWindProfile(name.substr(5));
    std::cerr << p.source << ": " << p.wind.altitude_m.size() << " wind levels, " << p.air.size()
              << " levels with pressure and temperature, " << p.skipped_rows << " rows skipped (missing fields), "
              << p.duplicate_rows << " duplicate heights dropped\n";
  }
  std::cerr << "site " << site_m << " m above sea level; altitudes above it; ";
  if (table && table->smoothed())
    std::cerr << "wind_*: smoothed over " << table->smoothingScale()
              << " m (wind.smoothing_scale_m), raw_*: the levels\n";
  else if (table)
    std::cerr << "levels at least " << table->smoothingScale() << " m apart: planned as given (raw_* = wind_*)\n";
  else
    std::cerr << "not tabulated (raw_* = wind_*)\n";
  std::printf(
      "altitude_m,wind_east_mps,wind_north_mps,dwind_east_dh,dwind_north_dh,raw_wind_east_mps,raw_wind_north_mps,"
      "raw_dwind_east_dh,raw_dwind_north_dh\n");
  for (double h = 0.0; h <= top + 1e-9; h += step_m) {
    const WindSample s = env.wind->at(h + site_m), r = table ? table->rawAt(h + site_m) : s;
    std::printf("%.1f,%.6f,%.6f,%.8f,%.8f,%.6f,%.6f,%.8f,%.8f\n", h, s.east_mps, s.north_mps, s.deast_dh, s.dnorth_dh,
                r.east_mps, r.north_mps, r.deast_dh, r.dnorth_dh);
  }
  return 0;
}

/// bench --replans: mid-flight replans of each verified plan from its state a quarter, half and
/// three quarters along it, on the plan and displaced (500 m north, 50 m lower: a tracking error
/// under the controller's replan thresholds), each warm-started from the plan (shiftedWarmStart).
void printReplans(const PlannerConfig& config, const PlanOptions& options,
                  const std::vector<std::pair<std::string, PlanResult>>& plans, bool quiet) {
  const SolverBackend backend = options.backend;
  std::printf(
      "\n| case | solver | from | verified | nodes | iterations | t_f (h) | remaining of the plan (h) | wall (s) |\n"
      "|---|---|---|---|---|---|---|---|---|\n");
  std::vector<double> times;
  int verified = 0;
  for (const auto& [name, plan] : plans) {
    const AirshipDynamics model(config.model, makeEnvironment(config, plan.scenario));
    for (double f : {0.25, 0.5, 0.75})
      for (bool displaced : {false, true}) {
        const std::size_t k = static_cast<std::size_t>(f * (plan.trajectory.size() - 1));
        State from = plan.trajectory.states[k];
        if (displaced) from(kNorth) += 500.0, from(kAltitude) -= 50.0;
        Scenario sc = plan.scenario;
        sc.boundary.initial = from;
        PlanOptions po = options;
        po.warm_start = shiftedWarmStart(plan, from);
        const PlanResult r = planAscent(model, sc, po);
        times.push_back(r.solve_time_s);
        verified += r.success;
        char where[64];
        std::snprintf(where, sizeof where, "%d %%%s", static_cast<int>(100 * f),
                      displaced ? ", 500 m N, 50 m down" : "");
        std::printf("| %s | %s | %s | %s | %d | %d | %.3f | %.3f | %.3f |\n", name.c_str(), toString(backend), where,
                    r.success ? "yes" : toString(r.status), r.nodes, r.iterations, r.final_time_s / 3600.0,
                    (plan.final_time_s - plan.trajectory.time_s[k]) / 3600.0, r.solve_time_s);
        if (!quiet)
          std::cerr << "[bench] " << name << " replan from " << where << ": " << r.solve_time_s << " s, "
                    << toString(r.status) << " (" << stagesSummary(r.stages) << ")\n";
      }
  }
  std::sort(times.begin(), times.end());
  if (!times.empty())
    std::printf("\n%s replans: %d of %zu verified; wall median %.3f s, max %.3f s\n", toString(backend), verified,
                times.size(), times[times.size() / 2], times.back());
}

int runBench(const CommonOptions& o, const SolveOptions& s, int repeat, bool replans) {
  const PlannerConfig config = loadConfig(configPath(o));
  const ScenarioSet set = loadScenarios(scenariosPath(s), config);
  std::vector<SolverBackend> backends;
  if (s.solver == "all")
    backends = {SolverBackend::kIpopt, SolverBackend::kSlsqp};
  else
    backends = {parseSolverBackend(s.solver)};
  struct Row {
    std::string name;
    SolverBackend backend;
    PlanResult r;
    std::vector<double> times;
  };
  std::vector<Row> rows;
  std::map<SolverBackend, double> case2_energy;
  for (const char* name : {"case1", "case2", "case3", "case4"}) {
    const Scenario& sc = set.get(name);
    const AirshipDynamics model(config.model, makeEnvironment(config, sc));
    for (SolverBackend b : backends) {
      SolveOptions quiet = s;
      quiet.quiet = true;
      const PlanOptions po = planOptions(quiet, b);
      Row row{name, b, {}, {}};
      for (int k = 0; k < repeat; ++k) {  // cold start every time
        row.r = planAscent(model, sc, po);
        row.times.push_back(row.r.solve_time_s);
        if (!s.quiet)
          std::cerr << "[bench] " << name << " " << toString(b) << " run " << k + 1 << ": " << row.r.solve_time_s
                    << " s, " << toString(row.r.status) << " (" << stagesSummary(row.r.stages) << ")\n";
      }
      if (std::string(name) == "case2" && row.r.success) case2_energy[b] = row.r.energy;
      rows.push_back(std::move(row));
    }
  }
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  std::printf(
      "| case | solver | verified | t_f (h) | energy / case 2 | first-order residual | iterations | wall median (s) | "
      "wall min (s) | wall max (s) |\n|---|---|---|---|---|---|---|---|---|---|\n");
  for (Row& row : rows) {
    std::sort(row.times.begin(), row.times.end());
    const double med = row.times[row.times.size() / 2],
                 e2 = case2_energy.count(row.backend) ? case2_energy[row.backend] : 0.0;
    char energy[32] = "-";
    if (e2 > 0.0 && row.r.success) std::snprintf(energy, sizeof energy, "%.3f", row.r.energy / e2);
    std::printf("| %s | %s | %s | %.3f | %s | %.1e | %d | %.3f | %.3f | %.3f |\n", row.name.c_str(),
                toString(row.backend), row.r.success ? "yes" : toString(row.r.status), row.r.final_time_s / 3600.0,
                energy, row.r.kkt_residual, row.r.iterations, med, row.times.front(), row.times.back());
  }
  std::printf(
      "\npeak memory (max RSS of the whole run): %.1f MB; %d nodes, >= %d RK4 steps, refine %d, %s Hessian (ipopt), %d "
      "run(s) per case\n",
      ru.ru_maxrss / 1024.0, s.nodes, s.steps, s.refine, s.hessian.c_str(), repeat);
  if (replans)
    for (SolverBackend b : backends) {
      std::vector<std::pair<std::string, PlanResult>> plans;
      for (const Row& row : rows)
        if (row.backend == b && row.r.success) plans.emplace_back(row.name, row.r);
      SolveOptions quiet = s;
      quiet.quiet = true;
      printReplans(config, planOptions(quiet, b), plans, s.quiet);
    }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ascent_plan: optimal ascent of the VIA-200 stratospheric airship (no ROS master needed)"};
  app.require_subcommand(1);

  CommonOptions trim_o, env_o, sim_o, rep_o, solve_o;
  SolveOptions solve_s;
  double trim_h = 0.0, trim_g = 0.0, trim_v = 0.0, env_step = 0.0, sim_dt = 10.0;
  std::optional<double> trim_site, env_site, env_h, wind_site;
  std::string sim_controls, sim_csv;

  CLI::App* trim = app.add_subcommand("trim", "maximum-speed trimmed flight at (h, gamma), Sec. III.B; prints JSON");
  addCommon(trim, trim_o);
  trim->add_option("--altitude-m", trim_h, "altitude, m")->required()->check(CLI::Range(-500.0, 30000.0));
  trim->add_option("--gamma-deg", trim_g, "flight path angle, deg")->required()->check(CLI::Range(-30.0, 30.0));
  trim->add_option("--speed-mps", trim_v, "trim at this speed instead of full power; reports the thrust power it needs")
      ->check(CLI::Range(0.5, 60.0));
  addSite(trim, trim_site);

  CLI::App* env =
      app.add_subcommand("environment",
                         "atmosphere (the sounding's with --wind-profile, and the ISA), wind and total mass at an "
                         "altitude; prints JSON (or, with --step-m, the atmosphere over altitude as CSV)");
  addCommon(env, env_o);
  CLI::Option* env_alt = env->add_option_function<double>(
                                "--altitude-m", [&env_h](double v) { env_h = v; }, "altitude above the launch site, m")
                             ->check(CLI::Range(-500.0, 32000.0));
  CLI::Option* env_grid =
      env->add_option("--step-m", env_step, "print altitude_m,altitude_asl_m,density_kgpm3,... every STEP m as CSV")
          ->check(CLI::Range(1.0, 10000.0));
  env_alt->excludes(env_grid);
  addSite(env, env_site);

  CLI::App* sim = app.add_subcommand("simulate", "integrate Eqs. 4 and 9 from Eq. 24 under a control schedule");
  addCommon(sim, sim_o);
  sim->add_option("--controls", sim_controls,
                  "CSV with columns time_s,throttle,alpha_rad,bank_rad (linear between rows)")
      ->required()
      ->check(CLI::ExistingFile);
  sim->add_option("--csv", sim_csv, "trajectory CSV to write")->required();
  sim->add_option("--dt-s", sim_dt, "RK4 step, s (default 10)")->check(CLI::PositiveNumber);

  CLI::App* rep = app.add_subcommand("report", "the model report: trim speeds over altitude and a short climb");
  addCommon(rep, rep_o);

  CLI::App* solve =
      app.add_subcommand("solve", "solve one scenario (Eqs. 23-27); prints JSON, exit 0 only if verified");
  addCommon(solve, solve_o);
  addSolveOptions(solve, solve_s, {"ipopt", "slsqp"});
  solve->add_option("--scenario", solve_s.scenario, "scenario name (default: the file's default)");
  solve->add_option("--csv", solve_s.csv, "write the trajectory CSV here");
  solve->add_flag("--hold-wind", solve_s.hold_wind,
                  "allow a wind profile that stops below the target (hold its last value)");

  CommonOptions wind_o;
  double wind_step = 100.0;
  CLI::App* wind = app.add_subcommand("wind", "print the interpolated wind profile as CSV on an altitude grid");
  addCommon(wind, wind_o);
  wind->add_option("--step-m", wind_step, "grid step, m (default 100)")->check(CLI::Range(1.0, 10000.0));
  addSite(wind, wind_site);

  CommonOptions bench_o;
  SolveOptions bench_s;
  int bench_repeat = 1;
  CLI::App* bench = app.add_subcommand(
      "bench", "solve cases 1-4 from a cold start with each backend and print a timing table (Markdown)");
  addConfig(bench, bench_o);
  bench_s.solver = "all";
  addSolveOptions(bench, bench_s, {"ipopt", "slsqp", "all"});
  bench->add_option("--repeat", bench_repeat, "runs per case (default 1)")->check(CLI::PositiveNumber);
  bool bench_replans = false;
  bench->add_flag("--replans", bench_replans,
                  "also replan each verified plan mid-flight (a quarter, half and three quarters along it, on it and "
                  "500 m / 50 m off), warm-started from it; a second table");

  CommonOptions sweep_o;
  SolveOptions sweep_s;
  cli::SweepOptions sweep_w;
  CLI::App* sweep = app.add_subcommand(
      "sweep", "plan a generated set of requests (stations, headings, weights, winds, replans, soundings); Markdown");
  addConfig(sweep, sweep_o);
  addSolveOptions(sweep, sweep_s, {"ipopt", "slsqp"});
  sweep
      ->add_option("--count", sweep_w.count,
                   "cold-start requests (default 60; 3 mid-flight replans are added for "
                   "each of the first 4 verified jet-stream plans)")
      ->check(CLI::Range(1, 100000));
  sweep->add_option("--seed", sweep_w.seed, "seed of the generated requests (default 1)");
  sweep->add_option("--scenario", sweep_w.scenario,
                    "the scenario whose xi, gamma and power limits, constraints and initial state the generated "
                    "stations take (default case2); each draws its wind, eta, station and launch heading");
  sweep->add_option("--sounding", sweep_w.soundings, "also plan cases 2-4 and 4 generated stations in this sounding")
      ->check(CLI::ExistingFile);
  sweep->add_option("--csv", sweep_w.csv, "one row per request");

  try {
    app.parse(argc, argv);
    for (auto [cmd, o] :
         {std::make_pair(solve, &solve_s), std::make_pair(bench, &bench_s), std::make_pair(sweep, &sweep_s)})
      o->hessian_given = cmd->get_option("--hessian")->count() > 0;
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (trim->parsed()) return runTrim(trim_o, trim_h, trim_g, trim_v, trim_site);
    if (env->parsed()) return runEnvironment(env_o, env_h, env_step, env_site);
    if (sim->parsed()) return runSimulate(sim_o, sim_controls, sim_csv, sim_dt);
    if (solve->parsed()) return runSolve(solve_o, solve_s);
    if (bench->parsed()) return runBench(bench_o, bench_s, bench_repeat, bench_replans);
    if (sweep->parsed()) {
      const PlannerConfig config = loadConfig(configPath(sweep_o));
      const ScenarioSet set = loadScenarios(scenariosPath(sweep_s), config);
      sweep_w.progress = !sweep_s.quiet;
      sweep_s.quiet = true;  // no per-iteration lines: one per request
      return cli::runSweep(config, set, planOptions(sweep_s, parseSolverBackend(sweep_s.solver)), sweep_w, std::cout);
    }
    if (wind->parsed()) return runWind(wind_o, wind_step, wind_site);
    if (rep->parsed()) {
      cli::printModelReport(cli::loadModel(configPath(rep_o), rep_o.wind), std::cout);
      return 0;
    }
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << std::endl;
    return 2;
  }
  return 1;
}
