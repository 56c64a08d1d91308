<launch>
  <!-- The closed loop in simulated time: the planner, the airship simulator (its own wind) and
       the tracking controller. scripts/closed_loop runs it headless and prints the summary.
       Every arg but `output` defaults to empty, which leaves the nodes' own defaults (README
       "Flying the plan"): the scenario file's default scenario, the jet stream x1.0 without
       turbulence, lockstep with no time cap, 1 s steps and commands, LQR + replanning, frame
       "map", config/planner.yaml's max_solve_time. A given arg sets the parameter of that name. -->
  <arg name="scenario" default=""/>
  <!-- the simulated wind: none | jet_stream | profile:<name> | file:<path>, times wind_scale,
       plus frozen turbulence of `turbulence` m/s RMS (0: off) seeded with `seed` -->
  <arg name="sim_wind" default=""/>
  <arg name="wind_scale" default=""/>
  <arg name="turbulence" default=""/>
  <arg name="seed" default=""/>
  <arg name="controller" default=""/>  <!-- open_loop | lqr | lqr_replan -->
  <!-- m: the first plan keeps this far inside the airspace's north and east bounds (0: none) -->
  <arg name="first_plan_airspace_margin" default=""/>
  <!-- the forecast wind's strength may be off by this fraction: the first plan is made again inside
       the airspace by the margin the LQR alone needs in the forecast times 1 +- it (0: off) -->
  <arg name="wind_uncertainty" default=""/>
  <!-- lockstep: the simulator waits for each command (as fast as the loop runs, independent of
       the machine); time_factor caps simulated s per wall s (0: no cap; required without lockstep) -->
  <arg name="lockstep" default=""/>
  <arg name="time_factor" default=""/>
  <arg name="step" default=""/>
  <arg name="control_period" default=""/>
  <arg name="csv" default=""/>  <!-- the flown trajectory CSV, written when the flight ends -->
  <arg name="frame_id" default=""/>
  <arg name="max_solve_time" default=""/>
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
    <param if="$(eval arg('scenario') != '')" name="scenario" type="str" value="$(arg scenario)"/>
    <param if="$(eval arg('sim_wind') != '')" name="sim_wind" type="str" value="$(arg sim_wind)"/>
    <param if="$(eval arg('wind_scale') != '')" name="wind_scale" type="double" value="$(arg wind_scale)"/>
    <param if="$(eval arg('turbulence') != '')" name="turbulence" type="double" value="$(arg turbulence)"/>
    <param if="$(eval arg('seed') != '')" name="seed" type="int" value="$(arg seed)"/>
    <param if="$(eval arg('lockstep') != '')" name="lockstep" type="bool" value="$(arg lockstep)"/>
    <param if="$(eval arg('time_factor') != '')" name="time_factor" type="double" value="$(arg time_factor)"/>
    <param if="$(eval arg('step') != '')" name="step" type="double" value="$(arg step)"/>
    <param if="$(eval arg('control_period') != '')" name="control_period" type="double" value="$(arg control_period)"/>
    <param if="$(eval arg('csv') != '')" name="csv" type="str" value="$(arg csv)"/>
    <param if="$(eval arg('frame_id') != '')" name="frame_id" type="str" value="$(arg frame_id)"/>
    <remap from="command" to="tracking_controller/command"/>
  </node>

  <node pkg="ascent_planner" type="tracking_controller_node" name="tracking_controller" output="$(arg output)"
        required="true">
    <param if="$(eval arg('scenario') != '')" name="scenario" type="str" value="$(arg scenario)"/>
    <param if="$(eval arg('controller') != '')" name="controller" type="str" value="$(arg controller)"/>
    <param if="$(eval arg('first_plan_airspace_margin') != '')" name="first_plan_airspace_margin" type="double"
           value="$(arg first_plan_airspace_margin)"/>
    <param if="$(eval arg('wind_uncertainty') != '')" name="wind_uncertainty" type="double"
           value="$(arg wind_uncertainty)"/>
    <param if="$(eval arg('lockstep') != '')" name="lockstep" type="bool" value="$(arg lockstep)"/>
    <param if="$(eval arg('frame_id') != '')" name="frame_id" type="str" value="$(arg frame_id)"/>
    <remap from="state" to="airship_sim/state"/>
    <remap from="plan" to="ascent_planner/trajectory"/>
  </node>
</launch>
