# Task 1 lists child 99, which is not defined.
root: 0
tasks:
  - {id: 0, weight: 1.0, children: [1]}
  - {id: 1, weight: 1.0, children: [10, 99]}
  - {id: 10, weight: 1.0, position: [1, 1, -5]}
