# Field scale on the thesis's Test 2 channel and the modem channel (config/channels/micromodem.yaml, TDMA):
# the default mission x1, x10 and x50 (python3 -m task_allocation.mission --scale, horizontal
# distances only), AUV speed 0.5 (config/simulator.yaml) and 1.5 m/s (auv_speed:=), faithful and
# improved mode, 4 AUVs + BASE. Thesis conclusion 2: tasks too close, robots too fast for the market.
# Each point's time limit is 5 x the makespan of the centralised plan of its mission and speed
# (python3 -m analysis.central_plan MISSION --agents 4 --speed V, in brackets); a unit test
# recomputes them (test/unit/swarm_runtime/test_field_scale_sweep.py). Long runs record lighter:
# /channel/stats every 10 s and /diagnostics every 60 s (docs/missions.md#long-runs-record-lighter).
# At x1 the faithful mode's release alone takes 8 rounds of 20 s (one waypoint per meta-task per
# round), so a 214 s limit (x1, 1.5 m/s) leaves it almost no time to finish (seed 0: 21 of 24
# reached BASE by 214 s; improved: verified at 165.2 s).
# rosrun adaptive_autonomy sweep field_scale out:=results/field_scale [seeds:=0-4] [points:=...]
# The *_timing points run the improved mode with the timing profile scaled to the TDMA cycle
# (config/options/field_timing_improved.yaml) on the modem channel only; field_* points run the
# 1 km survey (config/missions/field.yaml) there.
description: field scale on the Test 2 and modem channels, default mission x1/x10/x50, AUV speed 0.5/1.5 m/s, faithful and improved (4 AUVs), and the 1 km survey
tests: [test2, micromodem]
tables:
  - {kind: field_scale, out: table.md}   # analysis/field_scale.py: OUT/table.md and table.png
seeds: 0-4
defaults:
  agents: 4
  set: {/globalsync/stats_period: 10.0, /scenario/diagnostics/period: 60.0}
points:
  x1_v05_faithful: {mission: config/missions/default.yaml, auv_speed: 0.5, mode: faithful, time_limit: 640}   # [128.0 s]
  x1_v05_improved: {mission: config/missions/default.yaml, auv_speed: 0.5, mode: improved, time_limit: 640}   # [128.0 s]
  x1_v15_faithful: {mission: config/missions/default.yaml, auv_speed: 1.5, mode: faithful, time_limit: 214}   # [42.7 s]
  x1_v15_improved: {mission: config/missions/default.yaml, auv_speed: 1.5, mode: improved, time_limit: 214}   # [42.7 s]
  x10_v05_faithful: {mission: config/missions/default_x10.yaml, auv_speed: 0.5, mode: faithful, time_limit: 5904}   # [1180.7 s]
  x10_v05_improved: {mission: config/missions/default_x10.yaml, auv_speed: 0.5, mode: improved, time_limit: 5904}   # [1180.7 s]
  x10_v15_faithful: {mission: config/missions/default_x10.yaml, auv_speed: 1.5, mode: faithful, time_limit: 1968}   # [393.6 s]
  x10_v15_improved: {mission: config/missions/default_x10.yaml, auv_speed: 1.5, mode: improved, time_limit: 1968}   # [393.6 s]
  x50_v05_faithful: {mission: config/missions/default_x50.yaml, auv_speed: 0.5, mode: faithful, time_limit: 29672}   # [5934.4 s]
  x50_v05_improved: {mission: config/missions/default_x50.yaml, auv_speed: 0.5, mode: improved, time_limit: 29672}   # [5934.4 s]
  x50_v15_faithful: {mission: config/missions/default_x50.yaml, auv_speed: 1.5, mode: faithful, time_limit: 9891}   # [1978.1 s]
  x50_v15_improved: {mission: config/missions/default_x50.yaml, auv_speed: 1.5, mode: improved, time_limit: 9891}   # [1978.1 s]
  x10_v05_improved_timing: {tests: [micromodem], mission: config/missions/default_x10.yaml, auv_speed: 0.5, mode: config/options/field_timing_improved.yaml, time_limit: 5904}   # [1180.7 s]
  x10_v15_improved_timing: {tests: [micromodem], mission: config/missions/default_x10.yaml, auv_speed: 1.5, mode: config/options/field_timing_improved.yaml, time_limit: 1968}   # [393.6 s]
  x50_v05_improved_timing: {tests: [micromodem], mission: config/missions/default_x50.yaml, auv_speed: 0.5, mode: config/options/field_timing_improved.yaml, time_limit: 29672}   # [5934.4 s]
  x50_v15_improved_timing: {tests: [micromodem], mission: config/missions/default_x50.yaml, auv_speed: 1.5, mode: config/options/field_timing_improved.yaml, time_limit: 9891}   # [1978.1 s]
  field_v15_improved: {tests: [micromodem], mission: config/missions/field.yaml, auv_speed: 1.5, mode: improved, time_limit: 6093}   # [1218.6 s]
  field_v15_improved_timing: {tests: [micromodem], mission: config/missions/field.yaml, auv_speed: 1.5, mode: config/options/field_timing_improved.yaml, time_limit: 6093}   # [1218.6 s]
