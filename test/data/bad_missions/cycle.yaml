# Task 2 lists 1 as a child: 1 -> 2 -> 1.
root: 0
tasks:
  - {id: 0, weight: 1.0, children: [1]}
  - {id: 1, weight: 1.0, children: [2]}
  - {id: 2, weight: 1.0, children: [1, 3]}
  - {id: 3, weight: 1.0, position: [1, 1, -5]}
