"""The bidding process of one robot (thesis B.2.5) without ROS.

``Bidder`` holds the robot's ``tasking.Tasking`` (the tree and market as this robot knows them,
fed with Task messages and the accepted TaskStatus records of its own authority check) and
answers the questions the bidding node asks:

* ``plan(position)``: the greedy execution plan of the tasks assigned to this robot
  (``planning.greedy_plan``, 7.6.1) -> (order, plan utility, utilities).
* ``bids(round, position)``: the bids this robot places now in auction round ``round``. Every
  simple task on the market gets one bid per round: U(plan with it) - U(plan without it)
  (``planning.bid_value``). A round's bids are made once; a task that appears on the market
  during the bidding phase gets its bid when the node asks again. Only positive bids are placed
  (a task that would lower the plan utility is not worth asking for; the greedy plan utility is
  not monotone, see planning.py).
* **Challenge (B.2.5).** When the authority check took a task away from this robot (a conflict
  record whose loser is this robot and whose winner is another), the robot makes exactly one
  challenge bid for it, in the next call to ``bids``, even though the task is not on the market
  (``auction.ChallengeTracker``). The challenge is used up whether or not the bid is positive.
* ``cost_to_sell(task, position)``: the CostToSell service, U(plan) - U(plan without the task).

Option ``bid_rule='makespan'`` (improved mode, not the thesis; task_allocation.routing): the plan is
the robot's shortest-found route through its tasks, a bid is -(route length with the task
inserted at its cheapest place), every such bid is placed (they are all negative), and
CostToSell is -(route length of all its tasks).
Option ``bid_rule='finish_time'``: the same route and insertion, but every bid and
CostToSell is the negated sim time the robot would finish that route, ``-(now + length / speed)``
(routing.finish_bid), so bids made at different times compare (a late claim of a robot that came
nearer does not beat an earlier claim whose robot has been driving to the task since).

Option ``claim_hold`` > 0: a task newly decided for this robot enters its execution
plan only ``claim_hold`` s after the decision's stamp, so that a better competing claim still on
its way over a slow link can take it before this robot drives there (fewer duplicate
completions). Bids and CostToSell still count the task.
"""
import math

from swarm_main.world.energy import route_length
from task_allocation import planning, routing
from task_allocation.auction import ChallengeTracker
from task_allocation.status import apply_to_tasking
from task_allocation.messages import BoundedTasking


BID_RULES = ('utility', 'makespan', 'finish_time')
ROUTE_RULES = ('makespan', 'finish_time')
MIN_MARGIN = 1e-3       # energy margin floor: a feasible bid stays finite


