#include "model_report.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ostream>

#include "ascent_planner/dynamics/control_schedule.h"
#include "ascent_planner/dynamics/simulation.h"
#include "ascent_planner/vehicle/trim_solver.h"

namespace ascent_planner {
namespace cli {

std::string defaultConfigDir() {
  if (const char* env = std::getenv("ASCENT_PLANNER_CONFIG_DIR")) return env;
  return ASCENT_DEFAULT_CONFIG_DIR;
}

Loaded loadModel(const std::string& config_path, const std::string& wind_name) {
  PlannerConfig config = loadConfig(config_path);
  AirshipDynamics model(config.model,
                        makeEnvironment(config, wind_name.empty() ? config.wind.default_model : wind_name));
  return {std::move(config), std::move(model)};
}

void printModelReport(const Loaded& l, std::ostream& out) {
  const ModelParameters& p = l.config.model;
  const TrimSolver trim(p.airship, p.aerodynamics, p.atmosphere);
  char buf[256];
  out << "VIA-200 flight model (wind: " << l.model.wind().name() << ")\n";
  std::snprintf(buf, sizeof buf, "  net weight mg - B = %.1f N, propulsive power = %.0f W, reference area = %.1f m^2\n",
                p.airship.netWeight(), p.airship.propulsivePower(), l.model.aerodynamics().referenceArea());
  out << buf;
  out << "\nMaximum-speed trim (T V = P eta_p eta_m), Sec. III.B\n";
  out << "  h [km]  rho [kg/m3]  m_T [t]   gamma=-10: V [m/s]   gamma=0: V [m/s] alpha [deg] T [N]   gamma=+10: V "
         "[m/s]  hdot [m/s]\n";
  for (int km = 0; km <= 24; km += 2) {
    const double h = km * 1000.0;
    const AtmosphereSample a = l.model.atmosphere().at(h);
    const TrimPoint d = trim.solve(h, deg2rad(-10.0)), z = trim.solve(h, 0.0), c = trim.solve(h, deg2rad(10.0));
    std::snprintf(buf, sizeof buf, "  %6.1f  %11.5f  %7.1f   %18.2f   %16.2f %11.2f %7.0f   %18.2f  %10.2f\n",
                  h / 1000.0, a.density_kgpm3, l.model.mass().at(a.density_kgpm3).total_mass_kg / 1000.0, d.speed_mps,
                  z.speed_mps, rad2deg(z.alpha_rad), z.thrust_n, c.speed_mps, c.speed_mps * std::sin(deg2rad(10.0)));
    out << buf;
  }
  out << "  paper: 8.184 m/s at sea level (Eq. 24), 20 m/s design speed at 20 km, 30.8 m/s at 24 km, -10 deg (Fig. "
         "8)\n";

  // A short climb: full throttle, the sea-level climbing-trim angle of attack, wings level.
  const TrimPoint c0 = trim.solve(0.0, deg2rad(10.0));
  const double duration = 3600.0;
  const ControlSchedule schedule({0.0, duration}, {Control(1.0, c0.alpha_rad, 0.0), Control(1.0, c0.alpha_rad, 0.0)});
  const Trajectory traj = simulate(l.model, l.config.boundary.initial, schedule, 360);
  out << "\nOne hour at full throttle, alpha = " << rad2deg(c0.alpha_rad)
      << " deg (sea-level +10 deg climb trim), bank 0, from Eq. 24\n";
  out << "  t [min]  V [m/s]  gamma [deg]  heading [deg]  north [km]  east [km]  h [m]  wind E [m/s]\n";
  for (std::size_t k = 0; k < traj.size(); k += 36) {
    const State& x = traj.states[k];
    std::snprintf(buf, sizeof buf, "  %7.0f  %7.3f  %11.3f  %13.2f  %10.3f  %9.3f  %5.0f  %12.2f\n",
                  traj.time_s[k] / 60.0, x(kSpeed), rad2deg(x(kGamma)), rad2deg(x(kHeading)), x(kNorth) / 1000.0,
                  x(kEast) / 1000.0, x(kAltitude), l.model.wind().at(x(kAltitude)).east_mps);
    out << buf;
  }
}

}  // namespace cli
}  // namespace ascent_planner
