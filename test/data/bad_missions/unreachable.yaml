# Task 7 is defined but no task lists it as a child.
root: 0
tasks:
  - {id: 0, weight: 1.0, children: [10]}
  - {id: 10, weight: 1.0, position: [1, 1, -5]}
  - {id: 7, weight: 1.0, position: [2, 1, -5]}
