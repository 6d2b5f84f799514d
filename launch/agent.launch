<launch>
  <!-- One agent (a robot or BASE): every per-agent node, in the agent's own namespace.
       Agents talk to each other only through out/ and in/ topics, relayed by globalsync. -->
  <arg name="agent"/>
  <arg name="is_base" default="false"/>

  <group ns="$(arg agent)">
    <param name="agent_name" value="$(arg agent)"/>

    <!-- SECTION swarm_main (owner: foundation) -->
    <node unless="$(arg is_base)" pkg="adaptive_autonomy" type="movetogoal" name="movetogoal" required="true"/>
    <!-- END SECTION swarm_main -->

    <!-- SECTION pagerank_trust (owner: state sync / trust / PageRank) -->
    <!-- END SECTION pagerank_trust -->

    <!-- SECTION task_allocation (owner: mission) -->
    <!-- END SECTION task_allocation -->
  </group>
</launch>
