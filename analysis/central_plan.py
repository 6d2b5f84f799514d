"""A centralised plan of a mission's waypoints, for comparison with the swarm's mission time.

    python3 -m analysis.central_plan MISSION [--agents N] [--speed V] [--routes]

``central_plan(waypoints, starts, speed)`` allocates every simple task of the mission with full
knowledge and no communication delay: a sequential greedy auction with a min-max objective
(``task_allocation.routing.seed_allocation``: each step gives the open task whose cheapest
insertion makes some robot's route shortest to that robot; routes are nearest neighbour + 2-opt),
then a relocation pass (a task of the longest route moves to another robot when that shortens the
longest route), until no move helps. The robots drive at ``speed`` from their start positions
(``config/simulator.yaml``: ``start_origin`` + ``start_spacing`` along y, or ``start_positions``)
and a task is done on arrival; nobody needs to come back.

What the number is: the makespan of this plan is a **reference plan**, a feasible schedule, so it is
an upper bound on the optimal makespan, not a lower bound: a better planner could finish sooner.
``lower_bound`` gives a true lower bound beside it (the farthest waypoint from its nearest start,
and the total route length any plan needs, at least a minimum spanning tree of the waypoints and
the starts, shared by all robots).
The swarm's mission time also contains what this plan leaves out: the task release rounds, the
auction's bidding and auction phases, the channel's delays, the 1 m arrival tolerance (a small
gain) and the completion reports' way back to BASE (the verdict is when BASE knows).

No ROS: plain Python over ``task_allocation.mission`` and ``task_allocation.routing``.
"""
import argparse
import math
import os
import sys

import yaml

from task_allocation import mission as mission_mod
from task_allocation import routing

PACKAGE_DIR = os.path.abspath(os.path.join(os.path.dirname(__file__), '..'))


def waypoints_of(tree):
    """{task id: position} of the simple tasks of a TaskTree."""
    return {t: tuple(tree.tasks[t].position) for t in tree.simple_tasks()}


def start_positions(agents, simulator=None, prefix='robot'):
    """{robot: (x, y, z)} as the vehicle simulator places robot1..robotN (config/simulator.yaml)."""
    if simulator is None:
        with open(os.path.join(PACKAGE_DIR, 'config', 'simulator.yaml')) as f:
            simulator = yaml.safe_load(f)
    origin, spacing = simulator['start_origin'], float(simulator['start_spacing'])
    explicit = simulator.get('start_positions') or {}
    out = {}
    for i in range(agents):
        name = '%s%d' % (prefix, i + 1)
        out[name] = tuple(float(v) for v in explicit.get(name, [origin[0], origin[1] + i * spacing, origin[2]]))
    return out


def _routes(starts, assignment, waypoints):
    """{robot: (order, length)} for {robot: set of task ids}."""
    out = {}
    for robot, tasks in assignment.items():
        have = {t: (waypoints[t], 1.0) for t in tasks}
        order = routing.route(starts[robot], have)
        out[robot] = (order, routing.route_length(starts[robot], have, order))
    return out


def central_plan(waypoints, starts, speed, relocate=True):
    """The centralised plan (module docstring): {'makespan': s, 'routes': {robot: [task ids]},
    'lengths': {robot: m}, 'lower_bound': s}. ``waypoints``: {task: (x, y, z)}; ``starts``:
    {robot: (x, y, z)}; ``speed``: m/s > 0."""
    if not speed > 0.0 or not math.isfinite(speed):
        raise ValueError('speed must be a finite number > 0, got %r' % (speed,))
    if not starts:
        raise ValueError('no robots')
    tasks = {t: (p, 1.0) for t, p in waypoints.items()}
    assignment = {r: set() for r in starts}
    for task, robot, _ in routing.seed_allocation(dict(starts), {}, tasks):
        assignment[robot].add(task)
    routes = _routes(starts, assignment, waypoints)
    while relocate:
        relocate = _relocate_once(starts, assignment, routes, waypoints)
    lengths = {r: routes[r][1] for r in sorted(routes)}
    return {'makespan': max(lengths.values()) / speed,
            'routes': {r: list(routes[r][0]) for r in sorted(routes)},
            'lengths': lengths,
            'lower_bound': lower_bound(waypoints, starts, speed)}


