<?xml version="1.0"?>
<package format="3">
  <name>ascent_planner</name>
  <version>0.1.0</version>
  <description>
    Optimal three-dimensional ascent of a stratospheric airship (VIA-200) through the jet stream:
    a ROS-free flight-model and trajectory-optimization core (NLopt SLSQP), a command-line tool,
    and a roscpp node offering the PlanAscent service and action and publishing the plan
    (nav_msgs/Path, trajectory_msgs/MultiDOFJointTrajectory) and a reference stream with its tf
    frame for a tracking controller.
  </description>
  <maintainer email="maintainers@ascent-planner.org">ascent_planner maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <depend>roscpp</depend>
  <depend>roslib</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>trajectory_msgs</depend>
  <depend>actionlib</depend>
  <depend>actionlib_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>diagnostic_msgs</depend>
  <depend>tf2_ros</depend>
  <depend>rosgraph_msgs</depend>
  <depend>eigen</depend>
  <depend>nlopt</depend>
  <depend>coinor-libipopt-dev</depend>
  <depend>yaml-cpp</depend>
  <build_depend>message_generation</build_depend>
  <build_depend>nlohmann-json-dev</build_depend>
  <build_depend>cli11</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <!-- scripts/plan_client.py, scripts/static_frame (installed); plot_ascent, plot_wind -->
  <exec_depend>rospy</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <!-- launch/view.launch -->
  <exec_depend>rviz</exec_depend>
  <exec_depend>roslaunch</exec_depend>

  <test_depend>rostest</test_depend>
  <test_depend>gtest</test_depend>
</package>
