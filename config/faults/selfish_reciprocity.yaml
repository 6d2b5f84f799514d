# Selfish agents (thesis 9.5.1 (c)): robot2 and robot3 each give half of their trust to the
# other (colluders; swarm_main.world.adversary).
faults:
  - {selfish: robot2, strategy: reciprocity, from: 0, colluder: robot3}
  - {selfish: robot3, strategy: reciprocity, from: 0, colluder: robot2}
