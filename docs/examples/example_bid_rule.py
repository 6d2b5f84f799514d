"""A load-aware bid rule (an example for docs/extending.md, not part of the thesis).

The thesis's rule (task_allocation.bidding, ``bid_rule: utility``) bids the change in the greedy
plan's utility. This one is simpler: a robot bids a task's utility from where it is now,
effective value / distance (thesis Definition 3), divided by one plus the number of tasks it
already holds, so a loaded robot bids less and the tasks spread over the swarm:

    bid = value / (max(distance, min_distance) * (1 + len(assigned)))

CostToSell, the value a robot would lose by giving an owned task away, is the bid it would make
for that task if it held one task fewer; 0 for a task it does not own (as the thesis's rule).

``LoadAwareBidder`` overrides the two methods of ``Bidder`` that hold the rule; the plan (the
order a robot executes its tasks in) stays the greedy one. ``LoadAwareBidding`` is the bidding
node with this core: the node table's ``bidding`` entry pointed at it runs the rule in a
scenario (docs/extending.md shows the edit that makes it a ``bid_rule`` option instead).
"""
import math

from task_allocation.bidding import Bidder
from task_allocation.nodes.bidding import Bidding


def load_aware_bid(position, task_position, value, held, min_distance):
    """The rule itself: value / (max(distance, min_distance) * (1 + held))."""
    return value / (max(math.dist(position, task_position), min_distance) * (1 + held))


class LoadAwareBidder(Bidder):
    def _value(self, position, allocated, task, now):
        """(bid, place it?) for ``task`` = (id, (position, effective value)): every bid is placed."""
        task_id, (task_position, value) = task
        held = len([t for t in allocated if t != task_id])
        return load_aware_bid(position, task_position, value, held, self.min_distance), True

    def cost_to_sell(self, task, position, now=0.0):
        allocated = self.allocated()
        if task not in allocated:
            return 0.0
        task_position, value = allocated[task]
        return load_aware_bid(position, task_position, value, len(allocated) - 1, self.min_distance)


class LoadAwareBidding(Bidding):
    """The bidding node (task_allocation.nodes.bidding) with the load-aware rule; its parameters are
    the bidding node's (~bid_rule is read and checked but the rule is this one)."""

    def __init__(self, ctx):
        super().__init__(ctx)
        old = self.core
        self.core = LoadAwareBidder(old.self_id, old.min_distance, old.tasking.max_tasks)
