"""Node classes (one per node executable, see swarm_main.node_registry); no ROS imports."""
