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
Energy-aware (config/energy.yaml ~energy_aware, needs ~energy_model; off = the thesis): subscribes
  energy (std_msgs/Float32, Wh left, from the vehicle simulator); bids only for tasks it can do and
  still come back to /base_position with ~energy_reserve Wh, with the energy margin in the bid
  (task_allocation.bidding); when what is left falls to the way home plus the reserve it comes
  home: publishes home (std_msgs/Bool, latched, true) for execution and the vehicle simulator, and
  releases its unfinished tasks (suggestion, adaptive_autonomy/TaskStatus "released", to the
  authority check; each one also on energy_released, std_msgs/Int32, the task id). Its own
  prediction is off by ~energy_estimate_error (a factor). With ~recharge_power > 0 it rejoins once
  charged to ~rejoin_charge percent at home (within ~home_radius).
"""
import math

from nav_msgs.msg import Odometry
from std_msgs.msg import Bool, Float32, Int32, String

from adaptive_autonomy.msg import Bid, Conflict, Task, TaskStatus
from adaptive_autonomy.srv import Cost, CostResponse
from swarm_runtime.convert import point
from swarm_main.world import energy
from task_allocation.convert import bid_msg, receive_task, status_msg, status_record
from swarm_runtime.nodeutil import DropCounter
from task_allocation.auction import Bid as BidRecord
from swarm_runtime.options import option
from swarm_runtime.params import ParamError
from task_allocation.bidding import BID_RULES, Bidder
from task_allocation.status import RELEASED, StatusRecord
from task_allocation.tasking import BIDDING, parse_bidding_state


class Bidding(object):
    def __init__(self, ctx):
        self.ctx = ctx
        self.agent = ctx.raw_param('agent_name')
        speed = ctx.param('~bid_speed', low=0.0, low_open=True)
        self.core = Bidder(self.agent, ctx.param('~min_distance', low=0.0, low_open=True),
                           ctx.param('~max_tasks', kind=int, low=1),
                           option(ctx, 'bid_rule', kind=str, choices=BID_RULES),
                           option(ctx, 'claim_hold', low=0.0), speed, **self.energy_options(ctx, speed))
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
        self.released = set()
        if self.core.energy is not None:
            self.home_pub = ctx.publisher('home', Bool, queue_size=1, latch=True)
            self.suggestion_pub = ctx.publisher('suggestion', TaskStatus, queue_size=100)
            self.released_pub = ctx.publisher('energy_released', Int32, queue_size=20)
            ctx.subscribe('energy', Float32, self.on_energy, queue_size=1)

    @staticmethod
    def energy_options(ctx, speed):
        # checked with the option off too: a bad value fails at start-up either way
        aware, on = option(ctx, 'energy_aware', kind=bool), option(ctx, 'energy_model', kind=bool)
        model = energy.model_from_params(ctx, option)
        budget = energy.Budget(model, speed, option(ctx, 'energy_reserve', low=0.0),
                               option(ctx, 'energy_estimate_error', low=0.0, low_open=True))
        rejoin = option(ctx, 'rejoin_charge', low=0.0, high=100.0) / 100.0 * model.capacity
        recharge = option(ctx, 'recharge_power', low=0.0)
        home_radius = option(ctx, 'home_radius', low=0.0)
        if not aware:
            return {}
        if not on:
            raise ParamError('parameter ~energy_aware: true needs ~energy_model true')
        return {'energy': budget, 'base': ctx.raw_param('/base_position'), 'home_radius': home_radius,
                'rejoin': rejoin if recharge > 0.0 else float('inf')}

    def on_energy(self, msg):
        if not math.isfinite(msg.data) or msg.data < 0.0:
            return self.drops.drop('bad energy')
        self.core.on_energy(msg.data * energy.WH)
        if self.position is None:
            return
        now = self.ctx.now()
        if self.core.update_home(self.position):
            self.ctx.loginfo('energy: sim %.1f s: %s %s with %.2f Wh left', now, self.agent,
                             'coming home' if self.core.homing else 'rejoins', msg.data)
            self.home_pub.publish(Bool(data=self.core.homing))
            self.released = set()
        for task in self.core.to_release():
            if task not in self.released:
                self.released.add(task)
                self.ctx.loginfo('energy: sim %.1f s: %s releases task %d', now, self.agent, task)
                self.released_pub.publish(Int32(data=task))
            self.suggestion_pub.publish(status_msg(StatusRecord(task, RELEASED, self.agent, self.agent, 0.0, 0.0,
                                                                now)))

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
