# Scenario-wide parameters, loaded at the root namespace by launch/scenario.launch.
base_name: BASE                 # the human operator's agent
base_position: [0.0, 0.0, 0.0]  # m, odom frame; BASE does not move
robot_prefix: robot             # robots are robot1..robotN
