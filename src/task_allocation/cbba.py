"""CBBA, the Consensus-Based Bundle Algorithm (Choi, Brunet & How, "Consensus-Based Decentralized
Auctions for Robust Task Allocation", IEEE T-RO 25(4), 2009), without ROS; time is passed in.

Each agent ``i`` keeps, for every task ``j`` it has heard of, the winning bid ``y[j]`` and the
winner ``z[j]`` (None = no winner), and for every agent ``k`` the time ``s[k]`` of the newest
information it has from ``k``. It alternates two phases:

* **Bundle construction** (phase 1, ``build``): while the bundle holds fewer than ``limit``
  tasks, score every task not in it by its marginal gain ``c`` (the best insertion into the path:
  ``Score.marginal``), keep those it would win (``c`` beats ``y[j]``, ties to the lower agent
  index), and add the best (ties to the lower task id) with ``y[j] = c, z[j] = i``. Unlike the
  paper's phase 1, which only appends, the bundle is rebuilt from its start each time (its own
  tasks compete again): with appends only, a task added while another agent's later-withdrawn
  bid blocked a better one stays, and the converged assignment can differ from SGA's (found by
  the oracle test on 1 of 11 instances); the rebuild keeps the paper's result.
* **Consensus** (phase 2, ``receive``): the receiver action rules of the paper's Table 1
  (``rule``) decide per task whether the receiver updates to the sender's (y, z), resets to
  (0, None) or leaves its own; then the timestamps merge (``s[k]`` = the message's stamp,
  ``s[n] = max(s[n], s_k[n])`` for every other ``n``); then the bundle is cut at the first task
  the agent no longer wins, and every later task of the bundle it still held is reset.

Diminishing marginal gains. CBBA converges (to the assignment of the centralised sequential
greedy auction, SGA, on a static problem) when the marginal score of a task never grows as the
bundle grows. Neither score below guarantees it with best-insertion paths, so every bid is capped
at the previous bid of the bundle (``bid = min(c, y[last])``, the "bid warping" of Johnson, Ponda,
Choi & How 2012): bids along a bundle never increase, which is all the convergence argument
uses, and for a score that has the property already the cap changes nothing.

Scores (``Score``): ``discounted`` (the paper's time-discounted reward, the default):
``sum_j value_j * discount ** t_j`` over the path, ``t_j`` the arrival time (s of sim time) at
task ``j`` going from the anchor (position, time) at ``speed``; ``utility`` (the thesis's 7.6.1
plan utility: effective value over travel distance along the greedy plan, planning.plan_utility),
whose marginal is the thesis's bid; it is not monotone (a bid can be negative), so non-positive
gains are never bid and the cap above enforces diminishing gains.

Completion is final: ``complete(j, by)`` fixes ``z[j] = by`` and takes ``j`` out of every
bundle but its completer's, where it stays as a fixed start of the path (scores use one anchor,
the robot's position and time at its first build, so its remaining bids do not change); consensus messages carry the completed tasks they know, so a robot that missed the
TaskStatus learns it there too. ``forget_winner(agent)`` (recovery: a lost winner) resets every
open task won by ``agent`` and ignores it as a winner until ``heard_again``.
"""
import math
from dataclasses import dataclass, field

from task_allocation import planning

UPDATE, RESET, LEAVE = 'update', 'reset', 'leave'
SCORES = ('discounted', 'utility')
ALLOCATIONS = ('thesis', 'cbba')   # swarm_runtime.node_table.ALLOCATIONS (a layer above) checks they match

# Reasons for dropping a received consensus message (counted by the node).
BAD_SENDER = 'unknown sender'
BAD_LENGTHS = 'lists of different lengths'
BAD_TASK = 'bad task id'
DUPLICATE_TASK = 'task listed twice'
BAD_BID = 'bid not finite or negative'
BAD_WINNER = 'unknown winner'
BAD_DONE = 'completed task without a winner'
BAD_AGENT = 'unknown agent in timestamps'
BAD_STAMP = 'bad stamp'
FUTURE_STAMP = 'stamp in the future'


