# Selfish agent (thesis 9.5.1 (a)): robot2 spends half its state frames relaying the others'
# newest states to take their trust rewards (swarm_main.world.adversary).
faults:
  - {selfish: robot2, strategy: preempt, from: 0}