def _relocate_once(starts, assignment, routes, waypoints):
    """Move one task off the longest route where that shortens the longest route; True if moved."""
    makespan = max(length for _, length in routes.values())
    longest = min(r for r, (_, length) in routes.items() if length == makespan)
    best = None
    for task in sorted(assignment[longest]):
        rest = _routes(starts, {longest: assignment[longest] - {task}}, waypoints)[longest]
        for other in sorted(assignment):
            if other == longest:
                continue
            moved = _routes(starts, {other: assignment[other] | {task}}, waypoints)[other]
            lengths = [moved[1], rest[1]] + [l for r, (_, l) in routes.items() if r not in (longest, other)]
            new = max(lengths)
            if new < makespan - 1e-9 and (best is None or (new, task, other) < best[0]):
                best = ((new, task, other), rest, moved)
    if best is None:
        return False
    (_, task, other), rest, moved = best
    assignment[longest].discard(task)
    assignment[other].add(task)
    routes[longest], routes[other] = rest, moved
    return True


def lower_bound(waypoints, starts, speed):
    """A lower bound (s) on any plan's makespan: the larger of (a) the farthest waypoint from its
    nearest start and (b) the total work over the robots. For (b), merge the starts into one node
    whose distance to a waypoint is that of the nearest start: the robots' routes, each a path from
    that node, together span the waypoints and the node, so their lengths sum to at least the
    minimum spanning tree of them, and the longest route is at least that sum / robots."""
    points = list(waypoints.values())
    if not points:
        return 0.0
    to_start = [min(math.dist(s, p) for s in starts.values()) for p in points]
    work = _mst_length(points, to_start) / len(starts)
    return max(max(to_start), work) / speed


def _mst_length(points, to_root):
    """Length of the minimum spanning tree of ``points`` plus a root node at distance
    ``to_root[i]`` from point i (Prim from the root, O(n^2))."""
    n = len(points)
    inside = [False] * n
    best = list(to_root)
    total = 0.0
    for _ in range(n):
        i = min((j for j in range(n) if not inside[j]), key=lambda j: best[j])
        inside[i] = True
        total += best[i]
        for j in range(n):
            if not inside[j]:
                best[j] = min(best[j], math.dist(points[i], points[j]))
    return total


def main(argv=None):
    parser = argparse.ArgumentParser(prog='python3 -m analysis.central_plan', description=__doc__.splitlines()[0])
    parser.add_argument('mission', help='mission file')
    parser.add_argument('--agents', type=int, default=3, help='robots (default 3)')
    parser.add_argument('--speed', type=float, default=None,
                        help='m/s (default config/simulator.yaml max_speed)')
    parser.add_argument('--routes', action='store_true', help='print each robot\'s route')
    args = parser.parse_args(argv)
    with open(os.path.join(PACKAGE_DIR, 'config', 'simulator.yaml')) as f:
        simulator = yaml.safe_load(f)
    speed = float(simulator['max_speed']) if args.speed is None else args.speed
    try:
        tree = mission_mod.load_mission(args.mission)
        plan = central_plan(waypoints_of(tree), start_positions(args.agents, simulator), speed)
    except (mission_mod.MissionError, ValueError) as err:
        parser.exit(2, '%s\n' % err)
    print('mission %s: %d waypoints, %d robots at %g m/s: central plan makespan %.1f s '
          '(lower bound %.1f s); longest route %.1f m'
          % (tree.name, len(tree.simple_tasks()), args.agents, speed, plan['makespan'],
             plan['lower_bound'], max(plan['lengths'].values())))
    if args.routes:
        for robot, order in plan['routes'].items():
            print('  %s: %.1f m, %s' % (robot, plan['lengths'][robot], ' '.join(map(str, order))))
    return 0


if __name__ == '__main__':
    sys.exit(main())
