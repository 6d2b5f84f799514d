# Improved mode, option 5 (adaptive autonomy) on top of option 3, which it needs (self_claim): a robot
# that has not heard every other robot for 10 s claims no new task. Arbitration stays the thesis's.
bid_rule: makespan
award: self_claim
claim_contact: 10.0
release_per_round: 0
task_rate: 2.0
bid_period: 4.0
auction_period: 1.0
