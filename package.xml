<?xml version="1.0"?>
<package format="3">
  <name>adaptive_autonomy</name>
  <version>0.1.0</version>
  <description>
    Decentralised mission management for a swarm of AUVs over a slow, lossy acoustic channel:
    state synchronisation, trust rewards, distributed PageRank authority, auction-based task
    allocation and a simulated acoustic channel, after the thesis
    "Adaptive autonomy with unreliable communication".
  </description>
  <maintainer email="maintainers@adaptive-autonomy.org">adaptive_autonomy maintainers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <buildtool_depend condition="$ROS_PYTHON_VERSION == 3">python3-setuptools</buildtool_depend>

  <build_depend>message_generation</build_depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <build_export_depend>message_runtime</build_export_depend>
  <exec_depend>message_runtime</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>rviz</exec_depend>   <!-- the live view and replay (issue 15); Mesa GL: libgl1-mesa-dri -->
  <exec_depend condition="$ROS_PYTHON_VERSION == 3">python3-numpy</exec_depend>
  <exec_depend condition="$ROS_PYTHON_VERSION == 3">python3-matplotlib</exec_depend>
  <exec_depend condition="$ROS_PYTHON_VERSION == 3">python3-yaml</exec_depend>

  <test_depend>rostest</test_depend>
  <test_depend>xvfb</test_depend>   <!-- the RViz screenshot test -->
  <test_depend condition="$ROS_PYTHON_VERSION == 3">python3-pytest</test_depend>
  <test_depend condition="$ROS_PYTHON_VERSION == 3">python3-networkx</test_depend>
  <test_depend condition="$ROS_PYTHON_VERSION == 3">python3-scipy</test_depend>
</package>
