"""cbba (Choi, Brunet & How 2009; allocation: cbba only), every agent: CBBA in place of bidding, auction and authority.

Runs task_allocation.cbba.Cbba: robots rebuild their bundle (phase 1) and exchange consensus
messages (winning bids y, winners z, completed tasks, timestamps s) on out/consensus, resolved by
the paper's receiver rules (phase 2). BASE takes part in consensus and bids for nothing. The
first task of a robot's path is its plan. Bundles are built once no new task has arrived for
~settle s (tasks released later, by round or by an operator's branch, join the next build).
Scores are computed from one anchor, the robot's position and time at its first build, along its
path (the tasks it completed stay at its start), so that a bid does not change while it drives.

Every change of this robot's bundle goes out as a TaskStatus ("assigned" when a task enters it,
"released" when it leaves it, bid = the CBBA bid, authority 0), and every completion, its own or
learnt (from in/taskstatus or a consensus message), is published on taskstatus and sent on at
once on out/taskstatus, and re-sent round-robin one about every 1/~rebroadcast_rate s, so that
the monitor at BASE and the analysis read the same records as with the thesis's authority.

Subscribes: task, in/task (adaptive_autonomy/Task; bad ones dropped and counted), in/consensus
  (adaptive_autonomy/Consensus: malformed ones dropped and counted by reason), in/taskstatus
  (adaptive_autonomy/TaskStatus: completions; bad ones dropped), completed (TaskStatus from the
  local execution, robots), odom (nav_msgs/Odometry, robots)
Publishes:  plan (std_msgs/Int32, robots: the first task of the path, -1 none; on change and at
  1 Hz), out/consensus (adaptive_autonomy/Consensus: when something changed, at most every
  ~consensus_period s, else every ~heartbeat s), taskstatus, out/taskstatus (TaskStatus)
Parameters (config/cbba.yaml, mode files may override them): ~score (discounted = the paper's
  time-discounted reward value x discount ** arrival time; utility = the thesis's plan utility),
  ~discount (per s), ~speed (m/s of the arrival times), ~bundle_limit (0 = none), ~settle (s),
  ~consensus_period, ~heartbeat (s); config/mission.yaml: ~min_distance, ~max_tasks,
  ~rebroadcast_rate, ~send_jitter; agent_name, /scenario/seed
Recovery (/scenario/recovery true): also subscribes states (adaptive_autonomy/StateRelay) and
  every ~liveness_period s resets the open tasks of each winner task_allocation.liveness finds
  lost (~owner_timeout, ~contact_window, ~contact_settle), ignoring it as a winner until heard.
"""
from nav_msgs.msg import Odometry
from std_msgs.msg import Int32

from adaptive_autonomy.msg import Consensus, StateRelay, Task, TaskStatus
from swarm_runtime import checks
from swarm_runtime.convert import point
from swarm_runtime.nodeutil import DropCounter, agent_set, jitter_key
from swarm_runtime.options import option
from swarm_runtime.params import check
from swarm_runtime.roster import agent_names
from task_allocation.cbba import ALLOCATIONS, SCORES, Cbba, Score, check_message
from task_allocation.convert import consensus_msg, consensus_record, receive_task, status_msg, status_record
from task_allocation.jitter import Jitter
from task_allocation.liveness import OwnerLiveness
from task_allocation.messages import BoundedTasking
from task_allocation.status import ASSIGNED, COMPLETED, RELEASED, StatusRecord, check_status