@dataclass
class Message:
    """One consensus message: the sender's y, z, completed tasks and timestamps s."""
    sender: str
    stamp: float
    bids: dict                      # task -> y
    winners: dict                   # task -> z (None = no winner)
    done: frozenset = frozenset()   # completed tasks (their winner completed them)
    times: dict = field(default_factory=dict)   # agent -> s


def check_message(msg, agents, now, max_tasks=65535, slack=5.0):
    """'' if the message is well formed, else the reason (one of the BAD_* strings)."""
    if msg.sender not in agents:
        return BAD_SENDER
    if not (isinstance(msg.stamp, float) and math.isfinite(msg.stamp) and msg.stamp >= 0.0):
        return BAD_STAMP
    if msg.stamp > now + slack:
        return FUTURE_STAMP
    if set(msg.bids) != set(msg.winners):
        return BAD_LENGTHS
    for task, y in msg.bids.items():
        if not isinstance(task, int) or not 0 <= task <= max_tasks:
            return BAD_TASK
        if not (math.isfinite(y) and y >= 0.0):
            return BAD_BID
        if msg.winners[task] is not None and msg.winners[task] not in agents:
            return BAD_WINNER
    if any(t not in msg.winners or msg.winners[t] is None for t in msg.done):
        return BAD_DONE
    for agent, t in msg.times.items():
        if agent not in agents:
            return BAD_AGENT
        if not (math.isfinite(t) and t >= 0.0):
            return BAD_STAMP
        if t > now + slack:
            return FUTURE_STAMP
    return ''


def rule(i, k, zk, yk, zi, yi, sk, si, outbids):
    """The receiver action of Table 1 for one task: UPDATE, RESET or LEAVE.

    ``i`` receives from ``k``; ``zk, yk``: the sender's winner and bid, ``zi, yi`` the
    receiver's; ``sk, si``: their timestamps {agent: time} (missing = -inf); ``outbids(y1, z1,
    y2, z2)``: y1 of z1 beats y2 of z2 (higher bid, ties to the lower agent index)."""
    def newer(m):
        return sk.get(m, -math.inf) > si.get(m, -math.inf)

    better = outbids(yk, zk, yi, zi)
    if zk == k:
        if zi == i:
            return UPDATE if better else LEAVE
        if zi == k or zi is None:
            return UPDATE
        return UPDATE if newer(zi) or better else LEAVE          # zi = m
    if zk == i:
        if zi == i or zi is None:
            return LEAVE
        if zi == k:
            return RESET
        return RESET if newer(zi) else LEAVE                      # zi = m
    if zk is not None:                                            # zk = m, not i or k
        m = zk
        if zi == i:
            return UPDATE if newer(m) and better else LEAVE
        if zi == k:
            return UPDATE if newer(m) else RESET
        if zi == m:
            return UPDATE if newer(m) else LEAVE
        if zi is None:
            return UPDATE if newer(m) else LEAVE
        n = zi                                                    # zi = n, not i, k or m
        if newer(m) and newer(n):
            return UPDATE
        if newer(m) and better:
            return UPDATE
        if newer(n) and si.get(m, -math.inf) > sk.get(m, -math.inf):
            return RESET
        return LEAVE
    # zk is None
    if zi == i or zi is None:
        return LEAVE
    if zi == k:
        return UPDATE
    return UPDATE if newer(zi) else LEAVE                         # zi = m


