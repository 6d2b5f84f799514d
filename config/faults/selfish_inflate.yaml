# Selfish agent (thesis 9.5.1 (e)): robot2 multiplies its bids by 3 (swarm_main.world.adversary).
faults:
  - {selfish: robot2, strategy: inflate, from: 0}
