"""auction (thesis 7.5, B.2.6), every agent: collects bids, assigns, relays, re-auctions.

Every bid, local and received, goes into the auction book (task_allocation.auctioneer). At the
start of each round's auction phase every task on this agent's market that got bids in the round
goes to the highest bid (ties: the bidder whose name sorts first), and the assignment is sent as a
suggestion to the authority check. Bids that can still win are relayed on out/bid, at most
~relay_rate per second on average (each gap jittered by +-~send_jitter, task_allocation.jitter).
A received bid for a task this agent owns that exceeds its CostToSell puts the task back on the
market (a "released" suggestion to the authority check).

Subscribes: bid (adaptive_autonomy/Bid, this robot's bidding), in/bid (Bid from other agents;
  bad ones and bids of unknown robots dropped and counted; bids for tasks this agent does not
  know yet are ignored), task, in/task (adaptive_autonomy/Task), taskstatus
  (adaptive_autonomy/TaskStatus, accepted by this agent's authority check), /Biddingstate
Publishes:  suggestion (adaptive_autonomy/TaskStatus: "assigned" owner = winner, bid = winning
  bid; or "released" owner = this agent), out/bid (Bid, relayed)
Uses:       CostToSell (adaptive_autonomy/Cost) of this agent's bidding (robots; BASE owns no task)
Parameters (config/mission.yaml): ~relay_rate (Hz sim), ~send_jitter (0..1), ~max_outbox,
  ~max_tasks, ~service_timeout (wall s), ~award (per_task = thesis, one_per_bidder, self_claim,
  base_sequential), ~claim_contact (s, 0 = off; with > 0 also subscribes in/TrustTable: a robot
  that has not heard every robot that long claims nothing), ~reauction (bool, true = thesis),
  ~seed_plan (s, 0 = off; > 0: BASE also subscribes states (adaptive_autonomy/StateRelay) and
  pre-assigns its market while every robot's state is that fresh, and every auction decides a
  task only after it has been on its market that long, or ~seed_wait s if > 0; auctioneer.py), with ~bid_rule and
  ~bid_speed giving the seeds' bids; mode:=improved may override these;
  agent_name, /scenario/seed
"""
import functools

from std_msgs.msg import String

from adaptive_autonomy.msg import Bid, IdValArray, StateRelay, Task, TaskStatus
from adaptive_autonomy.srv import Cost
from task_allocation.convert import bid_msg, bid_record, receive_task, status_msg, status_record
from swarm_runtime import checks
from swarm_runtime.nodeutil import DropCounter, agent_set, jitter_key
from swarm_runtime.contract import ServiceUnavailable
from task_allocation.auction import check_bid, should_reauction
from swarm_runtime.options import option
from task_allocation import routing
from task_allocation.auctioneer import AWARDS, Auctioneer
from task_allocation.bidding import BID_RULES
from task_allocation.jitter import Jitter
from task_allocation.status import ASSIGNED, RELEASED, StatusRecord
from task_allocation.tasking import AUCTION, parse_bidding_state


