# Fault scenario 4: BASE's links black out from 100 to 400 s (its modem is quiet; robots
# still hear each other).
faults:
  - {blackout: BASE, from: 100, to: 400}
