# make faults: Tests 1 and 4, no fault and the four fault files of config/faults/, faithful vs
# recovery (owner liveness) -> OUT/<test>/<scenario>/<mode>/seed<N>/ and OUT/faults.md, faults.json
# (analysis/faults_table.py reads the bags: keep_bags). Format: docs/sweeps.md.
description: Faults and recovery (owner liveness) on Tests 1 and 4 (make faults).
tests: [test1, test4]
seeds: 0-19
layout: "{test}/{point}"
keep_bags: true
tables:
  - {kind: faults, out: faults.md, options: {time_limit: 1500, lost_limit: 800}}
defaults:
  agents: 3
  time_limit: 1500
points:
  none/faithful: {recovery: false}
  none/recovery: {recovery: true}
  # The thesis's lost robot keeps its tasks for ever: those faithful runs only end at the limit,
  # and about twice the slowest no-fault mission saves most of the table's CPU.
  lose_robot2/faithful: {recovery: false, faults: config/faults/lose_robot2.yaml, time_limit: 800}
  lose_robot2/recovery: {recovery: true, faults: config/faults/lose_robot2.yaml}
  lose_robot2_robot3/faithful: {recovery: false, faults: config/faults/lose_robot2_robot3.yaml, time_limit: 800}
  lose_robot2_robot3/recovery: {recovery: true, faults: config/faults/lose_robot2_robot3.yaml}
  blackout_all/faithful: {recovery: false, faults: config/faults/blackout_all.yaml}
  blackout_all/recovery: {recovery: true, faults: config/faults/blackout_all.yaml}
  blackout_base/faithful: {recovery: false, faults: config/faults/blackout_base.yaml}
  blackout_base/recovery: {recovery: true, faults: config/faults/blackout_base.yaml}
