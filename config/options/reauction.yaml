# issue 13: the preset as it was before re-auction was switched off (re-auction on, thesis B.2.6).
arbitration: bid
bid_rule: makespan
award: self_claim
release_per_round: 0
task_rate: 2.0
bid_period: 4.0
auction_period: 1.0
contact_fade: 10.0
