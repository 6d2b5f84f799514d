<launch>
  <!-- robot1..robotN, one agent.launch each. roslaunch has no loop, so this file includes
       itself with n - 1. -->
  <arg name="n"/>
  <include file="$(find adaptive_autonomy)/launch/agent.launch">
    <arg name="agent" value="robot$(arg n)"/>
  </include>
  <include if="$(eval int(n) > 1)" file="$(find adaptive_autonomy)/launch/robots.launch">
    <arg name="n" value="$(eval int(n) - 1)"/>
  </include>
</launch>
