<launch>
  <!-- A whole scenario: N robots and BASE, the acoustic channel, the vehicle simulator, the
       simulated clock and, optionally, a bag of every topic. Ends by itself after `duration`
       sim seconds (the clock exits and is required). -->
  <arg name="agents" default="3" doc="number of robots (robot1..robotN), BASE comes on top"/>
  <arg name="channel" default="test2" doc="test1..test4 (config/channels/) or a path to a channel yaml"/>
  <arg name="speed" default="5" doc="sim-time speed factor, 1 = real time"/>
  <arg name="seed" default="0" doc="seed of the channel's loss draws"/>
  <arg name="duration" default="600" doc="sim seconds until the launch ends by itself; 0 = never"/>
  <arg name="bag" default="" doc="path to record every topic to; empty = no recording"/>
  <arg name="step" default="0.05" doc="sim seconds per clock tick; the clock ticks speed/step times per wall second"/>
  <arg name="mission" default="$(find adaptive_autonomy)/config/missions/default.yaml" doc="mission file (task tree), see src/task_allocation/mission.py"/>
  <arg name="time_limit" default="0" doc="sim seconds after which the mission monitor ends the run, MISSION NOT VERIFIED unless verified; 0 = none"/>
  <arg name="channel_file" default="$(eval channel if channel.endswith('.yaml') else find('adaptive_autonomy') + '/config/channels/' + channel + '.yaml')"/>
  <arg name="bag_path" value="$(eval bag if bag == '' or bag.startswith('/') else env('PWD') + '/' + bag)"/>

  <param name="/use_sim_time" value="true"/>
  <param name="/robot_count" value="$(arg agents)"/>
  <rosparam command="load" file="$(find adaptive_autonomy)/config/scenario.yaml"/>
  <rosparam command="load" ns="/scenario/nodes" file="$(find adaptive_autonomy)/config/nodes.yaml"/>
  <param name="/scenario/channel" value="$(arg channel)"/>
  <param name="/scenario/seed" value="$(arg seed)"/>
  <param name="/scenario/speed" value="$(arg speed)"/>
  <param name="/scenario/mission" value="$(arg mission)"/>
  <param name="/scenario/time_limit" value="$(arg time_limit)"/>

  <node pkg="adaptive_autonomy" type="clock" name="clock" required="true" output="screen">
    <rosparam command="load" file="$(find adaptive_autonomy)/config/clock.yaml"/>
    <param name="speed" value="$(arg speed)"/>
    <param name="step" value="$(arg step)"/>
    <param name="duration" value="$(arg duration)"/>
    <rosparam param="wait_for_registered" subst_value="true">$(eval "['/record']" if bag != '' else "[]")</rosparam>
  </node>

  <node pkg="adaptive_autonomy" type="globalsync" name="globalsync" required="true" output="screen">
    <rosparam command="load" file="$(find adaptive_autonomy)/config/channel.yaml"/>
    <rosparam command="load" file="$(arg channel_file)"/>
    <param name="seed" value="$(arg seed)"/>
  </node>

  <node pkg="adaptive_autonomy" type="vehicle_simulator" name="vehicle_simulator" required="true" output="screen">
    <rosparam command="load" file="$(find adaptive_autonomy)/config/simulator.yaml"/>
  </node>

  <!-- The global bidding clock (B.2.4), a simulation convenience. -->
  <node pkg="adaptive_autonomy" type="biddingstate" name="biddingstate" required="true">
    <rosparam command="load" file="$(find adaptive_autonomy)/config/mission.yaml"/>
  </node>

  <include file="$(find adaptive_autonomy)/launch/robots.launch">
    <arg name="n" value="$(arg agents)"/>
  </include>
  <include file="$(find adaptive_autonomy)/launch/agent.launch">
    <arg name="agent" value="BASE"/>
    <arg name="is_base" value="true"/>
  </include>

  <node if="$(eval bag != '')" pkg="rosbag" type="record" name="record"
        args="-a -O $(arg bag_path)" output="log"/>
</launch>
