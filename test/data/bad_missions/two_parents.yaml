# Task 10 is listed as a child of both 1 and 2 (a tree has one parent per task).
root: 0
tasks:
  - {id: 0, weight: 1.0, children: [1, 2]}
  - {id: 1, weight: 1.0, children: [10]}
  - {id: 2, weight: 1.0, children: [10]}
  - {id: 10, weight: 1.0, position: [1, 1, -5]}
