"""Receiver-side bounds on what a selfish roster member can claim (wire format, thesis 9.5.1). No ROS.

Authentication (swarm_main.channel.auth) proves who transmitted a frame, not that its content is honest.
These options let every receiver check a received value against what it can work out itself.
All are off by default (config/channel.yaml); globalsync applies them to each delivery, after the
frame is decoded and authenticated, as the receiver's own input filter (the nodes are unchanged).

``trust_cap`` (0 = off; selfish strategy (c), reciprocity)
    A received TrustTable may give no single agent more than this share of its total (the
    table sums to its sender's PageRank, pagerank_trust). Larger shares are cut to the cap and
    the excess is shared among the other entries in proportion to their values (water-filling),
    so the table keeps its total; a table with fewer than 1/cap entries becomes uniform. Why
    this bounds reciprocity: in PageRank an agent's rank is (1 - d)/N + d * sum_j PR_j * w_ji, so
    what a colluder C can add to S is d * PR_C * (w_CS - honest w_CS) <= d * PR_C * (cap - honest
    w_CS). An honest table in a swarm in contact is close to uniform (7.3: trust only while in
    contact, rewards per received state), about 1/3 per entry with 3 robots and BASE, so a cap of
    0.5 leaves it alone while halving the extra share a colluder can give (0.5 -> 0.17 of its
    PageRank at factor 0.5). An honest agent in contact with one peer only is capped too: the
    count ``trust_capped_honest`` says how often.
``bid_cap`` (false = off; selfish strategy (e), inflated bids)
    A received bid is cut to the most the bidder could honestly have bid, computed from what
    the receiver knows: the task's position and effective value (from the Task messages it
    received, task_allocation.tasking) and the bidder's last known position (from the states it
    received), which the bidder may have left by at most ``bid_cap_speed`` x the age of that
    state at the bid's stamp. The bound on a positive (utility, thesis 7.5) bid is
    value / max(d - r, min_distance), d = distance from the known position to the task, r = that
    movement: the task's own utility can be no more (its total travel distance is at least d - r,
    planning.greedy_plan), and adding a task lowers the others' (their travel goes through it) in
    every case we measured; ``bids_capped_honest`` counts the bids of honest agents it cut, which
    would show where that fails. A negative (makespan, improved mode) bid is minus a route that visits
    the task, so it is at most -(d - r) (triangle inequality): that bound is exact. A bid whose
    task or bidder the receiver does not know is passed unchanged and counted (``bids_unchecked``).
"""
import copy
import math

from adaptive_autonomy.msg import IdVal, IdValArray
from task_allocation.planning import DEFAULT_MIN_DISTANCE
from task_allocation.tasking import Tasking


def cap_shares(values, cap):
    """{agent: value} with no value above ``cap`` x the total, the excess shared among the others
    in proportion to their values (uniform if fewer than 1/cap entries); the total is kept."""
    total = sum(values.values())
    if not values or total <= 0.0 or cap <= 0.0:
        return dict(values)
    if len(values) * cap < 1.0:
        return {a: total / len(values) for a in values}
    shares = {a: v / total for a, v in values.items()}
    fixed = {}
    while True:
        free = {a: s for a, s in shares.items() if a not in fixed}
        room = 1.0 - sum(fixed.values())
        mass = sum(free.values())
        scaled = {a: (s * room / mass if mass > 0 else room / len(free)) for a, s in free.items()}
        over = [a for a, s in scaled.items() if s > cap + 1e-12]
        if not over:
            out = dict(fixed)
            out.update(scaled)
            return {a: out[a] * total for a in values}
        for a in over:
            fixed[a] = cap


class Bounds(object):
    """The receivers' bounds of one run. ``observe(dst, topic, msg)`` learns from every delivered
    message; ``apply(dst, topic, msg, selfish)`` returns the message the receiver uses (a capped
    copy or ``msg`` itself); ``summary()`` the counts."""

    def __init__(self, trust_cap=0.0, bid_cap=False, speed=0.5, min_distance=DEFAULT_MIN_DISTANCE):
        self.trust_cap, self.bid_cap = float(trust_cap), bool(bid_cap)
        self.speed, self.min_distance = float(speed), float(min_distance)
        self.tasks = {}    # receiver -> Tasking (what it knows of the task tree)
        self.states = {}   # (receiver, agent) -> (stamp, (x, y, z)) of its newest known state
        self.counts = {'trust_capped': 0, 'trust_capped_honest': 0, 'bids_capped': 0, 'bids_capped_honest': 0,
                       'bids_unchecked': 0}

    def __bool__(self):
        return self.trust_cap > 0.0 or self.bid_cap

    def observe(self, dst, topic, msg):
        if not self.bid_cap:
            return
        if topic == 'task':
            try:
                self.tasks.setdefault(dst, Tasking()).on_task(
                    int(msg.id), int(msg.parent), [int(c) for c in msg.children], float(msg.weight), bool(msg.metatask),
                    (msg.position.x, msg.position.y, msg.position.z), msg.stamp.to_sec())
            except ValueError:
                pass
        elif topic == 'state':
            t = msg.stamp.to_sec()
            old = self.states.get((dst, msg.id))
            if math.isfinite(t) and (old is None or t > old[0]):
                self.states[(dst, msg.id)] = (t, (msg.pos.x, msg.pos.y, msg.pos.z))

    def apply(self, dst, topic, msg, selfish=()):
        if topic == 'TrustTable' and self.trust_cap > 0.0:
            return self._trust(msg, selfish)
        if topic == 'bid' and self.bid_cap:
            return self._bid(dst, msg, selfish)
        return msg

    def _trust(self, msg, selfish):
        values = {e.id: float(e.value) for e in msg.data}
        total = sum(values.values())
        if total <= 0.0 or max(values.values()) <= self.trust_cap * total + 1e-12:
            return msg
        self.counts['trust_capped'] += 1
        if msg.id not in selfish:
            self.counts['trust_capped_honest'] += 1
        capped = cap_shares(values, self.trust_cap)
        return IdValArray(id=msg.id, data=[IdVal(id=e.id, value=capped[e.id]) for e in msg.data])

    def bound(self, dst, bidder, task, stamp):
        """The largest positive and the largest negative bid ``bidder`` could honestly have made
        on ``task`` at ``stamp`` as ``dst`` knows them, or None if ``dst`` cannot tell."""
        tasking, state = self.tasks.get(dst), self.states.get((dst, bidder))
        if tasking is None or state is None or not tasking.is_known(task):
            return None
        value = tasking.effective_value(task)
        record = tasking.task(task)
        if value is None or record is None or record.position is None:
            return None
        d = math.dist(state[1], record.position)
        r = self.speed * abs(stamp - state[0])
        near = max(d - r, 0.0)
        return value / max(near, self.min_distance), -near

    def _bid(self, dst, msg, selfish):
        b = self.bound(dst, msg.sender, int(msg.id), msg.stamp.to_sec())
        if b is None:
            self.counts['bids_unchecked'] += 1
            return msg
        limit = b[0] if msg.bid > 0 else b[1]
        if msg.bid <= limit + 1e-9 * max(1.0, abs(limit)):
            return msg
        self.counts['bids_capped'] += 1
        if msg.sender not in selfish:
            self.counts['bids_capped_honest'] += 1
        out = copy.deepcopy(msg)
        out.bid = limit
        return out

    def summary(self):
        return dict(self.counts)