class CbbaNode(object):
    def __init__(self, ctx):
        self.ctx = ctx
        self.agent = ctx.raw_param('agent_name')
        base, robots = agent_names(ctx.raw_param)
        _, _, self.known = agent_set(ctx)
        self.is_base = self.agent == base
        # read so that a bad value fails here too; the node set was chosen from it (node_table)
        option(ctx, 'allocation', kind=str, choices=ALLOCATIONS)
        score = Score(option(ctx, 'score', kind=str, choices=SCORES),
                      option(ctx, 'discount', low=0.0, low_open=True, high=1.0),
                      option(ctx, 'speed', low=0.0, low_open=True),
                      ctx.param('~min_distance', low=0.0, low_open=True))
        self.core = Cbba(self.agent, [base] + robots, score, option(ctx, 'bundle_limit', kind=int, low=0),
                         bidder=not self.is_base)
        self.settle = option(ctx, 'settle', low=0.0)
        self.period = option(ctx, 'consensus_period', low=0.0, low_open=True)
        self.heartbeat = option(ctx, 'heartbeat', low=0.0, low_open=True)
        self.tasking = BoundedTasking(ctx.param('~max_tasks', kind=int, low=1))
        self.drops = DropCounter(ctx)
        self.recovery = check('/scenario/recovery', ctx.raw_param('/scenario/recovery', False), bool)
        self.jitter = Jitter(1.0 / option(ctx, 'rebroadcast_rate', low=0.0, low_open=True),
                             ctx.param('~send_jitter', low=0.0, high=1.0, high_open=True),
                             jitter_key(ctx, self.agent, 'cbba'))
        self.position = None
        self.anchor = None
        self.last_new_task = None
        self.dirty = False          # something to build from changed
        self.changed = False        # y, z or done changed since the last consensus message
        self.last_sent = None
        self.held = set()           # this robot's bundle as last announced
        self.completions = {}       # task -> StatusRecord of its completion
        self.resend = 0
        self.plan = None
        self.plan_pub = ctx.publisher('plan', Int32, queue_size=1) if not self.is_base else None
        self.consensus_pub = ctx.publisher('out/consensus', Consensus, queue_size=5)
        self.status_pub = ctx.publisher('taskstatus', TaskStatus, queue_size=100)
        self.out_pub = ctx.publisher('out/taskstatus', TaskStatus, queue_size=20)
        ctx.subscribe('task', Task, self.on_task, queue_size=50, required=self.is_base)
        ctx.subscribe('in/task', Task, self.on_task, queue_size=50)
        ctx.subscribe('in/consensus', Consensus, self.on_consensus, queue_size=20)
        ctx.subscribe('in/taskstatus', TaskStatus, self.on_status, queue_size=100)
        if not self.is_base:
            ctx.subscribe('completed', TaskStatus, self.on_completed, queue_size=20)
            ctx.subscribe('odom', Odometry, self.on_odom, queue_size=1)
        self.liveness = None
        if self.recovery:
            self.liveness = OwnerLiveness(self.agent, option(ctx, 'owner_timeout', low=0.0, low_open=True),
                                          option(ctx, 'contact_window', low=0.0, low_open=True),
                                          option(ctx, 'contact_settle', low=0.0), start=ctx.now())
            ctx.subscribe('states', StateRelay, self.on_state, queue_size=len(self.known) * 2)
            ctx.timer(ctx.param('~liveness_period', low=0.0, low_open=True), self.on_liveness)
        ctx.timer(self.period, self.on_timer)
        ctx.timer(1.0, self.on_plan_timer)
        ctx.timer(self.jitter.next_delay(), self.on_rebroadcast, oneshot=True)

    # -- inputs ------------------------------------------------------------------------------------

    def on_odom(self, msg):
        self.position = point(msg.pose.pose.position)

    def on_task(self, msg):
        new = not self.tasking.is_known(msg.id)
        receive_task(self.tasking, self.drops, msg)
        if new and self.tasking.is_known(msg.id):
            self.last_new_task = self.ctx.now()
            self.dirty = True

    def on_consensus(self, msg):
        now = self.ctx.now()
        try:
            record = consensus_record(msg)
        except (ValueError, TypeError, AttributeError) as err:
            return self.drops.drop('consensus: %s' % err)
        reason = check_message(record, self.known, now)
        if reason or record.sender == self.agent:
            return self.drops.drop('consensus: %s' % (reason or 'own message'))
        done = set(self.core.done)
        if self.core.receive(record):
            self.changed = self.dirty = True
        for task in sorted(set(self.core.done) - done):
            self.learn_completion(StatusRecord(task, COMPLETED, self.core.done[task], self.core.done[task],
                                               0.0, 0.0, now))
        self.announce(now)

    def on_status(self, msg):
        try:
            record = status_record(msg)
        except (ValueError, TypeError, AttributeError):
            return self.drops.drop('malformed taskstatus')
        ok, reason = check_status(record, self.known, orphan_release=True)
        if not ok:
            return self.drops.drop('taskstatus: ' + reason)
        if record.status == COMPLETED and record.task not in self.completions:
            self.core.complete(record.task, record.owner)
            self.changed = self.dirty = True
            self.learn_completion(record)
            self.announce(self.ctx.now())

    def on_completed(self, msg):
        now = self.ctx.now()
        self.core.complete(msg.id, self.agent)
        self.changed = True
        self.learn_completion(StatusRecord(msg.id, COMPLETED, self.agent, self.agent, 0.0, 0.0, msg.stamp.to_sec()))
        self.announce(now)
        self.build(now)

    def on_state(self, msg):
        stamp = msg.stamp.to_sec()
        if msg.id not in self.known or not checks.is_stamp(stamp):
            return self.drops.drop('bad state')
        self.liveness.heard(msg.id, stamp, self.ctx.now())
        if not self.liveness.silent(msg.id, self.ctx.now()):
            self.core.heard_again(msg.id)

    def on_liveness(self, now):
        self.liveness.update(now)
        winners = set(w for t, w in self.core.z.items() if w is not None and t not in self.core.done)
        for agent in self.liveness.lost_owners(winners, now):
            tasks = self.core.forget_winner(agent)
            if tasks:
                self.ctx.loginfo('cbba: sim %.1f s: no state of %s for %.1f s: released tasks %s', now, agent,
                                 self.liveness.age(agent, now), ', '.join(str(t) for t in tasks))
                self.changed = self.dirty = True

    # -- phases --------------------------------------------------------------------------------------

    def open_tasks(self):
        return {t: v for t, v in self.tasking.market().items() if t not in self.core.done}

    def build(self, now):
        if self.is_base or self.position is None:
            return
        if self.last_new_task is None or now - self.last_new_task < self.settle:
            return
        if self.anchor is None:
            self.anchor = (tuple(self.position), now)
            self.ctx.loginfo('cbba: %s anchor (%.3f, %.3f, %.3f) at %.3f s', self.agent, self.position[0],
                             self.position[1], self.position[2], now)
        self.dirty = False
        if self.core.build(self.anchor, self.open_tasks()):
            self.changed = True
        self.announce(now)

    def on_timer(self, now):
        if self.dirty:
            self.build(now)
        due = self.last_sent is None or now - self.last_sent >= self.heartbeat
        if (self.changed or due) and (self.core.z or self.core.s):
            self.consensus_pub.publish(consensus_msg(self.core.message(now)))
            self.last_sent, self.changed = now, False

    def announce(self, now):
        """TaskStatus for every change of this robot's bundle, and the plan."""
        if self.is_base:
            return
        bundle = set(self.core.bundle) - set(self.core.done)
        for task in sorted(bundle - self.held):
            self.publish(StatusRecord(task, ASSIGNED, self.agent, self.agent, 0.0, self.core.y[task], now))
        for task in sorted(self.held - bundle):
            if task not in self.core.done:
                self.publish(StatusRecord(task, RELEASED, self.agent, self.agent, 0.0, 0.0, now))
        self.held = bundle
        plan = self.core.next_task()
        if plan != self.plan:
            self.plan = plan
            self.plan_pub.publish(Int32(data=-1 if plan is None else plan))

    def on_plan_timer(self, _now):
        if self.plan_pub is not None:
            self.plan_pub.publish(Int32(data=-1 if self.plan is None else self.plan))

    def publish(self, record):
        msg = status_msg(record)
        self.status_pub.publish(msg)
        self.out_pub.publish(msg)

    def learn_completion(self, record):
        if record.task in self.completions:
            return
        self.completions[record.task] = record
        self.tasking.mark_completed(record.task)
        if record.owner == self.agent:
            self.ctx.loginfo('cbba: task %d completed by %s', record.task, record.owner)
        self.publish(record)

    def on_rebroadcast(self, _now):
        if self.completions:
            tasks = sorted(self.completions)
            self.resend = (self.resend + 1) % len(tasks)
            self.out_pub.publish(status_msg(self.completions[tasks[self.resend]]))
        self.ctx.timer(self.jitter.next_delay(), self.on_rebroadcast, oneshot=True)
