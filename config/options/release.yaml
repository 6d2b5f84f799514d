# Improved mode, option 3 alone: release every task at once, makespan (insertion) bids, each robot
# claims one task per round, rounds of 4 + 1 s, tasks sent at 2 Hz (arbitration stays the thesis's).
bid_rule: makespan
award: self_claim
release_per_round: 0
task_rate: 2.0
bid_period: 4.0
auction_period: 1.0
