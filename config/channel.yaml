# globalsync defaults (thesis 7.1, B.1.2). A channel file in config/channels/ overlays these.
# Relayed topics: out/<topic> of each agent goes to in/<topic> of every other agent.
topics:
  state: adaptive_autonomy/StateRelay
  statestamp: adaptive_autonomy/IdStampArray
  TrustTable: adaptive_autonomy/IdValArray
  bid: adaptive_autonomy/Bid
  taskstatus: adaptive_autonomy/TaskStatus
  task: adaptive_autonomy/Task
min_dist: .inf       # m: full rate up to here
max_dist: .inf       # m: rate falls linearly to 0 here; nothing gets through beyond
max_bps: .inf        # bit/s at or below min_dist
max_loss: 0.0        # loss probability at max_dist (0 at min_dist, linear between)
max_queue: 20        # messages waiting per link; a full queue drops new ones (0 = unbounded)
seed: 0              # loss draws; the same seed drops the same packets
fixed_positions: {}  # agents without odometry other than BASE (which is at /base_position)
tick: 0.05           # sim s between channel updates (bounded below by the clock step)
stats_period: 1.0    # sim s between /channel/stats messages
