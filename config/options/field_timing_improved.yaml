# The improved preset (config/improved.yaml) with field timing (config/options/field_timing.yaml):
# every key of both, the field timing winning where both set one (bid_period, auction_period), and
# the preset's own timeouts scaled to the same TDMA cycle C = 150 s (4 AUVs + BASE, 30 s slots).
# A unit test checks that this file is exactly that union (test/unit/swarm_runtime/test_field_timing.py).
#
# the improved preset (config/improved.yaml), unchanged
arbitration: bid
bid_rule: finish_time
award: self_claim
release_per_round: 0
task_rate: 2.0
rebroadcast_rate: 2.0
reauction: false
# the improved preset's timeouts, scaled (its value in brackets)
contact_fade: 150.0               # [10 s] trust fades to 0 over one cycle after the contact timeout
seed_plan: 300.0                  # [30 s] BASE seeds while it holds a state <= 2 C old of every robot
seed_wait: 300.0                  # [120 s] robots claim a task after 2 C on their market: BASE's seed
                                  # needs its slot and maybe a relay's to reach them
# field timing (config/options/field_timing.yaml)
external_contact_timeout: 300.0
RewardExpiration: 450.0
table_timeout: 450.0
stamps_timeout: 300.0
relay_threshold: 150.0
bid_period: 150.0                 # [improved 4 s, thesis 15 s]
auction_period: 30.0              # [improved 1 s, thesis 5 s]
owner_timeout: 600.0
contact_window: 300.0
contact_settle: 150.0
