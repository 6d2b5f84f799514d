# Selfish agent (thesis 9.5.1): robot2 claims authority 1.0 in every decision it makes
# (swarm_main.world.adversary; the other strategies: inflate, reciprocity, withhold).
faults:
  - {selfish: robot2, strategy: claim, from: 0}
