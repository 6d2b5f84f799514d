# Task id -3 is negative (ids travel in a uint32).
root: 0
tasks:
  - {id: -3, weight: 1.0, position: [1, 1, -5]}
  - {id: 0, weight: 1.0, children: [10]}
  - {id: 10, weight: 1.0, position: [1, 1, -5]}
