<launch>
  <!-- The planner and an RViz view of ~path, ~markers (airspace box, target, path coloured by
       throttle) and the moving ~reference (as ~reference_marker). Needs Debian's rviz package. -->
  <arg name="default_scenario" default="case1"/>
  <arg name="frame_id" default="map"/>
  <arg name="reference_rate" default="10.0"/>
  <include file="$(find ascent_planner)/launch/ascent_planner.launch">
    <arg name="default_scenario" value="$(arg default_scenario)"/>
    <arg name="frame_id" value="$(arg frame_id)"/>
    <arg name="reference_rate" value="$(arg reference_rate)"/>
  </include>
  <node pkg="rviz" type="rviz" name="rviz" args="-d $(find ascent_planner)/rviz/ascent.rviz -f $(arg frame_id)"/>
</launch>
