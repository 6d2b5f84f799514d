# Task 10 is defined twice.
root: 0
tasks:
  - {id: 0, weight: 1.0, children: [10]}
  - {id: 10, weight: 1.0, position: [1, 1, -5]}
  - {id: 10, weight: 2.0, position: [2, 1, -5]}
