# make reproduce: the thesis's Tests 1-4 over seeds on the batch runtime, then the claims'
# verdicts (analysis/multiseed.py) in OUT/summary.md and summary.json. Format: docs/sweeps.md.
description: Tests 1-4 over seeds against the thesis (make reproduce).
tests: [test1, test2, test3, test4]
seeds: 0-19
layout: "{test}/seeds"          # results/<test>/seeds/seed<N>/, as summarise_seeds reads them
summary: claims
figures: false                  # seed 0's figures per test (summary.md links them); figures:=true: every seed's
defaults:
  agents: 3
  mission: config/missions/default.yaml
  time_limit: 3000
points:
  default: {}