class Auction(object):
    def __init__(self, ctx):
        self.ctx = ctx
        self.agent = ctx.raw_param('agent_name')
        base, robots, _ = agent_set(ctx)
        self.bidders = set(robots)
        self.core = Auctioneer(self.agent, ctx.param('~max_outbox', kind=int, low=1),
                               ctx.param('~max_tasks', kind=int, low=1),
                               option(ctx, 'award', kind=str, choices=AWARDS), base,
                               option(ctx, 'claim_contact', low=0.0), robots,
                               option(ctx, 'seed_plan', low=0.0),
                               option(ctx, 'seed_wait', low=0.0))
        # Seeds carry the bid their robot would make for its route, so they compare with claims.
        bid_rule = option(ctx, 'bid_rule', kind=str, choices=BID_RULES)
        speed = ctx.param('~bid_speed', low=0.0, low_open=True)
        self.seed_bid = (lambda length, now: routing.finish_bid(length, now, speed)) \
            if bid_rule == 'finish_time' else (lambda length, now: -length)
        if self.core.seed_plan > 0.0 and self.agent == base:
            ctx.subscribe('states', StateRelay, self.on_state, queue_size=len(robots) * 2 + 2)
        # Option: false = no re-auction; a task given back after a conflict's bids
        # were compared would be counted against the new owner (8.4), and self_claim rounds
        # already balance the load.
        self.reauction = option(ctx, 'reauction', kind=bool)
        if self.core.claim_contact > 0.0:
            ctx.subscribe('in/TrustTable', IdValArray, self.on_trust_packet, queue_size=20)
        self.drops = DropCounter(ctx)
        self.round = 0
        self.cost_to_sell = ctx.service_proxy('CostToSell', Cost,
                                              ctx.param('~service_timeout', low=0.0, low_open=True))
        self.suggestion_pub = ctx.publisher('suggestion', TaskStatus, queue_size=100)
        self.relay_pub = ctx.publisher('out/bid', Bid, queue_size=10)
        is_base = self.agent == base
        ctx.subscribe('bid', Bid, functools.partial(self.on_bid, True), queue_size=100, required=not is_base)
        ctx.subscribe('in/bid', Bid, functools.partial(self.on_bid, False), queue_size=100)
        ctx.subscribe('task', Task, self.on_task, queue_size=50, required=is_base)
        ctx.subscribe('in/task', Task, self.on_task, queue_size=50)
        ctx.subscribe('taskstatus', TaskStatus, self.on_status, queue_size=100)
        ctx.subscribe('/Biddingstate', String, self.on_bidding_state, queue_size=5)
        self.jitter = Jitter(1.0 / ctx.param('~relay_rate', low=0.0, low_open=True),
                             ctx.param('~send_jitter', low=0.0, high=1.0, high_open=True),
                             jitter_key(ctx, self.agent, 'auction'))
        self.schedule_relay()

    def on_task(self, msg):
        receive_task(self.core.tasking, self.drops, msg)

    def on_status(self, msg):
        self.core.on_status(status_record(msg))

    def on_bid(self, local, msg):
        try:
            bid = bid_record(msg)
        except (ValueError, TypeError, AttributeError):
            return self.drops.drop('malformed bid')
        ok, reason = check_bid(bid)
        if not ok:
            return self.drops.drop('bid: ' + reason)
        if bid.bidder not in self.bidders:
            return self.drops.drop('bid from an unknown robot')
        if not self.core.tasking.is_known(bid.task):
            return      # not on this agent's market (yet); deciding or relaying needs the task
        self.core.on_bid(bid)
        if not local and self.reauction and self.core.reauction_query(bid):
            self.check_reauction(bid)

    def check_reauction(self, bid):
        try:
            cost = self.cost_to_sell(bid.task).cost
        except ServiceUnavailable as err:
            self.ctx.logwarn_throttle(10.0, 'auction: CostToSell unavailable (%s)' % err)
            return
        if should_reauction(True, bid.value, cost):
            self.ctx.loginfo('auction: re-auction of task %d: %s bids %.4f > CostToSell %.4f',
                             bid.task, bid.bidder, bid.value, cost)
            self.suggestion_pub.publish(status_msg(StatusRecord(bid.task, RELEASED, self.agent, self.agent,
                                                                0.0, 0.0, self.ctx.now())))

    def on_state(self, msg):
        stamp = msg.stamp.to_sec()
        pos = (msg.pos.x, msg.pos.y, msg.pos.z)
        if msg.id not in self.bidders or not all(checks.is_finite(v) for v in pos + (stamp,)):
            return self.drops.drop('bad state')
        self.core.robot_state(msg.id, pos, stamp)

    def on_trust_packet(self, msg):
        if msg.id in self.bidders:
            self.core.heard(msg.id, self.ctx.now())

    def on_bidding_state(self, msg):
        try:
            phase, round_number = parse_bidding_state(msg.data)
        except ValueError:
            return self.drops.drop('bad /Biddingstate')
        self.round = round_number
        if phase != AUCTION:
            return
        now = self.ctx.now()
        for task, bid in self.core.decide(round_number, now).items():
            self.suggestion_pub.publish(status_msg(StatusRecord(task, ASSIGNED, self.agent, bid.bidder,
                                                                0.0, bid.value, now)))
        seeds = self.core.seed(now, self.seed_bid)
        for task, (robot, value) in sorted(seeds.items()):
            self.suggestion_pub.publish(status_msg(StatusRecord(task, ASSIGNED, self.agent, robot, 0.0, value, now)))
        if seeds:
            self.ctx.loginfo('auction: sim %.1f s: seeded %s', now,
                             ', '.join('%d->%s' % (t, r) for t, (r, _) in sorted(seeds.items())))

    def schedule_relay(self):
        self.ctx.timer(self.jitter.next_delay(), self.on_relay, oneshot=True)

    def on_relay(self, _now):
        self.schedule_relay()
        bid = self.core.next_relay(self.round)
        if bid is not None:
            self.relay_pub.publish(bid_msg(bid))