class Bidder:
    def __init__(self, self_id, min_distance=planning.DEFAULT_MIN_DISTANCE, max_tasks=4096, bid_rule='utility',
                 claim_hold=0.0, speed=1.0, energy=None, base=(0.0, 0.0, 0.0), home_radius=0.0, rejoin=math.inf):
        if bid_rule not in BID_RULES:
            raise ValueError('bid_rule must be one of %s, got %r' % (', '.join(BID_RULES), bid_rule))
        self.self_id = self_id
        self.bid_rule = bid_rule
        self.speed = float(speed)       # m/s, finish_time only
        self.claim_hold = float(claim_hold)
        self._claimed = {}          # own task -> stamp of the decision that made it ours
        self.min_distance = min_distance
        self.tasking = BoundedTasking(max_tasks)
        self.challenges = ChallengeTracker()
        self._round = None
        self._bid_this_round = set()
        self.energy = energy            # Budget or None (thesis)
        self.base = tuple(float(v) for v in base)
        self.home_radius = float(home_radius)
        self.rejoin = float(rejoin)
        self.energy_left = None         # J, as last heard
        self.homing = False

    # -- inputs

    def on_status(self, record):
        """An accepted TaskStatus record of this agent's authority check."""
        apply_to_tasking(self.tasking, record)
        if self.tasking.owner(record.task) == self.self_id and not self.tasking.is_completed(record.task):
            self._claimed.setdefault(record.task, record.stamp)
        else:
            self._claimed.pop(record.task, None)
        if self.tasking.is_completed(record.task) or self.tasking.owner(record.task) == self.self_id:
            self.challenges.forget(record.task)

    def on_conflict(self, task, winner_owner, loser_owner):
        """A conflict logged by this agent's authority check: arm a challenge if we lost."""
        if loser_owner == self.self_id and winner_owner != self.self_id:
            self.challenges.taken_away(task)

    # -- outputs

    def allocated(self):
        return self.tasking.assigned_to(self.self_id)

    def plan(self, position, now=None):
        """(order, plan utility, {task: utility}) of this robot's assigned tasks (with claim_hold
        and `now`: those decided at least claim_hold s ago)."""
        tasks = self.allocated()
        if self.claim_hold > 0.0 and now is not None:
            tasks = {t: d for t, d in tasks.items() if now - self._claimed.get(t, -math.inf) >= self.claim_hold}
        if self.bid_rule in ROUTE_RULES:
            return routing.route_plan(position, tasks, self.min_distance)
        return planning.greedy_plan(position, tasks, self.min_distance)

    def on_energy(self, joules):
        self.energy_left = float(joules)

    def update_home(self, position):
        """Energy-aware only: start or end coming home at ``position``; True if homing changed."""
        if self.energy is None or self.energy_left is None:
            return False
        d = math.dist(position, self.base)
        if not self.homing and self.energy.must_go_home(d, self.energy_left):
            self.homing = True
            return True
        if self.homing and d <= self.home_radius and self.energy_left >= self.rejoin:
            self.homing = False
            return True
        return False

    def to_release(self):
        """Own unfinished tasks to give back while homing (sorted ids); [] otherwise."""
        return sorted(self.allocated()) if self.homing else []

    def energy_distance(self, position, tasks):
        """m of the route through ``tasks`` in this robot's plan order, then back to BASE."""
        order = self.plan_order(position, tasks)
        return route_length(position, [tuple(tasks[t][0]) for t in order], self.base)

    def plan_order(self, position, tasks):
        if self.bid_rule in ROUTE_RULES:
            return routing.route(position, tasks)
        return planning.greedy_plan(position, tasks, self.min_distance)[0]

    def _energy_margin(self, position, allocated, task):
        """(feasible?, margin m in (0, 1]) of adding ``task``; always (True, 1) without the option."""
        if self.energy is None:
            return True, 1.0
        if self.energy_left is None or self.homing:
            return False, 0.0
        tasks = dict(allocated)
        tasks[task[0]] = task[1]
        m = self.energy.margin(self.energy_distance(position, tasks), self.energy_left)
        return m >= 0.0, max(m, MIN_MARGIN)

    def _value(self, position, allocated, task, now):
        """(bid value, place it?) for `task` = (id, (position, value))."""
        feasible, m = self._energy_margin(position, allocated, task)
        if not feasible:
            return 0.0, False
        if self.energy is not None:
            return self._energy_value(position, allocated, task, now, m)
        if self.bid_rule == 'makespan':
            return routing.insertion_bid(position, allocated, task), True
        if self.bid_rule == 'finish_time':
            return routing.finish_bid(-routing.insertion_bid(position, allocated, task), now, self.speed), True
        value = planning.bid_value(position, allocated, task, self.min_distance)
        return value, value > 0

    def _energy_value(self, position, allocated, task, now, m):
        """The bid with the energy margin ``m`` in it (see the module docstring)."""
        if self.bid_rule == 'makespan':
            return routing.insertion_bid(position, allocated, task) / m, True
        if self.bid_rule == 'finish_time':
            return routing.finish_bid(-routing.insertion_bid(position, allocated, task) / m, now, self.speed), True
        value = planning.bid_value(position, allocated, task, self.min_distance) * m
        return value, value > 0

    def bids(self, round_number, position, now=0.0):
        """[(task, value)] to place at `now` in `round_number`: market tasks not bid on yet in this
        round (positive values only), then pending challenges; ascending task ids each."""
        if round_number != self._round:
            self._round = round_number
            self._bid_this_round = set()
        allocated = self.allocated()
        out = []
        for task, data in self.tasking.market().items():
            if task in self._bid_this_round:
                continue
            self._bid_this_round.add(task)
            value, place = self._value(position, allocated, (task, data), now)
            if place:
                out.append((task, value))
        for task in self.challenges.pending():
            if self.tasking.is_completed(task) or self.tasking.owner(task) == self.self_id:
                self.challenges.forget(task)
                continue
            data = self.tasking.planning_view([task]).get(task)
            if data is None:
                continue        # not known well enough yet; the challenge waits
            self.challenges.should_challenge(task)
            self._bid_this_round.add(task)
            value, place = self._value(position, allocated, (task, data), now)
            if place:
                out.append((task, value))
        return out

    def cost_to_sell(self, task, position, now=0.0):
        if self.bid_rule == 'makespan':
            return routing.makespan_cost_to_sell(position, self.allocated(), task)
        if self.bid_rule == 'finish_time':
            cost = routing.makespan_cost_to_sell(position, self.allocated(), task)
            return cost if cost == routing.NOT_OWNED else routing.finish_bid(-cost, now, self.speed)
        return planning.cost_to_sell(position, self.allocated(), task, self.min_distance)
