# make sensitivity: one parameter at a time on Tests 2 and 4 (analysis/multiseed.py SWEEP_DEFAULTS
# names the parameters) -> OUT/<name>=<value>/<test>/seed<N>/ and ../sensitivity.md. Format: docs/sweeps.md.
description: One parameter at a time on Tests 2 and 4 (make sensitivity).
tests: [test2, test4]
seeds: 0-4
tables:
  - {kind: sensitivity, out: ../sensitivity.md}
defaults:
  agents: 3
  mission: config/missions/default.yaml
  time_limit: 3000
points:
  default: {}
  reward_k=0.6:
    set: {"/*/statemessagemanagement/reward_k": 0.6}
  reward_k=0.9:
    set: {"/*/statemessagemanagement/reward_k": 0.9}
  relay_threshold=1.0:
    set: {"/*/statemessagemanagement/relay_threshold": 1.0}
  relay_threshold=5.0:
    set: {"/*/statemessagemanagement/relay_threshold": 5.0}
  max_queue=5:
    set: {"/globalsync/max_queue": 5}
  max_queue=80:
    set: {"/globalsync/max_queue": 80}
  max_loss=0.2:
    set: {"/globalsync/max_loss": 0.2}
  max_loss=0.8:
    set: {"/globalsync/max_loss": 0.8}
  bid_period=5.0:
    set: {"/biddingstate/bid_period": 5.0}
  bid_period=30.0:
    set: {"/biddingstate/bid_period": 30.0}
  state_rate=0.5:
    set: {"/*/localstatemessage/state_rate": 0.5, "/*/statemessagemanagement/send_rate": 0.5}
  state_rate=2.0:
    set: {"/*/localstatemessage/state_rate": 2.0, "/*/statemessagemanagement/send_rate": 2.0}
