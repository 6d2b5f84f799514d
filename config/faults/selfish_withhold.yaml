# Selfish agent (thesis 9.5.1 (b)): robot2 does not relay states, decisions or bids of agents
# whose latest trust table gives it less than their mean trust (swarm_main.world.adversary).
faults:
  - {selfish: robot2, strategy: withhold, from: 0}
