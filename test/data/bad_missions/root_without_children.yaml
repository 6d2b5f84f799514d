# The root 0 is a simple task; a mission root must be a meta-task.
root: 0
tasks:
  - {id: 0, weight: 1.0, position: [1, 1, -5]}
