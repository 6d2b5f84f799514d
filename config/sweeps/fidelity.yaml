# make fidelity: Tests 1-4 under each queue discipline of the channel (config/channel.yaml
# queue_discipline, max_queue) -> OUT/<discipline>/<test>/seeds/seed<N>/, the claims' verdicts of
# each discipline (analysis/multiseed.py: OUT/<discipline>/summary.md, summary.json) and
# OUT/table.md (analysis/fidelity.py). Format: docs/sweeps.md; what it shows: docs/fidelity.md.
description: Tests 1-4 under each queue discipline of the channel (make fidelity).
tests: [test1, test2, test3, test4]
seeds: 0-19
layout: "{point}/{test}/seeds"  # as analysis/multiseed.py reads a discipline's folder
tables:
  - {kind: fidelity, out: table.md}
defaults:
  agents: 3
  mission: config/missions/default.yaml
  time_limit: 3000
points:
  drop_newest: {set: {/globalsync/queue_discipline: drop_newest}}
  # Test 1's channel is unlimited at every distance: nothing ever waits in a queue, so its runs
  # are the same under every discipline (identical bags); it runs under the first one only and
  # the table reads it from there for the others.
  drop_oldest: {tests: [test2, test3, test4], set: {/globalsync/queue_discipline: drop_oldest}}
  unbounded: {tests: [test2, test3, test4], set: {/globalsync/max_queue: 0}}
  per_topic: {tests: [test2, test3, test4], set: {/globalsync/queue_discipline: per_topic}}
