# Every fault kind once (swarm_main.world.faults documents them).
faults:
  - {lose: robot2, at: 100}                           # from 100 s robot2 stops and its modem is dead
  - {lose: robot3, at: 120, until: 300}               # robot3 is lost from 120 s and comes back at 300 s
  - {blackout: [robot1, BASE], from: 200, to: 260}    # that link, both directions, carries nothing
  - {blackout: BASE, from: 400, to: 430}              # every link of BASE
  - {blackout: all, from: 150, to: 210}               # every link
  - {loss: 0.5, from: 300, to: 400}                   # extra loss probability on every link
  - {loss: 0.9, from: 300, to: 400, link: [robot1, robot3]}  # ... or on one link
