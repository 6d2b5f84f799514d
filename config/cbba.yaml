# CBBA (Choi, Brunet & How 2009) defaults: the cbba node, which runs in place of bidding, auction
# and authority when allocation is cbba (config/options/cbba.yaml, cbba_rounds.yaml; mission.yaml
# allocation). task_allocation/cbba.py says how bundles, scores and consensus work.
allocation: thesis      # read when the scenario is built (swarm_runtime.node_table.allocation): thesis =
                        # bidding, auction and authority; cbba = one cbba node per agent instead. A
                        # mode file sets it (config/options/cbba.yaml); the batch runtime only
score: discounted       # discounted: the paper's time-discounted reward, value x discount ** t,
                        # t = sim s of arrival along the path at `speed`; utility: the thesis's
                        # plan utility (effective value / travel distance). Either way a bid is
                        # capped at the bundle's previous bid (diminishing marginal gains)
discount: 0.99          # per s of arrival time (0.99: a task reached 100 s later is worth 0.37 x)
speed: 0.5              # m/s the arrival times assume (config/simulator.yaml max_speed; auv_speed:= sets both)
bundle_limit: 0         # most tasks in a bundle; 0 = no limit
settle: 2.0             # s without a new task before a bundle is built (tasks arrive one by one)
consensus_period: 1.0   # s: a consensus message at most this often, when something changed
heartbeat: 10.0         # s: a consensus message at least this often (the channel is lossy)
