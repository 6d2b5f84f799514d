"""Route planning and insertion bids for a min-makespan swarm (improved mode, option 3; not the thesis).

The thesis orders a robot's tasks greedily by value / distance (7.6.1) and bids the change in
plan utility (7.5); its conclusions (9.3) call for planning that minimises the team's makespan.
This module gives the pieces for a sequential single-item auction with a min-max objective:

* ``route(position, tasks)``: an open route from the robot's position through its tasks,
  nearest neighbour then 2-opt until no exchange shortens it (deterministic: ties go to the lower
  task id). ``route_length`` is its length in metres.
* ``insertion_bid(position, tasks, task)``: the bid for a new task, ``-(length of the route with
  the task inserted at its cheapest place)``: the robot's finishing distance if it got the task.
  Higher is better (it is a negated cost), so the auction's highest-bid rule gives the task to
  the robot that would finish it soonest after all its other tasks, and a Conflict's
  winner_bid/loser_bid compare the same way.
* ``makespan_cost_to_sell(position, tasks, task)``: what the robot's own bid for the task would be
  now, ``-route_length(route of all its tasks)``. A rival's bid above it means the rival would
  finish sooner with the task than this robot finishes now (auction.should_reauction).

Tasks are {task_id: (position, effective value)} as ``Tasking.assigned_to()`` gives them; values are
ignored (every waypoint counts the same in a makespan).

Finish-time bids (``finish_bid``, bid rule ``finish_time``): ``-(now + route length / speed)``, the
negated sim time at which the robot would finish its route. A route length is measured from where
the robot is when it bids, so lengths of bids made at different times do not compare (a robot
that bids late, nearer, looks better than one that claimed long ago and has been driving since);
finish times do, whenever the bids were made.

Seeding (``seed_allocation``, improved-mode option 4, 9.3): BASE's pre-assignment while it hears every
robot, a sequential single-item auction with a min-max objective run centrally on the robots'
known positions: each step gives the open task whose cheapest insertion makes some robot's route
shortest to that robot, until no task is open.
"""
import math

NOT_OWNED = -1.0e12     # CostToSell of a task the robot does not plan: any bid takes it


def _length(position, points):
    total, here = 0.0, tuple(position)
    for p in points:
        total += math.dist(here, p)
        here = p
    return total


def route_length(position, tasks, order):
    """Length (m) of the open route from `position` through `order` (ids of `tasks`)."""
    return _length(position, [tuple(tasks[t][0]) for t in order])


def _nearest_neighbour(position, tasks):
    remaining = sorted(tasks)
    here, order = tuple(position), []
    while remaining:
        best = min(remaining, key=lambda t: (math.dist(here, tasks[t][0]), t))
        order.append(best)
        remaining.remove(best)
        here = tuple(tasks[best][0])
    return order


def _two_opt(position, tasks, order):
    """Reverse segments while that shortens the open route (first improvement, fixed scan order)."""
    pts = [tuple(position)] + [tuple(tasks[t][0]) for t in order]
    ids = [None] + list(order)
    n = len(pts)
    improved = True
    while improved:
        improved = False
        for i in range(1, n - 1):
            for j in range(i + 1, n):
                # Edges (i-1, i) and (j, j+1) become (i-1, j) and (i, j+1); no j+1 past the end.
                before = math.dist(pts[i - 1], pts[i]) + (math.dist(pts[j], pts[j + 1]) if j + 1 < n else 0.0)
                after = math.dist(pts[i - 1], pts[j]) + (math.dist(pts[i], pts[j + 1]) if j + 1 < n else 0.0)
                if after < before - 1e-9:
                    pts[i:j + 1] = pts[i:j + 1][::-1]
                    ids[i:j + 1] = ids[i:j + 1][::-1]
                    improved = True
    return ids[1:]


def route(position, tasks):
    """Task ids of `tasks` in route order from `position` (see the module docstring)."""
    if not tasks:
        return []
    return _two_opt(position, tasks, _nearest_neighbour(position, tasks))


def insertion_delta(position, tasks, order, point):
    """Smallest increase of the route's length when `point` is inserted into `order`."""
    pts = [tuple(position)] + [tuple(tasks[t][0]) for t in order]
    point = tuple(point)
    best = math.dist(pts[-1], point)                  # appended at the end
    for i in range(len(pts) - 1):
        a, b = pts[i], pts[i + 1]
        best = min(best, math.dist(a, point) + math.dist(point, b) - math.dist(a, b))
    return best


def insertion_bid(position, tasks, task):
    """-(route length with `task` = (id, (position, value)) inserted at its cheapest place)."""
    task_id, (task_position, _value) = task
    others = {t: d for t, d in tasks.items() if t != task_id}
    order = route(position, others)
    return -(route_length(position, others, order) + insertion_delta(position, others, order, task_position))


def makespan_cost_to_sell(position, tasks, task_id):
    """-(length of the route of all of `tasks`); NOT_OWNED for a task not in `tasks`."""
    if task_id not in tasks:
        return NOT_OWNED
    return -route_length(position, tasks, route(position, tasks))


def route_plan(position, tasks, min_distance):
    """(order, plan utility, utilities) as planning.greedy_plan gives them, for the route order:
    each task's utility is its value / travel distance along the route (Definition 3)."""
    order = route(position, tasks)
    utilities, total, here, travelled = {}, 0.0, tuple(position), 0.0
    for t in order:
        p, value = tasks[t]
        travelled += math.dist(here, p)
        here = tuple(p)
        utilities[t] = value / max(travelled, min_distance)
        total += utilities[t]
    return order, total, utilities


def finish_bid(length, now, speed):
    """-(now + length / speed): the negated time (s) the robot would finish a route this long."""
    return -(float(now) + float(length) / float(speed))


def seed_allocation(positions, assigned, tasks):
    """Central sequential insertion with a min-max objective (see the module docstring).

    ``positions``: {robot: position}; ``assigned``: {robot: {task: (position, value)}}, what each
    robot already has; ``tasks``: {task: (position, value)}, the open tasks to allocate. Returns
    [(task, robot, route length of that robot after it got the task)] in allocation order. Each
    step picks the smallest resulting route length (ties: the lower task id, then the robot name),
    i.e. the task whose best robot finishes soonest, so that long routes get new tasks last.
    """
    routes = {}
    for robot in sorted(positions):
        have = dict(assigned.get(robot, {}))
        routes[robot] = (have, route(positions[robot], have))
    lengths = {r: route_length(positions[r], routes[r][0], routes[r][1]) for r in routes}
    open_tasks = dict(tasks)
    out = []
    while open_tasks and routes:
        best = None
        for task in sorted(open_tasks):
            point = open_tasks[task][0]
            for robot in sorted(routes):
                have, order = routes[robot]
                length = lengths[robot] + insertion_delta(positions[robot], have, order, point)
                key = (length, task, robot)
                if best is None or key < best:
                    best = key
        length, task, robot = best
        have, _ = routes[robot]
        have[task] = open_tasks.pop(task)
        order = route(positions[robot], have)
        routes[robot] = (have, order)
        lengths[robot] = route_length(positions[robot], have, order)
        out.append((task, robot, lengths[robot]))
    return out
