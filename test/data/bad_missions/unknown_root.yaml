# The root 5 is not one of the tasks.
root: 5
tasks:
  - {id: 0, weight: 1.0, children: [10]}
  - {id: 10, weight: 1.0, position: [1, 1, -5]}
