# Default mission (thesis 8): a large set of waypoints, each needing one AUV.
# Format: see src/task_allocation/mission.py. Units: metres, world frame, z up (surface z = 0).
# Validated against the default area x, y in [-100, 100], z in [-50, 0].
#
# Layout: robots start near (0, 0, -5) a few metres apart; BASE sits at (0, 0, 0).
# Waypoints cover roughly 60 m x 60 m ([-30, 30] x [-30, 30]) at depth z = -5:
#   inner ring       (meta 1, weight 1.0): 8 waypoints 10 m from the origin, inside the 7..20 m
#                    band where Test 2/3 bandwidth falls from full to zero;
#   north-east field (meta 2, weight 2.0): 8 waypoints 25..42 m out, beyond the 20 m Test 2 range;
#   south-west field (meta 3, weight 1.5): 8 waypoints 25..42 m out on the opposite side, so
#                    robots working both fields are 50..85 m apart (Test 4: 0 bps at 100 m).
# Effective value (Definition 1) = waypoint weight x meta weight x root weight:
#   inner ring 1.0, north-east 2.0, south-west 1.5.
name: default
root: 0
tasks:
  - {id: 0, weight: 1.0, children: [1, 2, 3]}
  - {id: 1, weight: 1.0, children: [100, 101, 102, 103, 104, 105, 106, 107]}
  - {id: 2, weight: 2.0, children: [200, 201, 202, 203, 204, 205, 206, 207]}
  - {id: 3, weight: 1.5, children: [300, 301, 302, 303, 304, 305, 306, 307]}

  # inner ring, radius 10 m, every 45 degrees
  - {id: 100, weight: 1.0, position: [10.0, 0.0, -5.0]}
  - {id: 101, weight: 1.0, position: [7.1, 7.1, -5.0]}
  - {id: 102, weight: 1.0, position: [0.0, 10.0, -5.0]}
  - {id: 103, weight: 1.0, position: [-7.1, 7.1, -5.0]}
  - {id: 104, weight: 1.0, position: [-10.0, 0.0, -5.0]}
  - {id: 105, weight: 1.0, position: [-7.1, -7.1, -5.0]}
  - {id: 106, weight: 1.0, position: [0.0, -10.0, -5.0]}
  - {id: 107, weight: 1.0, position: [7.1, -7.1, -5.0]}

  # north-east field, 4 x 2 grid, 6 m / 8 m spacing
  - {id: 200, weight: 1.0, position: [12.0, 22.0, -5.0]}
  - {id: 201, weight: 1.0, position: [18.0, 22.0, -5.0]}
  - {id: 202, weight: 1.0, position: [24.0, 22.0, -5.0]}
  - {id: 203, weight: 1.0, position: [30.0, 22.0, -5.0]}
  - {id: 204, weight: 1.0, position: [12.0, 30.0, -5.0]}
  - {id: 205, weight: 1.0, position: [18.0, 30.0, -5.0]}
  - {id: 206, weight: 1.0, position: [24.0, 30.0, -5.0]}
  - {id: 207, weight: 1.0, position: [30.0, 30.0, -5.0]}

  # south-west field, mirror of the north-east field
  - {id: 300, weight: 1.0, position: [-12.0, -22.0, -5.0]}
  - {id: 301, weight: 1.0, position: [-18.0, -22.0, -5.0]}
  - {id: 302, weight: 1.0, position: [-24.0, -22.0, -5.0]}
  - {id: 303, weight: 1.0, position: [-30.0, -22.0, -5.0]}
  - {id: 304, weight: 1.0, position: [-12.0, -30.0, -5.0]}
  - {id: 305, weight: 1.0, position: [-18.0, -30.0, -5.0]}
  - {id: 306, weight: 1.0, position: [-24.0, -30.0, -5.0]}
  - {id: 307, weight: 1.0, position: [-30.0, -30.0, -5.0]}
