/// @file flight_test_messages.h
/// @brief What the closed-loop rostests publish, record and wait for: plan and state messages made
///        by the nodes' own conversions, topics recorded under a mutex, and a wall-clock poll.
#pragma once
#include <mutex>
#include <string>
#include <vector>

#include <ros/ros.h>
#include <rosgraph_msgs/Log.h>
#include <boost/function.hpp>

#include "ascent_planner/AirshipState.h"
#include "ascent_planner/PlanTrajectory.h"
#include "ascent_planner/dynamics/airship_dynamics.h"
#include "ascent_planner/dynamics/trajectory.h"
#include "ascent_planner/ros/flight_conversions.h"
#include "ascent_planner/ros/ros_conversions.h"

namespace ascent_planner {
namespace test {

/// The plan `t` of case 2 as the planner publishes it (paper frame), stamped `stamp` (its start).
inline PlanTrajectory planMessage(const AirshipDynamics& model, const Trajectory& t,
                                  const ros::Time& stamp = ros::Time()) {
  return ros_conversions::toTrajectory(model, t, "case2", "map", stamp);
}

/// The simulator's state message of x at simulated time t (s), with the wind it measured (m/s)
/// in place of the model's.
inline AirshipState stateMessage(const AirshipDynamics& model, double t, const State& x, double wind_east = 0.0,
                                 double wind_north = 0.0) {
  AirshipState s = flight_conversions::toAirshipState(model, x, Control::Zero(), ros::Time(t), "map", false);
  s.wind_east = wind_east;
  s.wind_north = wind_north;
  return s;
}

/// Subscribes to `topic` and appends every message to `into` under `mutex`.
template <typename M>
ros::Subscriber record(ros::NodeHandle& nh, const std::string& topic, std::mutex& mutex, std::vector<M>& into,
                       std::uint32_t queue = 100) {
  return nh.subscribe<M>(
      topic, queue,
      boost::function<void(const boost::shared_ptr<const M>&)>([&mutex, &into](const boost::shared_ptr<const M>& m) {
        std::lock_guard<std::mutex> lock(mutex);
        into.push_back(*m);
      }));
}

/// Records the text of every /rosout line whose logger name contains `node` into `into`.
inline ros::Subscriber recordLog(ros::NodeHandle& nh, const std::string& node, std::mutex& mutex,
                                 std::vector<std::string>& into) {
  return nh.subscribe<rosgraph_msgs::Log>("/rosout", 100,
                                          boost::function<void(const rosgraph_msgs::LogConstPtr&)>(
                                              [node, &mutex, &into](const rosgraph_msgs::LogConstPtr& m) {
                                                if (m->name.find(node) == std::string::npos) return;
                                                std::lock_guard<std::mutex> lock(mutex);
                                                into.push_back(m->msg);
                                              }));
}

/// The last message of `messages` stamped t, if any (call under the mutex that records them).
template <typename M>
const M* stampedAt(const std::vector<M>& messages, double t) {
  const M* found = nullptr;
  for (const auto& m : messages)
    if (m.header.stamp == ros::Time(t)) found = &m;
  return found;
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
