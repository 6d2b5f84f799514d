# CBBA consensus message (Choi, Brunet & How 2009; task_allocation.cbba): the sender's winning
# bid y and winner z of every task it knows, the tasks it knows completed, and its timestamps s.
string sender
time stamp
uint32[] tasks
float32[] bids
# '' = no winner
string[] winners
# completed tasks, a subset of tasks (their winner completed them)
uint32[] done
string[] agents
time[] times
