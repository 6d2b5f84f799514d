# Not the thesis: a tie in authority goes to the higher bid, then to the decider whose name sorts
# first, the same on every agent (task_allocation/authority.py). The thesis's strict rule keeps
# the standing decision, which can split the tables for ever (Test 4 seed 2, task 205).
equal_authority: bid
