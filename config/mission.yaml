# Task-allocation defaults (thesis 7.4-7.6, 8, B.2): taskfeed, biddingstate, bidding, auction,
# authority, execution, swarmfollow and monitor each load this file and read their own keys.
# Rates are in Hz of sim time. Channel budget (Test 2: 1 kbit/s per link, which the state and
# trust traffic nearly fills on its own): a Task is ~70 B, a Bid ~30 B, a TaskStatus ~52 B.

# --- every task-allocation node: at start-up, wait (wall s) until each subscription whose
# publisher is part of the scenario is connected, re-subscribing if needed (task_allocation.wiring)
wiring_timeout: 120.0

# --- biddingstate: one auction round = bidding phase + auction phase (B.2.4). Slow on purpose
# (thesis 9.3): a Test 2 link queues ~13 s of traffic, and bids must arrive before the auction.
bid_period: 15.0        # s
auction_period: 5.0     # s
start: 0.0              # s: round 0 starts here

# --- taskfeed (BASE) and monitor (BASE)
area: [[-100.0, -100.0, -50.0], [100.0, 100.0, 0.0]]   # m, [min corner, max corner], mission.DEFAULT_AREA
release_per_round: 1    # simple tasks each meta-task releases per round; 0 = all at the first round
task_rate: 0.5          # Task messages per second on out/task: new ones first, then round-robin
send_jitter: 0.5        # taskfeed, auction, authority: each gap between sends on the channel is
                        # 1/rate x uniform(1 - j, 1 + j), so senders do not lock in phase

# --- bidding (robots)
min_distance: 0.1       # m: distance floor of task utility (planning.DEFAULT_MIN_DISTANCE)
plan_rate: 1.0          # plan, plan_utility, task_utility republished; late market tasks bid on
max_tasks: 4096         # most tasks an agent keeps from Task / TaskStatus messages

# --- auction (every agent)
relay_rate: 2.0         # bids relayed per second on out/bid at most
max_outbox: 50          # bids waiting to be relayed; the oldest goes when full
service_timeout: 2.0    # wall s to wait for the CostToSell service

# --- authority (every agent)
rebroadcast_rate: 0.5   # TaskStatus records re-sent per second on out/taskstatus
recent_count: 3         # every second re-send: one of the 3 tasks that changed last (0 = off)
allow_self_refresh: true  # a decider may refresh its own decision (authority.DecisionTable)

# --- execution (robots)
tolerance: 1.0          # m: a task is completed this close to its position
execution_rate: 2.0     # arrival checks; destination and executing republished

# --- swarmfollow (robots)
follow_distance: 5.0    # m: preset distance to every other agent (within Test 2's 7 m full rate)
follow_gain: 0.01       # force = gain * (d - follow_distance)^3 per neighbour
follow_max_step: 5.0    # m: longest goal step per update
follow_range: .inf      # m: neighbours farther than this are ignored
follow_base: true       # BASE is a member of the swarm too
follow_max_z: -1.0      # m: goals stay at least 1 m below the surface
follow_rate: 1.0        # goal updates while idle

# --- monitor (BASE)
progress_period: 30.0   # s: progress line in the log
linger: 1.0             # s: after the verdict, before exiting (lets a recorder store it)
exit_on_verdict: true   # end the scenario at the verdict (false: stay up, for rostest)
