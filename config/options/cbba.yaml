# CBBA (Choi, Brunet & How 2009) as the allocator (mode:=config/options/cbba.yaml): one cbba node per
# agent replaces bidding, auction and authority; every task released at round 0 and sent at 2 Hz,
# completions re-sent at 2 Hz (as the improved preset). Defaults of the cbba node: config/cbba.yaml.
allocation: cbba
release_per_round: 0
task_rate: 2.0
rebroadcast_rate: 2.0
