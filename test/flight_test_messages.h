/// @file flight_test_messages.h
/// @brief What the closed-loop rostests publish and how they wait: a plan and a state message
///        built from core types, and a wall-clock poll.
#pragma once
#include <mutex>

#include <ros/ros.h>

#include "ascent_planner/AirshipState.h"
#include "ascent_planner/PlanTrajectory.h"
#include "ascent_planner/dynamics/trajectory.h"

namespace ascent_planner {
namespace test {

/// The plan `t` as the planner publishes it (paper frame; the quantities the controller does not
/// read are zero), stamped `stamp` (the time the plan starts).
inline PlanTrajectory planMessage(const Trajectory& t, const ros::Time& stamp = ros::Time()) {
  PlanTrajectory m;
  m.header.stamp = stamp;
  m.header.frame_id = "map";
  m.scenario = "case2";
  for (std::size_t k = 0; k < t.size(); ++k) {
    const State& x = t.states[k];
    const Control& u = t.controls[k];
    m.time_from_start.push_back(t.time_s[k]);
    m.speed.push_back(x(kSpeed));
    m.gamma.push_back(x(kGamma));
    m.heading.push_back(x(kHeading));
    m.north.push_back(x(kNorth));
    m.east.push_back(x(kEast));
    m.altitude.push_back(x(kAltitude));
    m.throttle.push_back(u(kThrottle));
    m.alpha.push_back(u(kAlpha));
    m.bank.push_back(u(kBank));
  }
  for (auto* v : {&m.climb_rate, &m.wind_north, &m.wind_east, &m.wind_variation_x, &m.wind_variation_y,
                  &m.wind_variation_z, &m.thrust})
    v->assign(t.size(), 0.0);
  return m;
}

/// The simulator's state message of x at simulated time t (s), with the wind it measured (m/s).
inline AirshipState stateMessage(double t, const State& x, double wind_east = 0.0, double wind_north = 0.0) {
  AirshipState s;
  s.header.stamp = ros::Time(t);
  s.speed = x(kSpeed);
  s.gamma = x(kGamma);
  s.heading = x(kHeading);
  s.north = x(kNorth);
  s.east = x(kEast);
  s.altitude = x(kAltitude);
  s.wind_east = wind_east;
  s.wind_north = wind_north;
  return s;
}

/// Polls `pred` every 10 ms of wall time for up to `seconds`, under `mutex` when one is given.
template <typename Pred>
bool waitFor(std::mutex* mutex, Pred pred, double seconds = 10.0) {
  for (int i = 0; i < seconds * 100; ++i) {
    if (mutex) {
      std::lock_guard<std::mutex> lock(*mutex);
      if (pred()) return true;
    } else if (pred()) {
      return true;
    }
    ros::WallDuration(0.01).sleep();
  }
  return false;
}

}  // namespace test
}  // namespace ascent_planner
