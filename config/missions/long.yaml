# Long mission where energy binds (docs/energy.md): 16 waypoints out to ~85 m from BASE, depth 5 m,
# in four meta-tasks (one per quadrant). At the thesis's 0.5 m/s a robot needs ~170 s to reach the
# farthest waypoint; with the energy model (config/energy.yaml, 23.75 W at 0.5 m/s) a mission of
# ~1500 s costs each robot ~10 Wh, so start charges of ~1 % of a 1 kWh pack bind (config/sweeps/energy.yaml).
name: long
root: 0
tasks:
  - {id: 0, weight: 1.0, children: [1, 2, 3, 4]}
  - {id: 1, weight: 1.0, children: [10, 11, 12, 13]}
  - {id: 2, weight: 1.0, children: [20, 21, 22, 23]}
  - {id: 3, weight: 1.0, children: [30, 31, 32, 33]}
  - {id: 4, weight: 1.0, children: [40, 41, 42, 43]}
  - {id: 10, weight: 1.0, position: [20.0, 15.0, -5.0]}
  - {id: 11, weight: 1.0, position: [45.0, 30.0, -5.0]}
  - {id: 12, weight: 1.0, position: [70.0, 20.0, -5.0]}
  - {id: 13, weight: 1.0, position: [60.0, 55.0, -5.0]}
  - {id: 20, weight: 1.0, position: [-25.0, 10.0, -5.0]}
  - {id: 21, weight: 1.0, position: [-50.0, 35.0, -5.0]}
  - {id: 22, weight: 1.0, position: [-75.0, 15.0, -5.0]}
  - {id: 23, weight: 1.0, position: [-40.0, 70.0, -5.0]}
  - {id: 30, weight: 1.0, position: [-15.0, -25.0, -5.0]}
  - {id: 31, weight: 1.0, position: [-40.0, -50.0, -5.0]}
  - {id: 32, weight: 1.0, position: [-65.0, -35.0, -5.0]}
  - {id: 33, weight: 1.0, position: [-20.0, -80.0, -5.0]}
  - {id: 40, weight: 1.0, position: [25.0, -20.0, -5.0]}
  - {id: 41, weight: 1.0, position: [50.0, -45.0, -5.0]}
  - {id: 42, weight: 1.0, position: [80.0, -30.0, -5.0]}
  - {id: 43, weight: 1.0, position: [35.0, -75.0, -5.0]}
