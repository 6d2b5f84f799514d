# For the example mission (config/missions/example.yaml; docs/experiment.md explains each line):
# BASE hears nothing for half a minute, then robot3 drops out for 40 s and comes back.
faults:
  - {blackout: BASE, from: 20, to: 50}      # every link of BASE carries nothing from 20 s to 50 s
  - {lose: robot3, at: 40, until: 80}       # robot3 stops and its modem is dead from 40 s to 80 s
  - {loss: 0.3, from: 0, to: 120}           # 30 % extra loss on every link for the first two minutes
