# Task 10 has an infinite weight.
root: 0
tasks:
  - {id: 0, weight: 1.0, children: [10]}
  - {id: 10, weight: .inf, position: [1, 1, -5]}
