# The mode:=improved preset (config/improved.yaml) with the energy model on (config/energy.yaml,
# docs/energy.md): batteries in J, a robot at 0 stops and goes silent; allocation ignores energy.
arbitration: bid
bid_rule: finish_time
award: self_claim
release_per_round: 0
task_rate: 2.0
rebroadcast_rate: 2.0
bid_period: 4.0
auction_period: 1.0
contact_fade: 10.0
seed_plan: 30.0
seed_wait: 120.0
reauction: false
energy_model: true
