<launch>
  <!-- The ascent planner: /plan_ascent service, latched ~path ~trajectory ~markers, ~reference. -->
  <arg name="config_file" default="$(find ascent_planner)/config/via200.yaml"/>
  <arg name="scenarios_file" default="$(find ascent_planner)/config/scenarios.yaml"/>
  <arg name="default_scenario" default="case2"/>
  <arg name="frame_id" default="map"/>
  <arg name="reference_rate" default="10.0"/>
  <arg name="nodes" default="41"/>
  <arg name="steps" default="1000"/>
  <!-- the converged plan is polished and returned on refine x steps RK4 steps (1: off) -->
  <arg name="refine" default="8"/>
  <arg name="max_solve_time" default="180.0"/>
  <arg name="output" default="screen"/>

  <node pkg="ascent_planner" type="ascent_planner_node" name="ascent_planner" output="$(arg output)" required="true">
    <param name="config_file" value="$(arg config_file)"/>
    <param name="scenarios_file" value="$(arg scenarios_file)"/>
    <param name="default_scenario" value="$(arg default_scenario)"/>
    <param name="frame_id" value="$(arg frame_id)"/>
    <param name="reference_rate" value="$(arg reference_rate)"/>
    <param name="nodes" value="$(arg nodes)"/>
    <param name="steps" value="$(arg steps)"/>
    <param name="refine" value="$(arg refine)"/>
    <param name="max_solve_time" value="$(arg max_solve_time)"/>
  </node>
</launch>
