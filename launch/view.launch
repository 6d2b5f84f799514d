<launch>
  <!-- RViz with the saved view of the swarm (config/adaptive_autonomy.rviz: /view/markers in
       frame odom, seen from above). Start it next to a running scenario (view:=true, e.g.
       `export ROS_MASTER_URI=...` as run_scenario prints it) or use replay.launch for a bag. -->
  <arg name="rviz_config" default="$(find adaptive_autonomy)/config/adaptive_autonomy.rviz" doc="RViz config file"/>
  <node pkg="rviz" type="rviz" name="rviz" args="-d $(arg rviz_config)" required="true"/>
</launch>
