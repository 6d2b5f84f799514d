"""swarm_main: the acoustic channel model, vehicle kinematics, simulated clock, state
synchronisation and swarm-follow. Plain Python; the ROS wrappers live in nodes/."""
