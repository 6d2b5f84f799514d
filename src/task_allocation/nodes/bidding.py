"""bidding (thesis 7.5, 7.6.1, B.2.5), robots only: plan, bids, CostToSell and the challenge.

Keeps the task tree and market as this robot knows them (task_allocation.bidding.Bidder). In each
round's bidding phase it bids once on every task on the market: plan utility with the task minus
plan utility without it (positive bids only); after the authority check took a task away from it
(a conflict it lost) it makes exactly one challenge bid for that task. It orders its assigned
tasks greedily (7.6.1) and publishes the first one as its plan.

Subscribes: task, in/task (adaptive_autonomy/Task; bad messages dropped and counted),
  taskstatus (adaptive_autonomy/TaskStatus: decisions, completions and releases accepted by this
  agent's authority check), conflict (adaptive_autonomy/Conflict, from the authority check),
  odom (nav_msgs/Odometry), /Biddingstate (std_msgs/String)
Publishes:  bid (adaptive_autonomy/Bid, this robot's own bids), plan (std_msgs/Int32, first task
  of the plan, -1 none), plan_utility, task_utility (std_msgs/Float32: the plan's utility, the
  first task's utility, 0 with no plan), at ~plan_rate and at once when the plan changes
Services:   CostToSell (adaptive_autonomy/Cost: plan utility lost if the task is removed)
Parameters (config/mission.yaml): ~min_distance (m, > 0), ~plan_rate (Hz sim), ~max_tasks,
  ~bid_rule (utility = thesis, makespan = insertion bids, finish_time = insertion bids as finish
  times), ~claim_hold (s, 0 = thesis); mode:=improved may override both; ~bid_speed (m/s, the
  speed finish_time assumes); agent_name
"""
from nav_msgs.msg import Odometry
from std_msgs.msg import Float32, Int32, String

from adaptive_autonomy.msg import Bid, Conflict, Task, TaskStatus
from adaptive_autonomy.srv import Cost, CostResponse
from swarm_runtime.convert import point
from task_allocation.convert import bid_msg, receive_task, status_record
from swarm_runtime.nodeutil import DropCounter
from task_allocation.auction import Bid as BidRecord
from swarm_runtime.options import option
from task_allocation.bidding import BID_RULES, Bidder
from task_allocation.tasking import BIDDING, parse_bidding_state


class Bidding(object):
    def __init__(self, ctx):
        self.ctx = ctx
        self.agent = ctx.raw_param('agent_name')
        self.core = Bidder(self.agent, ctx.param('~min_distance', low=0.0, low_open=True),
                           ctx.param('~max_tasks', kind=int, low=1),
                           option(ctx, 'bid_rule', kind=str, choices=BID_RULES),
                           option(ctx, 'claim_hold', low=0.0),
                           ctx.param('~bid_speed', low=0.0, low_open=True))
        self.drops = DropCounter(ctx)
        self.position = None
        self.phase = None
        self.last_plan = None
        self.bid_pub = ctx.publisher('bid', Bid, queue_size=100)
        self.plan_pub = ctx.publisher('plan', Int32, queue_size=1)
        self.plan_utility_pub = ctx.publisher('plan_utility', Float32, queue_size=1)
        self.task_utility_pub = ctx.publisher('task_utility', Float32, queue_size=1)
        ctx.service('CostToSell', Cost, self.on_cost_to_sell)
        # task: only taskfeed (BASE) publishes it, so a robot's is never connected.
        ctx.subscribe('task', Task, self.on_task, queue_size=50, required=False)
        ctx.subscribe('in/task', Task, self.on_task, queue_size=50)
        ctx.subscribe('taskstatus', TaskStatus, self.on_status, queue_size=100)
        ctx.subscribe('conflict', Conflict, self.on_conflict, queue_size=20)
        ctx.subscribe('odom', Odometry, self.on_odom, queue_size=1)
        ctx.subscribe('/Biddingstate', String, self.on_bidding_state, queue_size=5)
        ctx.timer(1.0 / ctx.param('~plan_rate', low=0.0, low_open=True), self.on_timer)

    def on_task(self, msg):
        receive_task(self.core.tasking, self.drops, msg)

    def on_status(self, msg):
        self.core.on_status(status_record(msg))
        self.publish_plan(force=False)

    def on_conflict(self, msg):
        self.core.on_conflict(msg.task, msg.winner_owner, msg.loser_owner)

    def on_odom(self, msg):
        self.position = point(msg.pose.pose.position)

    def on_bidding_state(self, msg):
        try:
            self.phase = parse_bidding_state(msg.data)
        except ValueError:
            return self.drops.drop('bad /Biddingstate')
        self.place_bids()

    def on_timer(self, _now):
        self.place_bids()        # tasks that reached the market during the bidding phase
        self.publish_plan(force=True)

    def place_bids(self):
        if self.phase is None or self.phase[0] != BIDDING or self.position is None:
            return
        now = self.ctx.now()
        for task, value in self.core.bids(self.phase[1], self.position, now):
            self.bid_pub.publish(bid_msg(BidRecord(task, self.agent, value, self.phase[1], now)))

    def publish_plan(self, force):
        if self.position is None:
            return
        order, utility, utilities = self.core.plan(self.position, self.ctx.now())
        first = order[0] if order else -1
        if not force and first == self.last_plan:
            return
        self.last_plan = first
        self.plan_pub.publish(Int32(data=first))
        self.plan_utility_pub.publish(Float32(data=utility))
        self.task_utility_pub.publish(Float32(data=utilities[first] if order else 0.0))

    def on_cost_to_sell(self, req):
        if self.position is None:
            return CostResponse(cost=0.0)
        return CostResponse(cost=self.core.cost_to_sell(req.id, self.position, self.ctx.now()))
