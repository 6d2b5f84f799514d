# Field timing: every timeout of the faithful stack that assumes the thesis's channel, scaled to an
# acoustic modem's TDMA cycle (mode:=config/options/field_timing.yaml; the improved preset with the
# same timing: config/options/field_timing_improved.yaml). docs/missions.md#field-timing says why.
#
# The cycle: config/channels/micromodem.yaml gives every agent, BASE included, one 30 s slot in turn
# (5 s of it guard), so with 4 AUVs + BASE one TDMA cycle C = 5 x 30 s = 150 s. A neighbour is then
# heard once per C at best, and each of the thesis's timeouts, set for messages every 1-2 s, would
# expire between two slots of one sender. Each value below is a whole number of cycles; the thesis's
# value is in brackets. With other agent counts scale by (agents + 1) x 30 s / 150 s.
#
# trust (config/trust.yaml)
external_contact_timeout: 300.0   # [5 s = 2.5 trust periods of 2 s] 2 C: trust only agents whose
                                  # table came in one of the last two slots (one lost slot tolerated)
RewardExpiration: 450.0           # [30 s, 6 x the contact timeout] 3 C: rewards of a sender's last
                                  # 2-3 slots count, so trust does not swing to whoever sent last
# mypagerank (config/trust.yaml)
table_timeout: 450.0              # [10 s, 2 x the contact timeout] 3 C: a sender's table is forgotten
                                  # after two missed slots, later than the contact timeout as in the thesis
# statemessagemanagement (config/state_sync.yaml)
stamps_timeout: 300.0             # [5 s, the thesis's contact timeout] 2 C, the contact timeout above
relay_threshold: 150.0            # [2 s = 2 state periods] 1 C: every copy a neighbour holds is up to a
                                  # cycle old by the slot order alone; relay only what it missed
                                  # for a whole cycle, so relays do not fill the slot
# biddingstate (config/mission.yaml): one auction round = bidding + auction phase
bid_period: 150.0                 # [15 s, a Test 2 link's ~13 s queue] 1 C: every robot's slot falls in
                                  # the bidding phase, so every bid can reach the auctioneers
auction_period: 30.0              # [5 s] one slot: the decisions go out in the next agents' slots
# authority (config/mission.yaml; recovery:=true only)
owner_timeout: 600.0              # [90 s, above the 67 s silence of a live Test 4 owner] 4 C: an owner
                                  # is lost after missing three of its slots, relays included
contact_window: 300.0             # [45 s] 2 C: in contact while another agent's state is this fresh
contact_settle: 150.0             # [30 s] 1 C of unbroken contact before any release
