# Field mission: a 1 km x 1 km survey for the field-scale experiment (thesis conclusion 2: tasks
# were placed too close and robots moved too fast for the market to keep up). Format:
# docs/missions.md. Units: metres, world frame, z up (surface z = 0).
#
# Layout: BASE (command central, a surface buoy or ship) at the centre (0, 0, 0) (base_position,
# config/scenario.yaml); the robots start beside it near (0, 0, -5) (config/simulator.yaml).
#   survey grid (meta 1, weight 2.0): 36 waypoints on a 200 m grid, x, y in {-500, -300, ..., 500},
#     at 20 m depth, in four blocks of 9 (meta 11-14), each a lawnmower from the corner nearest
#     BASE outward; the north-east block (12) weighs 1.5, the others 1.0;
#   inspection (meta 2, weight 1.0): contacts to identify (meta 21, weight 2.0) and moorings to
#     check (meta 22, weight 1.0), 2 waypoints each at 30 m depth, between the grid points.
# Waypoints are 141-200 m apart (nearest pairs), up to 707 m from BASE.
# Effective value (Definition 1) = product of the weights up to the root: north-east 3.0, other
#   survey blocks 2.0, contacts 2.0, moorings 1.0.
# The area (its own, replacing config/mission.yaml's 200 m x 200 m default) has a 50 m margin.
name: field
area: [[-550.0, -550.0, -100.0], [550.0, 550.0, 0.0]]
root: 0
tasks:
  - {id: 0, weight: 1.0, children: [1, 2]}                # the mission: root meta-task
  - {id: 1, weight: 2.0, children: [11, 12, 13, 14]}      # survey grid (meta-task)
  - {id: 2, weight: 1.0, children: [21, 22]}              # inspection (meta-task)
  - {id: 11, weight: 1.0, children: [110, 111, 112, 113, 114, 115, 116, 117, 118]}  # north-west block
  - {id: 12, weight: 1.5, children: [120, 121, 122, 123, 124, 125, 126, 127, 128]}  # north-east block
  - {id: 13, weight: 1.0, children: [130, 131, 132, 133, 134, 135, 136, 137, 138]}  # south-west block
  - {id: 14, weight: 1.0, children: [140, 141, 142, 143, 144, 145, 146, 147, 148]}  # south-east block
  - {id: 21, weight: 2.0, children: [210, 211]}           # contacts to identify
  - {id: 22, weight: 1.0, children: [220, 221]}           # moorings to check
  - {id: 110, weight: 1.0, position: [-100.0, 100.0, -20.0]}
  - {id: 111, weight: 1.0, position: [-300.0, 100.0, -20.0]}
  - {id: 112, weight: 1.0, position: [-500.0, 100.0, -20.0]}
  - {id: 113, weight: 1.0, position: [-500.0, 300.0, -20.0]}
  - {id: 114, weight: 1.0, position: [-300.0, 300.0, -20.0]}
  - {id: 115, weight: 1.0, position: [-100.0, 300.0, -20.0]}
  - {id: 116, weight: 1.0, position: [-100.0, 500.0, -20.0]}
  - {id: 117, weight: 1.0, position: [-300.0, 500.0, -20.0]}
  - {id: 118, weight: 1.0, position: [-500.0, 500.0, -20.0]}
  - {id: 120, weight: 1.0, position: [100.0, 100.0, -20.0]}
  - {id: 121, weight: 1.0, position: [300.0, 100.0, -20.0]}
  - {id: 122, weight: 1.0, position: [500.0, 100.0, -20.0]}
  - {id: 123, weight: 1.0, position: [500.0, 300.0, -20.0]}
  - {id: 124, weight: 1.0, position: [300.0, 300.0, -20.0]}
  - {id: 125, weight: 1.0, position: [100.0, 300.0, -20.0]}
  - {id: 126, weight: 1.0, position: [100.0, 500.0, -20.0]}
  - {id: 127, weight: 1.0, position: [300.0, 500.0, -20.0]}
  - {id: 128, weight: 1.0, position: [500.0, 500.0, -20.0]}
  - {id: 130, weight: 1.0, position: [-100.0, -100.0, -20.0]}
  - {id: 131, weight: 1.0, position: [-300.0, -100.0, -20.0]}
  - {id: 132, weight: 1.0, position: [-500.0, -100.0, -20.0]}
  - {id: 133, weight: 1.0, position: [-500.0, -300.0, -20.0]}
  - {id: 134, weight: 1.0, position: [-300.0, -300.0, -20.0]}
  - {id: 135, weight: 1.0, position: [-100.0, -300.0, -20.0]}
  - {id: 136, weight: 1.0, position: [-100.0, -500.0, -20.0]}
  - {id: 137, weight: 1.0, position: [-300.0, -500.0, -20.0]}
  - {id: 138, weight: 1.0, position: [-500.0, -500.0, -20.0]}
  - {id: 140, weight: 1.0, position: [100.0, -100.0, -20.0]}
  - {id: 141, weight: 1.0, position: [300.0, -100.0, -20.0]}
  - {id: 142, weight: 1.0, position: [500.0, -100.0, -20.0]}
  - {id: 143, weight: 1.0, position: [500.0, -300.0, -20.0]}
  - {id: 144, weight: 1.0, position: [300.0, -300.0, -20.0]}
  - {id: 145, weight: 1.0, position: [100.0, -300.0, -20.0]}
  - {id: 146, weight: 1.0, position: [100.0, -500.0, -20.0]}
  - {id: 147, weight: 1.0, position: [300.0, -500.0, -20.0]}
  - {id: 148, weight: 1.0, position: [500.0, -500.0, -20.0]}
  - {id: 210, weight: 1.0, position: [-200.0, 400.0, -30.0]}   # contacts
  - {id: 211, weight: 1.0, position: [400.0, -200.0, -30.0]}
  - {id: 220, weight: 1.0, position: [200.0, 200.0, -30.0]}    # moorings
  - {id: 221, weight: 1.0, position: [-400.0, -400.0, -30.0]}
