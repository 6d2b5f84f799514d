# Example mission, written from scratch in docs/missions.md: a survey line worth twice as much as
# an inspection, 7 waypoints within 16 m of BASE at 5-8 m depth (Test 1: about two minutes).
# Effective values (Definition 1): survey 10-13 -> 2.0; inspection 20 -> 1.5, 21, 22 -> 1.0.
name: example
root: 0
tasks:
  - {id: 0, weight: 1.0, children: [1, 2]}               # the mission: root meta-task
  - {id: 1, weight: 2.0, children: [10, 11, 12, 13]}     # survey line (meta-task)
  - {id: 2, weight: 1.0, children: [20, 21, 22]}         # inspection (meta-task)
  - {id: 10, weight: 1.0, position: [-12.0, 8.0, -5.0]}  # waypoints: one AUV each
  - {id: 11, weight: 1.0, position: [-4.0, 8.0, -5.0]}
  - {id: 12, weight: 1.0, position: [4.0, 8.0, -5.0]}
  - {id: 13, weight: 1.0, position: [12.0, 8.0, -5.0]}
  - {id: 20, weight: 1.5, position: [6.0, -10.0, -8.0]}  # the most valuable inspection point
  - {id: 21, weight: 1.0, position: [-6.0, -10.0, -8.0]}
  - {id: 22, weight: 1.0, parent: 2, position: [0.0, -14.0, -8.0]}  # parent: optional, checked
