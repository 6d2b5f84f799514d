# Wire format: a transmitter outside the roster, 10 m from BASE, forging and replaying from 30 s
# (swarm_main.world.adversary). With auth:=true none of its frames should be accepted.
faults:
  - {intruder: [5.0, 5.0, -2.0], from: 30, period: 2.0, replay_delay: 20.0}
