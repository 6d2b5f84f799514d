# Task 1 has children (a meta-task) and a position.
root: 0
tasks:
  - {id: 0, weight: 1.0, children: [1]}
  - {id: 1, weight: 1.0, children: [10], position: [0, 0, -5]}
  - {id: 10, weight: 1.0, position: [1, 1, -5]}