class Score(object):
    """Path scores of one agent. ``positions``/``values``: {task: (x, y, z)}, {task: value}."""

    def __init__(self, kind='discounted', discount=0.99, speed=0.5, min_distance=planning.DEFAULT_MIN_DISTANCE):
        if kind not in SCORES:
            raise ValueError('score %r: not one of %s' % (kind, ', '.join(SCORES)))
        if not 0.0 < discount <= 1.0:
            raise ValueError('discount must be in (0, 1], got %r' % (discount,))
        if not speed > 0.0:
            raise ValueError('speed must be > 0, got %r' % (speed,))
        self.kind, self.discount, self.speed, self.min_distance = kind, discount, speed, min_distance

    def value(self, anchor, path, tasks):
        """Score of ``path`` (task ids in order) from ``anchor`` = (position, time);
        ``tasks``: {task: (position, value)}."""
        if self.kind == 'utility':
            return planning.plan_utility(anchor[0], {t: tasks[t] for t in path}, self.min_distance)
        here, t, total = tuple(anchor[0]), float(anchor[1]), 0.0
        for task in path:
            pos, value = tasks[task]
            t += math.dist(here, pos) / self.speed
            here = tuple(pos)
            total += value * self.discount ** t
        return total

    def order(self, anchor, path, tasks):
        """The execution order of a path (utility: the thesis's greedy plan; discounted: as is)."""
        if self.kind == 'utility':
            return planning.greedy_plan(anchor[0], {t: tasks[t] for t in path}, self.min_distance)[0]
        return list(path)

    def marginal(self, anchor, path, task, tasks, base=None, start=0):
        """(gain, new path): the best insertion of ``task`` into ``path`` at place ``start`` or
        later (the places before are tasks done already; earliest place on ties); ``base``: the
        score of ``path`` if known."""
        base = self.value(anchor, path, tasks) if base is None else base
        if self.kind == 'utility':
            new = self.order(anchor, list(path) + [task], tasks)
            return self.value(anchor, new, tasks) - base, new
        best = None
        for n in range(start, len(path) + 1):
            new = list(path[:n]) + [task] + list(path[n:])
            gain = self.value(anchor, new, tasks) - base
            if best is None or gain > best[0]:
                best = (gain, new)
        return best


