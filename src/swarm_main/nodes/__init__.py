"""Node classes (one per node executable, see swarm_runtime.node_table); no ROS imports."""
