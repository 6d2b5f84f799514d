# trust, trusttimespagerank and mypagerank defaults (thesis 7.3, B.3).
RewardExpiration: 30.0          # s: a trust reward counts for this long (B.3.2)
external_contact_timeout: 5.0   # s: trust only agents we exchanged trust packets with lately
contact_fade: 0.0               # s: 0 = thesis (trust drops to 0 after the timeout); > 0:
                                # trust then fades linearly to 0 over this long (continuous)
battery_reward: 0.0             # 0 = off (thesis); > 0: each robot earns this x battery/100 per
                                # trust period from its states' battery level (pagerank_trust.battery)
base_trust: 1.0                 # constant trust every agent gives BASE (7.3.2)
trust_rate: 0.5                 # Hz sim: TrustTable published (thesis: 0.5 Hz, 120 bps)
damping: 0.85                   # PageRank d
pagerank_rate: 1.0              # Hz sim: MyPagerank recomputed and published
table_timeout: 10.0            # s: forget a sender's trust table after this (0 = never); a frozen table of an
                                # agent out of range would keep injecting its old PageRank and the
                                # ranks would no longer sum to 1
max_entries: 256                # longest IdValArray accepted from another agent (64 stopped trust above 63 AUVs)
