<launch>
  <!-- The planner and an RViz view of ~path, ~markers (airspace box, target, path coloured by
       throttle) and the moving ~reference (as ~reference_marker). Needs Debian's rviz and
       python3-tf2-ros packages. Empty args keep the planner's defaults (launch/ascent_planner.launch). -->
  <arg name="default_scenario" default="case1"/>
  <arg name="frame_id" default="map"/>
  <arg name="reference_rate" default=""/>
  <include file="$(find ascent_planner)/launch/ascent_planner.launch">
    <arg name="default_scenario" value="$(arg default_scenario)"/>
    <arg name="frame_id" value="$(arg frame_id)"/>
    <arg name="reference_rate" value="$(arg reference_rate)"/>
  </include>
  <!-- RViz needs TF data for its fixed frame before the first plan: anchor the launch site under it
       (the node broadcasts ascent_reference under it while the reference streams). -->
  <node pkg="ascent_planner" type="static_frame" name="launch_site_frame" args="$(arg frame_id) ascent_launch_site"/>
  <node pkg="rviz" type="rviz" name="rviz" args="-d $(find ascent_planner)/rviz/ascent.rviz -f $(arg frame_id)"/>
</launch>
