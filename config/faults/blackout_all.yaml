# Fault scenario 3: a 60 s blackout of every link from 150 s.
faults:
  - {blackout: all, from: 150, to: 210}
