# Task 10 names parent 42, which is not defined.
root: 0
tasks:
  - {id: 0, weight: 1.0, children: [1]}
  - {id: 1, weight: 1.0, children: [10]}
  - {id: 10, weight: 1.0, parent: 42, position: [1, 1, -5]}
