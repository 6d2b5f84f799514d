# Task 10 has no children, so it is a simple task, but it has no position.
root: 0
tasks:
  - {id: 0, weight: 1.0, children: [10]}
  - {id: 10, weight: 1.0}
