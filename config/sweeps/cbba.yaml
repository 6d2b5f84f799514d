# make cbba: the thesis's auction (faithful), the improved preset and CBBA (every task at round 0,
# or the thesis's release rounds) on Tests 1-4 -> OUT/<config>/<test>/seed<N>/; the Makefile then
# renders OUT/table.md with analysis.improved_table --peer. Format: docs/sweeps.md.
description: CBBA side by side with the thesis's auction and the improved mode, Tests 1-4 (make cbba).
tests: [test1, test2, test3, test4]
seeds: 0-19
defaults:
  agents: 3
  time_limit: 3000
points:
  faithful: {mode: faithful}
  improved: {mode: improved}
  cbba: {mode: config/options/cbba.yaml}
  cbba_rounds: {mode: config/options/cbba_rounds.yaml}
