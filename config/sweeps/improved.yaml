# make improved: the faithful mode, each improved-mode option alone and the `mode:=improved`
# preset on Tests 1-4; owner liveness with a lost robot (Test 2) and batteries that run flat
# (Test 1) -> OUT/<config>/<test>/seed<N>/ and OUT/table.md (analysis/improved_table.py).
# Format: docs/sweeps.md.
description: Improved mode against the faithful mode, Tests 1-4 (make improved).
tests: [test1, test2, test3, test4]
seeds: 0-19
tables:
  - {kind: improved, out: table.md}
defaults:
  agents: 3
  time_limit: 3000
points:
  faithful: {mode: faithful}
  arbitration: {mode: config/options/arbitration.yaml}
  trust: {mode: config/options/trust.yaml}
  release: {mode: config/options/release.yaml}
  seed: {mode: config/options/seed.yaml}
  autonomy: {mode: config/options/autonomy.yaml}
  battery: {mode: config/options/battery.yaml}
  reauction: {mode: config/options/reauction.yaml}
  improved: {mode: improved}
  faithful_recovery: {tests: [test2], recovery: true, faults: config/faults/lose_robot2.yaml}
  improved_recovery: {tests: [test2], recovery: true, faults: config/faults/lose_robot2.yaml, mode: improved}
  lowbatt_faithful: {tests: [test1], mode: faithful, set: {/vehicle_simulator/battery_drain_per_metre: 1.0}}
  lowbatt_battery: {tests: [test1], mode: config/options/battery.yaml, set: {/vehicle_simulator/battery_drain_per_metre: 1.0}}
