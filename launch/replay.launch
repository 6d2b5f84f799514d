<launch>
  <!-- Replays a recorded bag (run_scenario bag:=..., make run, or the batch runner) into the
       live view: rosbag play publishes the bag's own clock (its clock option) and its topics, the
       visualizer draws them (it works from recorded topics only), RViz shows them. The
       last picture stays when the bag ends; closing RViz ends the replay.
       roslaunch adaptive_autonomy replay.launch bag:=results/test2/run.bag -->
  <arg name="bag" doc="the bag to play (a path relative to the current directory, or absolute)"/>
  <arg name="rate" default="1" doc="playback speed factor (rosbag play -r)"/>
  <arg name="rviz" default="true" doc="false: no RViz window (the markers are still published)"/>
  <arg name="bag_path" value="$(eval bag if bag.startswith('/') else env('PWD') + '/' + bag)"/>

  <param name="/use_sim_time" value="true"/>
  <rosparam command="load" file="$(find adaptive_autonomy)/config/scenario.yaml"/>

  <!-- A live bag also holds the run's /clock (and /view/markers with view:=true); replay_play plays every other topic, so the
       player's own clock is the only clock. -->
  <node pkg="adaptive_autonomy" type="replay_play" name="play" output="screen"
        args="$(arg bag_path) -r $(arg rate)"/>

  <node pkg="adaptive_autonomy" type="visualizer" name="visualizer" required="true">
    <rosparam command="load" file="$(find adaptive_autonomy)/config/visualizer.yaml"/>
  </node>
  <include if="$(arg rviz)" file="$(find adaptive_autonomy)/launch/view.launch"/>
</launch>
