"""Greedy execution plan, plan utility, bids and CostToSell (thesis 7.6.1).

Definitions (thesis): the *total travel distance* of a task is the distance from the robot's
position to the task going through the previously chosen tasks in plan order (Definition 2). Its
*task utility* is effective value / total travel distance (Definition 3). The plan is built
greedily, exactly as in 7.6.1:

1. plan utility = 0;
2. for every task not yet in the plan, compute its total travel distance and task utility;
3. append the task with the highest task utility, and add that utility to the plan utility;
4. repeat from 2 while tasks remain; 5. return the plan utility.

Rules where the thesis is silent:

* Zero distance: a task at the robot's position (or at the previous task's position, with nothing
  travelled before) has total travel distance 0. Its utility is value / max(distance,
  min_distance), min_distance = 0.1 m by default. The floor applies only to the division; the
  distance travelled along the plan keeps the true value.
* Ties in task utility (exactly equal floats): the lower task id goes first, so every robot
  computes the same plan from the same inputs.

A bid (7.5) is how much a task would change the plan utility: U(plan with it) - U(plan without
it). CostToSell (B.2.5) is the utility lost if a task is removed: U(all) - U(all without it). So
`bid_value(p, allocated - {t}, t) == cost_to_sell(p, allocated, t)` by construction. The greedy
plan utility is not monotone: a cheap task near the robot can be picked first and lengthen the
travel to every later task, so a bid can be negative (see the tests); callers decide whether to
place non-positive bids.

Tasks are given as {task_id: (position, effective_value)}, as produced by `Tasking.market()` and
`Tasking.assigned_to()`; positions are (x, y, z) in metres.
"""
import math

DEFAULT_MIN_DISTANCE = 0.1


def greedy_plan(position, tasks, min_distance=DEFAULT_MIN_DISTANCE):
    """Order `tasks` greedily from `position` -> (order, plan_utility, utilities).

    order: task ids in execution order; plan_utility: sum of the task utilities;
    utilities: {task_id: task utility at the step it was appended}. An empty task set gives
    ([], 0.0, {}).
    """
    if not min_distance > 0:
        raise ValueError('min_distance must be > 0, got %r' % (min_distance,))
    remaining = dict(tasks)
    order, utilities = [], {}
    plan_utility = 0.0
    here, travelled = tuple(position), 0.0
    while remaining:
        best_id, best_utility, best_distance = None, -math.inf, 0.0
        for task_id in sorted(remaining):           # ascending ids: strict '>' keeps the lower id on ties
            task_position, value = remaining[task_id]
            distance = travelled + math.dist(here, task_position)
            utility = value / max(distance, min_distance)
            if utility > best_utility:
                best_id, best_utility, best_distance = task_id, utility, distance
        order.append(best_id)
        utilities[best_id] = best_utility
        plan_utility += best_utility
        here, travelled = tuple(remaining.pop(best_id)[0]), best_distance
    return order, plan_utility, utilities


def plan_utility(position, tasks, min_distance=DEFAULT_MIN_DISTANCE):
    """The plan utility of the greedy plan of `tasks` from `position`."""
    return greedy_plan(position, tasks, min_distance)[1]


def bid_value(position, allocated, task, min_distance=DEFAULT_MIN_DISTANCE):
    """U(allocated + task) - U(allocated - task); `task` is (task_id, (position, effective_value)),
    one item of a `Tasking.market()` dict. If the task is in `allocated` already, `task` decides
    its position and value."""
    task_id, task_data = task
    without = {t: data for t, data in allocated.items() if t != task_id}
    with_task = dict(without)
    with_task[task_id] = task_data
    return plan_utility(position, with_task, min_distance) - plan_utility(position, without, min_distance)


def cost_to_sell(position, allocated, task_id, min_distance=DEFAULT_MIN_DISTANCE):
    """U(allocated) - U(allocated without task_id): the plan utility lost by giving it away.

    0.0 for a task that is not in `allocated` (nothing is lost), so a stale re-auction query about
    a task this robot no longer plans lets the task go.
    """
    if task_id not in allocated:
        return 0.0
    return bid_value(position, allocated, (task_id, allocated[task_id]), min_distance)
