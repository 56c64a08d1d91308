/// @file timed_multipliers.h
/// @brief The Lagrange multipliers of a solved transcription as functions of time, independent of
///        its grid: what a replan starts Ipopt's dual variables from (docs/BENCHMARKS.md,
///        "Replanning").
#pragma once

#include <map>
#include <vector>

namespace ascent_planner {

/// Each kind of row or variable bound (a defect component, a terminal condition, a path
/// constraint, a node control or state component) is a series over time. A series holds the
/// multiplier per unit of what one entry stands for: defects and terminal rows as they are (a
/// defect's multiplier is the costate at the segment's end), a path row or a node state's bound
/// per second of its RK4 step, a node control's bound per second of its control interval. So a
/// grid with other steps, intervals or final time reads the same function.
struct TimedMultipliers {
  struct Series {
    std::vector<double> time_s;   ///< ascending
    std::vector<double> density;  ///< multiplier per unit (see above)
  };
  using Kinds = std::map<int, Series>;
  Kinds rows, lower, upper;  ///< constraint rows; lower and upper variable bounds

  bool empty() const { return rows.empty(); }
  /// Appends an entry; sortByTime() orders each series once all are in.
  static void add(Kinds& kinds, int kind, double time_s, double density);
  void sortByTime();
  /// The series of `kind` at time t: linear between entries, held beyond the ends; 0 for a kind
  /// it does not have.
  static double at(const Kinds& kinds, int kind, double time_s);
  /// The same functions on a clock that starts `dt` s later (a replan from the plan at t = dt).
  TimedMultipliers shifted(double dt) const;
};

}  // namespace ascent_planner
