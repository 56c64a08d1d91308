#include "ascent_planner/io/trajectory_csv.h"

#include "csv_util.h"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>
#include <vector>

namespace ascent_planner {

const char* const kTrajectoryCsvHeader =
    "time_s,speed_mps,gamma_rad,heading_rad,north_m,east_m,altitude_m,throttle,thrust_n,alpha_rad,bank_rad,"
    "wind_north_mps,wind_east_mps";

void writeTrajectoryCsv(std::ostream& out, const AirshipDynamics& model, const Trajectory& traj) {
  out << kTrajectoryCsvHeader << '\n' << std::setprecision(10);
  for (std::size_t k = 0; k < traj.size(); ++k) {
    const State& x = traj.states[k];
    const Control& u = traj.controls[k];
    const WindSample w = model.wind().at(x(kAltitude));
    const double thrust = u(kThrottle) * model.thrust().maxThrust(x(kAltitude), x(kGamma)).thrust_n;
    out << traj.time_s[k];
    for (int i = 0; i < kStateDim; ++i) out << ',' << x(i);
    out << ',' << u(kThrottle) << ',' << thrust << ',' << u(kAlpha) << ',' << u(kBank) << ',' << w.north_mps << ','
        << w.east_mps << '\n';
  }
}

void writeTrajectoryCsv(const std::string& path, const AirshipDynamics& model, const Trajectory& traj) {
  std::ofstream f(path);
  if (!f) throw InputError(path + ": cannot open for writing");
  writeTrajectoryCsv(f, model, traj);
  if (!f) throw InputError(path + ": write failed");
}

using detail::isBlankOrComment;
using detail::splitCsv;

ControlSchedule readControlScheduleCsv(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw InputError(path + ": cannot open file");
  std::string line;
  int line_no = 0;
  std::vector<std::string> header;
  while (std::getline(f, line)) {
    ++line_no;
    if (isBlankOrComment(line)) continue;
    header = splitCsv(line);
    break;
  }
  if (header.empty()) throw InputError(path + ": empty file (expected header time_s,throttle,alpha_rad,bank_rad)");
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < header.size(); ++i) col[header[i]] = i;
  const char* names[4] = {"time_s", "throttle", "alpha_rad", "bank_rad"};
  for (const char* n : names)
    if (!col.count(n)) throw InputError(path + ":" + std::to_string(line_no) + ": missing column '" + n + "'");
  std::vector<double> times;
  std::vector<Control> controls;
  while (std::getline(f, line)) {
    ++line_no;
    if (isBlankOrComment(line)) continue;
    const std::vector<std::string> fields = splitCsv(line);
    if (fields.size() != header.size())
      throw InputError(path + ":" + std::to_string(line_no) + ": expected " + std::to_string(header.size()) +
                       " fields, found " + std::to_string(fields.size()));
    double v[4];
    for (int i = 0; i < 4; ++i) {
      const std::string& s = fields[col[names[i]]];
      if (!detail::parseNumber(s, v[i]))
        throw InputError(path + ":" + std::to_string(line_no) + ": column '" + names[i] + "' is not a number: '" + s +
                         "'");
    }
    if (!times.empty() && !(v[0] > times.back()))
      throw InputError(path + ":" + std::to_string(line_no) + ": time_s must strictly increase");
    times.push_back(v[0]);
    controls.push_back(Control(v[1], v[2], v[3]));
  }
  if (times.size() < 2) throw InputError(path + ": needs at least two rows of controls");
  return ControlSchedule(times, controls);
}

}  // namespace ascent_planner
