cmake_minimum_required(VERSION 3.16)
project(ascent_planner CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ASCENT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(ASCENT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(catkin REQUIRED COMPONENTS roscpp roslib std_msgs std_srvs geometry_msgs nav_msgs visualization_msgs
  trajectory_msgs actionlib actionlib_msgs diagnostic_updater diagnostic_msgs tf2_ros rosgraph_msgs message_generation)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(NLopt REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
find_package(OpenMP REQUIRED)

add_message_files(FILES PlanControls.msg PlanTrajectory.msg ReferenceState.msg WindProfile.msg)
# Closed loop (issue 12): simulator state, commands, gains, the controller's status, the flight's summary.
add_message_files(FILES AirshipState.msg ControlCommand.msg FeedbackGains.msg FlightSummary.msg TrackingStatus.msg)
add_service_files(FILES PlanAscent.srv)
add_action_files(FILES PlanAscent.action)
generate_messages(DEPENDENCIES std_msgs geometry_msgs nav_msgs actionlib_msgs)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ascent_planner_core
  CATKIN_DEPENDS roscpp roslib std_msgs std_srvs geometry_msgs nav_msgs visualization_msgs trajectory_msgs actionlib
    actionlib_msgs diagnostic_updater diagnostic_msgs tf2_ros rosgraph_msgs message_runtime
  DEPENDS EIGEN3)

# ---------------------------------------------------------------------------------------------
# Core library: the flight model and the optimizer. No ROS include, no ROS link (checked by
# scripts/check_core_is_ros_free, run by scripts/test).
add_library(ascent_planner_core
  src/core/common/types.cpp
  src/core/common/thread_cpu_clock.cpp
  src/core/math/angles.cpp
  src/core/math/bicubic_hermite.cpp
  src/core/math/monotone_cubic.cpp
  src/core/math/smoothing_spline.cpp
  src/core/environment/atmosphere.cpp
  src/core/environment/flight_environment.cpp
  src/core/environment/jet_stream_wind.cpp
  src/core/environment/scaled_wind.cpp
  src/core/environment/sounding_atmosphere.cpp
  src/core/environment/tabulated_wind.cpp
  src/core/vehicle/aerodynamics.cpp
  src/core/vehicle/trim_solver.cpp
  src/core/vehicle/thrust_model.cpp
  src/core/dynamics/airship_dynamics.cpp
  src/core/dynamics/rk4_integrator.cpp
  src/core/dynamics/control_schedule.cpp
  src/core/dynamics/simulation.cpp
  src/core/problem/path_constraints.cpp
  src/core/problem/cost.cpp
  src/core/nlp/nlp_problem.cpp
  src/core/nlp/nlp_solver.cpp
  src/core/nlp/ipopt_solver.cpp
  src/core/nlp/slsqp_solver.cpp
  src/core/nlp/feasibility_polish.cpp
  src/core/nlp/optimality_check.cpp
  src/core/transcription/interval_rollout.cpp
  src/core/transcription/multiple_shooting.cpp
  src/core/transcription/timed_multipliers.cpp
  src/core/planner/initial_guess.cpp
  src/core/planner/trajectory_verifier.cpp
  src/core/planner/ascent_planner.cpp
  src/core/io/config_loader.cpp
  src/core/io/planner_defaults.cpp
  src/core/io/scenario_loader.cpp
  src/core/io/trajectory_csv.cpp
  src/core/io/wind_profile_loader.cpp
  # Flight (issue 12): the tracking LQR and controller, the simulator's truth model, wind and summary.
  src/core/control/control_limits.cpp
  src/core/control/tracking_lqr.cpp
  src/core/control/tracking_controller.cpp
  src/core/control/wind_estimator.cpp
  src/core/control/wind_margin.cpp
  src/core/sim/sim_wind.cpp
  src/core/sim/airship_simulator.cpp
  src/core/sim/flight_outcome.cpp)
target_include_directories(ascent_planner_core PUBLIC include)
target_link_libraries(ascent_planner_core PUBLIC Eigen3::Eigen PRIVATE yaml-cpp NLopt::nlopt PkgConfig::IPOPT OpenMP::OpenMP_CXX)
target_compile_options(ascent_planner_core PRIVATE -Wall -Wextra)
target_compile_definitions(ascent_planner_core PUBLIC EIGEN_MPL2_ONLY)

# Command-line tool (no master needed): rosrun ascent_planner ascent_plan ...
add_executable(ascent_plan src/cli/ascent_plan.cpp src/cli/model_report.cpp src/cli/plan_json.cpp src/cli/sweep.cpp)
target_link_libraries(ascent_plan ascent_planner_core nlohmann_json::nlohmann_json CLI11::CLI11)
target_compile_definitions(ascent_plan PRIVATE ASCENT_DEFAULT_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
target_compile_options(ascent_plan PRIVATE -Wall -Wextra)

# ---------------------------------------------------------------------------------------------
# ROS node: a thin layer over the core; all message conversion lives in src/ros/ros_conversions.cpp.
# It finds config/ through roslib (ROS_PACKAGE_PATH): the source tree in the devel space,
# share/ascent_planner/config in an install space.
add_library(ascent_planner_ros src/ros/ros_conversions.cpp src/ros/package_config.cpp src/ros/planner_node.cpp)
target_include_directories(ascent_planner_ros PUBLIC include ${catkin_INCLUDE_DIRS} ${CATKIN_DEVEL_PREFIX}/include)
target_link_libraries(ascent_planner_ros PUBLIC ascent_planner_core ${catkin_LIBRARIES})
target_compile_options(ascent_planner_ros PRIVATE -Wall -Wextra)
add_dependencies(ascent_planner_ros ${PROJECT_NAME}_generate_messages_cpp ${catkin_EXPORTED_TARGETS})
add_executable(ascent_planner_node src/ros/ascent_planner_node.cpp)
target_link_libraries(ascent_planner_node ascent_planner_ros)

# Closed loop (issue 12): the airship simulator and the tracking controller (src/ros/*_node.cpp),
# their message conversions and the controller's one client of the planner.
add_library(ascent_planner_flight src/ros/flight_conversions.cpp src/ros/planner_client.cpp
  src/ros/airship_sim_node.cpp src/ros/tracking_controller_node.cpp)
target_include_directories(ascent_planner_flight PUBLIC include ${catkin_INCLUDE_DIRS} ${CATKIN_DEVEL_PREFIX}/include)
target_link_libraries(ascent_planner_flight PUBLIC ascent_planner_ros ascent_planner_core ${catkin_LIBRARIES})
target_compile_options(ascent_planner_flight PRIVATE -Wall -Wextra)
add_dependencies(ascent_planner_flight ${PROJECT_NAME}_generate_messages_cpp ${catkin_EXPORTED_TARGETS})
add_executable(airship_sim_node src/ros/airship_sim_main.cpp)
target_link_libraries(airship_sim_node ascent_planner_flight)
add_executable(tracking_controller_node src/ros/tracking_controller_main.cpp)
target_link_libraries(tracking_controller_node ascent_planner_flight)
install(TARGETS ascent_planner_flight airship_sim_node tracking_controller_node
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

install(TARGETS ascent_planner_core ascent_planner_ros ascent_planner_node ascent_plan
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/ascent_planner/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config launch rviz DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
# rosrun ascent_planner plan_client.py / static_frame from an install space (shebang set to
# PYTHON_EXECUTABLE). scripts/check_install plans case 1 from a temporary install prefix alone.
catkin_install_python(PROGRAMS scripts/plan_client.py scripts/static_frame
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# ---------------------------------------------------------------------------------------------
if(CATKIN_ENABLE_TESTING)
  # Fast unit tests (the model, the NLP layer, the planner's pieces, one small plan per backend).
  catkin_add_gtest(test_unit
    test/test_atmosphere_wind.cpp
    test/test_vehicle.cpp
    test/test_dynamics.cpp
    test/test_config.cpp
    test/test_wind_profiles.cpp
    test/test_planner_defaults.cpp
    test/test_nlp.cpp
    test/test_main.cpp)
  target_link_libraries(test_unit ascent_planner_core)
  target_compile_definitions(test_unit PRIVATE ASCENT_TEST_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
    ASCENT_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")

  # Slow end-to-end solves: the paper's cases, soundings, replans, failures.
  catkin_add_gtest(test_solver test/test_solver.cpp test/test_main.cpp)
  target_link_libraries(test_solver ascent_planner_core)
  target_compile_definitions(test_solver PRIVATE ASCENT_TEST_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
    ASCENT_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")

  # Message conversions, the action / service field match (no master).
  catkin_add_gtest(test_ros_conversions test/test_ros_conversions.cpp test/test_main.cpp)
  target_link_libraries(test_ros_conversions ascent_planner_ros)
  target_compile_definitions(test_ros_conversions PRIVATE ASCENT_TEST_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")

  # Closed loop (issue 12): the tracking LQR, the controller, the simulator's winds; no ROS, fast.
  catkin_add_gtest(test_flight test/test_flight.cpp test/test_main.cpp)
  target_link_libraries(test_flight ascent_planner_core)
  target_compile_definitions(test_flight PRIVATE ASCENT_TEST_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
    ASCENT_TEST_PLAN_CSV="${PROJECT_SOURCE_DIR}/docs/figures/case2.csv")

  # Command line and scripts (plot_ascent, reproduce_paper, sweep_routes, sweep_altitudes, sounding_variant),
  # unittest with JUnit output.
  catkin_run_tests_target("pyunit" test_scripts "pyunit-test_scripts.xml"
    COMMAND "/usr/bin/python3 ${PROJECT_SOURCE_DIR}/test/test_scripts.py ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pyunit-test_scripts.xml"
    DEPENDENCIES ascent_plan)

  # scripts/closed_loop (issue 12): arguments, a bad wind file, one short headless flight.
  catkin_run_tests_target("pyunit" test_closed_loop_script "pyunit-test_closed_loop_script.xml"
    COMMAND "/usr/bin/python3 ${PROJECT_SOURCE_DIR}/test/test_closed_loop_script.py ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pyunit-test_closed_loop_script.xml"
    DEPENDENCIES ascent_plan ascent_planner_node airship_sim_node tracking_controller_node)

  # Integration tests with their own master (rostest).
  find_package(rostest REQUIRED)
  add_rostest_gtest(test_planner_node_ros test/planner_node.test test/test_planner_node.cpp)
  target_include_directories(test_planner_node_ros PRIVATE include ${catkin_INCLUDE_DIRS} ${CATKIN_DEVEL_PREFIX}/include)
  target_link_libraries(test_planner_node_ros ascent_planner_ros ${catkin_LIBRARIES})
  add_dependencies(test_planner_node_ros ascent_planner_node ${PROJECT_NAME}_generate_messages_cpp)
  # Parameter checks at startup and the launch file's args (Python, spawns the node).
  add_rostest(test/planner_params.test DEPENDENCIES ascent_planner_node ${PROJECT_NAME}_generate_messages_py)

  # Closed loop (issue 12), with their own master: the simulator and the controller alone (fast), and
  # the whole loop with the planner (slow: the lockstep clock waits for every 2-10 s replan).
  foreach(t airship_sim tracking_controller tracking_controller_replan closed_loop)
    if(t STREQUAL "closed_loop")
      set(src test/test_closed_loop.cpp)
    else()
      set(src test/test_${t}_node.cpp)
    endif()
    add_rostest_gtest(test_${t}_ros test/${t}.test ${src})
    target_include_directories(test_${t}_ros PRIVATE include ${catkin_INCLUDE_DIRS} ${CATKIN_DEVEL_PREFIX}/include)
    target_link_libraries(test_${t}_ros ascent_planner_flight ${catkin_LIBRARIES})
    target_compile_definitions(test_${t}_ros PRIVATE ASCENT_TEST_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
      ASCENT_TEST_PLAN_CSV="${PROJECT_SOURCE_DIR}/docs/figures/case2.csv")
    add_dependencies(test_${t}_ros airship_sim_node tracking_controller_node ascent_planner_node
      ${PROJECT_NAME}_generate_messages_cpp)
  endforeach()
  # The same loop with the first plan's margin for a forecast off by 20 %: it also asserts the airspace.
  add_rostest(test/closed_loop_margin.test DEPENDENCIES test_closed_loop_ros)
endif()
