# CBBA with the thesis's release rounds (mode:=config/options/cbba_rounds.yaml): as cbba.yaml, but
# each meta-task releases one simple task per 20 s round (config/mission.yaml); the released tasks
# join the bundles as they arrive.
allocation: cbba
task_rate: 2.0
rebroadcast_rate: 2.0
