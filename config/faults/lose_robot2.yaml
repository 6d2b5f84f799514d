# Fault scenario 1: robot2 is lost at 100 s (it stops, its modem is dead, for good).
faults:
  - {lose: robot2, at: 100}
