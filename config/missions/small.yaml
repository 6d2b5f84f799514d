# Small mission for quick tests: 4 waypoints within 15 m of the origin, depth 5 m.
# Format: see src/task_allocation/mission.py. Effective values: 10, 11 -> 2.0; 20, 21 -> 1.0.
name: small
root: 0
tasks:
  - {id: 0, weight: 1.0, children: [1, 2]}
  - {id: 1, weight: 2.0, children: [10, 11]}
  - {id: 2, weight: 1.0, children: [20, 21]}
  - {id: 10, weight: 1.0, position: [8.0, 0.0, -5.0]}
  - {id: 11, weight: 1.0, position: [12.0, 6.0, -5.0]}
  - {id: 20, weight: 1.0, position: [-6.0, 8.0, -5.0]}
  - {id: 21, weight: 1.0, position: [0.0, -10.0, -5.0]}
