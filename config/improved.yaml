# The `mode:=improved` preset (the fixes the thesis's conclusions 9-10 call for).
# scenario.launch loads this file into /scenario/improved; each key overrides the option of the
# same name that a node reads from config/mission.yaml or trust.yaml (swarm_runtime.options.option).
# Keys not listed keep their faithful value. Measured choice: see docs/improved.md.
arbitration: bid            # authority: same total order on every agent, best bid first (not PageRank)
bid_rule: finish_time       # bidding: bid = -(time own route would end with the task inserted), min-max;
                            # finish times, unlike route lengths, compare across bid times (report3_13)
award: self_claim          # auction: each robot claims at most one task per round for itself (CBBA-like)
release_per_round: 0        # taskfeed: release every simple task at the first round
task_rate: 2.0              # taskfeed: Task messages per second (24 tasks reach the swarm sooner)
rebroadcast_rate: 2.0       # authority: TaskStatus re-sends per second (thesis 0.5): BASE's seeds and the
                            # completions reach robots sooner over Test 4's lossy, saturated links
bid_period: 4.0             # biddingstate: s, bidding phase of a round
auction_period: 1.0         # biddingstate: s, auction phase of a round
contact_fade: 10.0          # trust: s, trust fades to 0 over this long after the contact timeout
seed_plan: 30.0             # auction: BASE pre-assigns its market (central min-max insertion) while it holds
                            # a state <= 30 s old of every robot (everyone in contact)
seed_wait: 120.0            # auction: robots claim a task only after 120 s on their market, so the seed
                            # normally reaches them first (Test 4: up to ~100 s over lossy, saturated links)
reauction: false            # auction: no re-auction; most wrong winners left (8.4 counting) were tasks
                            # re-auctioned after a conflict, and self_claim rounds balance the load
