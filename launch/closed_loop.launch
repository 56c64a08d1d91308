<launch>
  <!-- The closed loop in simulated time: the planner, the airship simulator (its own wind) and
       the tracking controller. scripts/closed_loop runs it headless and prints the summary. -->
  <arg name="scenario" default="case2"/>
  <!-- the simulated wind: none | jet_stream | profile:<name> | file:<path>, times wind_scale,
       plus frozen turbulence of `turbulence` m/s RMS (0: off) seeded with `seed` -->
  <arg name="sim_wind" default="jet_stream"/>
  <arg name="wind_scale" default="1.0"/>
  <arg name="turbulence" default="0.0"/>
  <arg name="seed" default="0"/>
  <arg name="controller" default="lqr_replan"/>  <!-- open_loop | lqr | lqr_replan -->
  <!-- lockstep: the simulator waits for each command (as fast as the loop runs, independent of
       the machine); time_factor caps simulated s per wall s (0: no cap; required without lockstep) -->
  <arg name="lockstep" default="true"/>
  <arg name="time_factor" default="0.0"/>
  <arg name="step" default="1.0"/>
  <arg name="control_period" default="1.0"/>
  <arg name="csv" default=""/>  <!-- the flown trajectory CSV, written when the flight ends -->
  <arg name="frame_id" default="map"/>
  <arg name="max_solve_time" default="180.0"/>
  <arg name="output" default="screen"/>

  <param name="/use_sim_time" value="true"/>

  <include file="$(find ascent_planner)/launch/ascent_planner.launch">
    <arg name="default_scenario" value="$(arg scenario)"/>
    <arg name="frame_id" value="$(arg frame_id)"/>
    <!-- the ~reference stream runs on simulated time; the controller does not use it -->
    <arg name="reference_rate" value="0.01"/>
    <arg name="max_solve_time" value="$(arg max_solve_time)"/>
    <arg name="output" value="$(arg output)"/>
  </include>

  <node pkg="ascent_planner" type="airship_sim_node" name="airship_sim" output="$(arg output)" required="true">
    <param name="scenario" value="$(arg scenario)"/>
    <param name="sim_wind" value="$(arg sim_wind)"/>
    <param name="wind_scale" value="$(arg wind_scale)"/>
    <param name="turbulence" value="$(arg turbulence)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="lockstep" value="$(arg lockstep)"/>
    <param name="time_factor" value="$(arg time_factor)"/>
    <param name="step" value="$(arg step)"/>
    <param name="control_period" value="$(arg control_period)"/>
    <param name="csv" value="$(arg csv)"/>
    <param name="frame_id" value="$(arg frame_id)"/>
    <remap from="command" to="tracking_controller/command"/>
  </node>

  <node pkg="ascent_planner" type="tracking_controller_node" name="tracking_controller" output="$(arg output)"
        required="true">
    <param name="scenario" value="$(arg scenario)"/>
    <param name="controller" value="$(arg controller)"/>
    <param name="lockstep" value="$(arg lockstep)"/>
    <param name="frame_id" value="$(arg frame_id)"/>
    <remap from="state" to="airship_sim/state"/>
    <remap from="plan" to="ascent_planner/trajectory"/>
  </node>
</launch>
