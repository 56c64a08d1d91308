<?xml version="1.0"?>
<package format="3">
  <name>ascent_planner</name>
  <version>0.1.0</version>
  <description>
    Optimal three-dimensional ascent of a stratospheric airship (VIA-200) through the jet stream:
    a ROS-free flight-model and trajectory-optimization core (NLopt SLSQP), a command-line tool,
    and a roscpp node offering the PlanAscent service and publishing the plan for a tracking
    controller.
  </description>
  <maintainer email="maintainers@ascent-planner.org">ascent_planner maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <depend>roscpp</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>eigen</depend>
  <depend>nlopt</depend>
  <depend>yaml-cpp</depend>
  <build_depend>message_generation</build_depend>
  <build_depend>nlohmann-json-dev</build_depend>
  <build_depend>cli11</build_depend>
  <exec_depend>message_runtime</exec_depend>

  <test_depend>rostest</test_depend>
  <test_depend>gtest</test_depend>
</package>
