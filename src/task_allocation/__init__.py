"""task_allocation: task tree, greedy planning, bids, auction, authority and execution logic.
Plain Python; the ROS wrappers live in nodes/."""