class Cbba(object):
    """The CBBA state of agent ``me``. ``agents``: the roster in tie-break order (lower index wins
    an equal bid). ``bidder`` False (BASE): takes part in consensus, bids for nothing."""

    def __init__(self, me, agents, score=None, limit=0, bidder=True):
        self.me = me
        self.rank = {a: n for n, a in enumerate(agents)}
        if me not in self.rank:
            raise ValueError('agent %r not in the roster' % (me,))
        self.score = score or Score()
        self.limit = int(limit)           # most tasks in the bundle; 0 = no limit
        self.bidder = bidder
        self.y, self.z = {}, {}
        self.s = {}
        self.done = {}                    # task -> completer
        self.bundle, self.path = [], []
        self.tasks = {}                   # the tasks of the last build: {task: (position, value)}
        self.own_done = {}                # tasks this agent completed, as in self.tasks
        self.ignored = set()              # lost winners (recovery)
        self.lost = []                    # tasks cut from the bundle by the last receive

    # -- comparisons -----------------------------------------------------------------------------

    def outbids(self, y1, z1, y2, z2):
        if y1 != y2:
            return y1 > y2
        if z1 is None:
            return False
        if z2 is None:
            return True
        return self.rank.get(z1, math.inf) < self.rank.get(z2, math.inf)

    # -- phase 1 ---------------------------------------------------------------------------------

    def build(self, anchor, tasks):
        """Phase 1: rebuild the bundle greedily from ``anchor`` = (position, time). ``tasks``:
        {task: (position, value)} of the open tasks this agent knows. The tasks this agent holds
        compete again (a task it no longer picks is reset to no winner), so a task it added
        while another agent's since-withdrawn bid blocked a better one does not stay in the
        bundle for ever. Returns True if the bundle or a bid changed."""
        if not self.bidder:
            return False
        old = [(t, self.y[t]) for t in self.bundle]
        mine = set(self.bundle)
        tasks = dict(tasks)
        tasks.update(self.own_done)       # done by this robot: on its path for good
        bundle, bids, path = [], {}, []
        while not self.limit or len(bundle) < self.limit:
            cap = bids[bundle[-1]] if bundle else math.inf
            base = self.score.value(anchor, path, tasks)
            # an open task goes after the last task done (the robot has been there already)
            start = max([n + 1 for n, t in enumerate(path) if t in self.own_done], default=0)
            best = None
            for task in sorted(tasks):
                if task in bids or (task in self.done and task not in self.own_done):
                    continue
                first = 0 if task in self.own_done else start
                gain, new = self.score.marginal(anchor, path, task, tasks, base, first)
                bid = min(gain, cap)
                if not bid > 0.0:
                    continue
                held = (0.0, None) if task in mine else (self.y.get(task, 0.0), self.z.get(task))
                if not self.outbids(bid, self.me, held[0], held[1]):
                    continue
                if best is None or bid > best[0]:
                    best = (bid, task, new)
            if best is None:
                break
            bid, task, path = best
            bundle.append(task)
            bids[task] = bid
        for task in mine - set(bids) - set(self.done):
            self.y[task], self.z[task] = 0.0, None
        for task, bid in bids.items():
            self.y[task], self.z[task] = bid, self.me
        self.bundle = bundle
        self.path = self.score.order(anchor, path, tasks)
        self.tasks = tasks
        return [(t, self.y[t]) for t in self.bundle] != old

    # -- phase 2 ---------------------------------------------------------------------------------

    def message(self, now):
        """This agent's consensus message at ``now`` (its own timestamp is ``now``)."""
        times = dict(self.s)
        times[self.me] = now
        return Message(self.me, now, dict(self.y), dict(self.z), frozenset(self.done), times)

    def receive(self, msg):
        """Apply a (checked) message. Returns {task: action} for the tasks whose (y, z) changed,
        and the tasks this agent lost from its bundle (``self.lost``)."""
        i, k = self.me, msg.sender
        changed = {}
        for task in sorted(msg.winners):
            if task in self.done:
                continue
            if task in msg.done:
                self.complete(task, msg.winners[task])
                changed[task] = UPDATE
                continue
            zk, yk = msg.winners[task], msg.bids[task]
            if zk in self.ignored:
                zk, yk = None, 0.0
            zi, yi = self.z.get(task), self.y.get(task, 0.0)
            action = rule(i, k, zk, yk, zi, yi, msg.times, self.s, self.outbids)
            if action == UPDATE and (zk, yk) != (zi, yi):
                self.y[task], self.z[task] = yk, zk
                changed[task] = UPDATE
            elif action == RESET and (zi, yi) != (None, 0.0):
                self.y[task], self.z[task] = 0.0, None
                changed[task] = RESET
        for n, t in msg.times.items():
            if n not in (i, k) and t > self.s.get(n, -math.inf):
                self.s[n] = t
        self.s[k] = max(self.s.get(k, -math.inf), msg.stamp)
        self.lost = self.release_lost()
        return changed

    def release_lost(self):
        """Cut the bundle at its first task this agent no longer wins; reset the later ones it held."""
        for n, task in enumerate(self.bundle):
            if self.z.get(task) != self.me:
                cut = [t for t in self.bundle[n:] if t not in self.own_done]
                for later in cut[1:]:
                    if self.z.get(later) == self.me:
                        self.y[later], self.z[later] = 0.0, None
                self.bundle = [t for t in self.bundle if t not in cut]
                self.path = [t for t in self.path if t not in cut]
                return cut
        return []

    # -- mission events --------------------------------------------------------------------------

    def complete(self, task, by):
        """Task ``task`` was completed by ``by``: final, out of every other bundle. In this
        agent's own bundle and path it stays, with its bid, as a task done: later bids are
        still scored along the path through it, so they do not change because it is done."""
        self.done[task] = by
        self.z[task] = by
        self.y.setdefault(task, 0.0)
        if by == self.me and task in self.bundle and task in self.tasks:
            self.own_done[task] = self.tasks[task]
            return
        if task in self.bundle:
            self.bundle.remove(task)
        if task in self.path:
            self.path.remove(task)

    def forget_winner(self, agent):
        """Recovery: ``agent`` is lost; reset every open task it wins. Returns those tasks."""
        self.ignored.add(agent)
        out = [t for t, w in sorted(self.z.items()) if w == agent and t not in self.done]
        for t in out:
            self.y[t], self.z[t] = 0.0, None
        return out

    def heard_again(self, agent):
        self.ignored.discard(agent)

    def next_task(self):
        """The first task of the path not done yet, or None."""
        return next((t for t in self.path if t not in self.done), None)

    def assignment(self):
        """{task: winner} of every task with a winner (completed ones included)."""
        return {t: w for t, w in self.z.items() if w is not None}
