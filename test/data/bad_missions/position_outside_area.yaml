# Task 10 is at x = 150 m, outside the default area (x in [-100, 100]).
root: 0
tasks:
  - {id: 0, weight: 1.0, children: [10]}
  - {id: 10, weight: 1.0, position: [150, 0, -5]}
