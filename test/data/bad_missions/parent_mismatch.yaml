# Task 11 says its parent is 1, but task 2 lists it.
root: 0
tasks:
  - {id: 0, weight: 1.0, children: [1, 2]}
  - {id: 1, weight: 1.0, children: [10]}
  - {id: 2, weight: 1.0, children: [11]}
  - {id: 10, weight: 1.0, position: [1, 1, -5]}
  - {id: 11, weight: 1.0, parent: 1, position: [2, 1, -5]}
