# No tasks key.
name: empty
root: 0
