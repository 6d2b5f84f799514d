# Fault scenario 2: robot2 is lost at 100 s and robot3 at 200 s.
faults:
  - {lose: robot2, at: 100}
  - {lose: robot3, at: 200}
