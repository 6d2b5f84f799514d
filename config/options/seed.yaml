# Improved mode, option 4 (BASE pre-assignment, 9.3) on top of option 3, which it needs (route bids,
# self_claim, all tasks released): while BASE hears every robot (states <= 10 s old) it allocates
# its market by central min-max insertion; robots claim a task only after 10 s on their market.
# Bids are finish times so that a seed and a robot's later claim compare. Arbitration stays the thesis's.
bid_rule: finish_time
award: self_claim
seed_plan: 10.0
release_per_round: 0
task_rate: 2.0
bid_period: 4.0
auction_period: 1.0
