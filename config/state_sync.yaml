# localstatemessage and statemessagemanagement defaults (thesis 7.2, 7.3.1, B.1.3, B.1.5).
state_rate: 1.0         # Hz sim: local state compiled into `state` (localstatemessage)
send_rate: 1.0          # Hz sim: one state on out/state (relayed or our own)
statestamp_rate: 0.5    # Hz sim: our timestamp list on out/statestamp
states_rate: 1.0        # Hz sim: every known state republished on `states`
states_all_up_to: 11    # agents: with more, `states` carries only the states that changed since the last
relay_threshold: 2.0    # s: relay a state when a neighbour's copy is older than ours by more
reward_k: 0.75          # K of the trust reward, 0.5 < K < 1 (7.3.1)
max_entries: 256        # longest IdStampArray accepted from another agent (64 stopped relaying above 63 AUVs)
stamps_timeout: 5.0     # s: a neighbour whose last timestamp list is older is gone (no relaying to
                        # it); the thesis is silent, 5 s is its contact timeout for trust (7.3)
