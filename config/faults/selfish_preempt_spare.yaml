# Selfish agent (thesis 9.5.1 (a)+(b), the thesis's own second strategy): robot2 pre-empts the
# others' states as in selfish_preempt.yaml, but skips agents whose latest trust table gives it
# at least their mean trust (swarm_main.world.adversary).
faults:
  - {selfish: robot2, strategy: preempt, from: 0, spare: true}
