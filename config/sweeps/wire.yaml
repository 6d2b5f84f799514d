# make wire: the wire-format tables (docs/wire.md) on Test 2, default mission, 3 AUVs + BASE,
# batch, each run ended at 600 s sim: the packet sizes of both codecs with and without
# authentication (the first seed), ros vs compact + auth, how often rounding changes a decision
# (from the exact ros bags), the intruder with auth off and on, and each selfish strategy of
# robot2 (thesis 9.5.1) against the same seed without it, with and without each bound.
# -> OUT/<point>/test2/seed<N>/ (bags kept: the tables read them), OUT/tables.md and
# OUT/packets.json (analysis/wire_table.py; make reproduce's summary.md takes the packet sizes).
# Format: docs/sweeps.md.
description: Wire format, authentication, intruder and selfish agents (make wire, docs/wire.md).
tests: [test2]
seeds: 0-9
keep_bags: true
tables:
  - {kind: wire, out: tables.md}
defaults:
  time_limit: 600
  codec: compact
  auth: true
points:
  wire/ros: {codec: ros, auth: false}
  # the packet table's other two wires: its first seed only (seeds:= on the command line runs them all)
  wire/ros_auth: {codec: ros, auth: true, seeds: 0}
  wire/compact: {auth: false, seeds: 0}
  wire/compact_auth: {}
  intruder/auth_off: {faults: config/faults/intruder.yaml, auth: false}
  intruder/auth_on: {faults: config/faults/intruder.yaml}
  # each bound without a selfish agent (the faithful one is wire/compact_auth)
  base/recv: {mode: config/options/receiver_authority.yaml}
  base/trustcap: {set: {/globalsync/trust_cap: 0.5}}
  base/bidcap: {set: {/globalsync/bid_cap: true}}
  base/improved: {mode: improved}
  base/improved_bidcap: {mode: improved, set: {/globalsync/bid_cap: true}}
  selfish/claim/faithful: {faults: config/faults/selfish_claim.yaml}
  selfish/claim/recv: {faults: config/faults/selfish_claim.yaml, mode: config/options/receiver_authority.yaml}
  selfish/inflate/faithful: {faults: config/faults/selfish_inflate.yaml}
  selfish/inflate/bidcap: {faults: config/faults/selfish_inflate.yaml, set: {/globalsync/bid_cap: true}}
  selfish/reciprocity/faithful: {faults: config/faults/selfish_reciprocity.yaml}
  selfish/reciprocity/trustcap: {faults: config/faults/selfish_reciprocity.yaml, set: {/globalsync/trust_cap: 0.5}}
  selfish/preempt/faithful: {faults: config/faults/selfish_preempt.yaml}
  selfish/withhold/faithful: {faults: config/faults/selfish_withhold.yaml}
  selfish/preempt_spare/faithful: {faults: config/faults/selfish_preempt_spare.yaml}
  selfish/inflate/improved: {faults: config/faults/selfish_inflate.yaml, mode: improved}
  selfish/inflate/improved_bidcap: {faults: config/faults/selfish_inflate.yaml, mode: improved, set: {/globalsync/bid_cap: true}}
