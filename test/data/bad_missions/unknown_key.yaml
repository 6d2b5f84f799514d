# Task 10 misspells position.
root: 0
tasks:
  - {id: 0, weight: 1.0, children: [10]}
  - {id: 10, weight: 1.0, postion: [1, 1, -5]}
