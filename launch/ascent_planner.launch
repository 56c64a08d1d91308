<launch>
  <!-- The ascent planner: the /plan_ascent service and the ~plan_ascent action, latched ~path,
       ~trajectory, ~multi_dof_trajectory and ~markers, the ~reference stream with its tf frame,
       /diagnostics. Every arg defaults to empty, which leaves the node's own default: the
       package's config/ files, config/planner.yaml for solver, nodes, steps, refine and
       max_solve_time, the scenario file's default scenario, frame "map", 10 Hz. A given arg
       sets the node parameter of the same name (README "ROS interface"). -->
  <arg name="config_file" default=""/>
  <arg name="scenarios_file" default=""/>
  <arg name="planner_file" default=""/>
  <arg name="default_scenario" default=""/>
  <arg name="frame_id" default=""/>
  <arg name="reference_rate" default=""/>
  <arg name="solver" default=""/>
  <arg name="nodes" default=""/>
  <arg name="steps" default=""/>
  <arg name="refine" default=""/>
  <arg name="max_solve_time" default=""/>
  <arg name="output" default="screen"/>

  <node pkg="ascent_planner" type="ascent_planner_node" name="ascent_planner" output="$(arg output)" required="true">
    <param if="$(eval arg('config_file') != '')" name="config_file" type="str" value="$(arg config_file)"/>
    <param if="$(eval arg('scenarios_file') != '')" name="scenarios_file" type="str" value="$(arg scenarios_file)"/>
    <param if="$(eval arg('planner_file') != '')" name="planner_file" type="str" value="$(arg planner_file)"/>
    <param if="$(eval arg('default_scenario') != '')" name="default_scenario" type="str" value="$(arg default_scenario)"/>
    <param if="$(eval arg('frame_id') != '')" name="frame_id" type="str" value="$(arg frame_id)"/>
    <param if="$(eval arg('reference_rate') != '')" name="reference_rate" type="double" value="$(arg reference_rate)"/>
    <param if="$(eval arg('solver') != '')" name="solver" type="str" value="$(arg solver)"/>
    <param if="$(eval arg('nodes') != '')" name="nodes" type="int" value="$(arg nodes)"/>
    <param if="$(eval arg('steps') != '')" name="steps" type="int" value="$(arg steps)"/>
    <param if="$(eval arg('refine') != '')" name="refine" type="int" value="$(arg refine)"/>
    <param if="$(eval arg('max_solve_time') != '')" name="max_solve_time" type="double" value="$(arg max_solve_time)"/>
  </node>
</launch>
