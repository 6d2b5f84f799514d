"""analysis.central_plan: a hand-computed case, a brute-force oracle on small random cases (the
plan is feasible, so never below the optimum; the lower bound never above it), the start positions
as the vehicle simulator places them, and the command line."""
import itertools
import math
import os
import random

import pytest

from analysis.central_plan import central_plan, lower_bound, main, start_positions
from unit import REPO


def test_hand_computed_two_robots_three_waypoints():
    # A at (0, 0), B at (10, 0); waypoints 1 (0, 5), 2 (10, 5), 3 (10, 10). Greedy min-max:
    # 1 -> A (5 m; ties with 2 -> B go to the lower id), 2 -> B (5 m, A would need 15 m),
    # 3 -> B (10 m, A would need 5 + 11.18 m). Longest route 10 m at 2 m/s: 5 s.
    starts = {'A': (0.0, 0.0, 0.0), 'B': (10.0, 0.0, 0.0)}
    waypoints = {1: (0.0, 5.0, 0.0), 2: (10.0, 5.0, 0.0), 3: (10.0, 10.0, 0.0)}
    plan = central_plan(waypoints, starts, 2.0)
    assert plan['routes'] == {'A': [1], 'B': [2, 3]}
    assert plan['lengths'] == {'A': 5.0, 'B': 10.0}
    assert plan['makespan'] == 5.0
    # lower bound: farthest waypoint from its nearest start 10 m; work: MST of the waypoints and
    # the merged starts (5 + 5 + 5) / 2 robots = 7.5 m; the larger, 10 m, at 2 m/s
    assert plan['lower_bound'] == 5.0


def _optimum(waypoints, starts, speed):
    """Brute force: every split of the waypoints over the robots, every order of each route."""
    robots, ids = sorted(starts), sorted(waypoints)
    best = math.inf
    for owners in itertools.product(robots, repeat=len(ids)):
        longest = 0.0
        for r in robots:
            mine = [t for t, o in zip(ids, owners) if o == r]
            shortest = min(sum(math.dist(a, b) for a, b in zip([starts[r]] + [waypoints[t] for t in order],
                                                                 [waypoints[t] for t in order]))
                           for order in itertools.permutations(mine)) if mine else 0.0
            longest = max(longest, shortest)
        best = min(best, longest)
    return best / speed


@pytest.mark.parametrize('seed', range(12))
def test_between_the_lower_bound_and_the_brute_force_optimum(seed):
    rng = random.Random(seed)
    starts = {'r%d' % i: (rng.uniform(-5, 5), rng.uniform(-5, 5), -5.0) for i in range(2)}
    waypoints = {t: (rng.uniform(-50, 50), rng.uniform(-50, 50), -5.0) for t in range(6)}
    plan = central_plan(waypoints, starts, 0.5)
    best = _optimum(waypoints, starts, 0.5)
    assert plan['lower_bound'] <= best + 1e-9 <= plan['makespan'] + 2e-9
    assert sorted(t for r in plan['routes'].values() for t in r) == sorted(waypoints)
    # relocation only ever shortens the greedy plan
    assert plan['makespan'] <= central_plan(waypoints, starts, 0.5, relocate=False)['makespan'] + 1e-9
    assert lower_bound(waypoints, starts, 1.0) == pytest.approx(plan['lower_bound'] * 0.5)


def test_start_positions_are_the_simulators():
    sim = {'start_origin': [0.0, 0.0, -5.0], 'start_spacing': 3.0, 'start_positions': {'robot2': [9, 9, -1]}}
    assert start_positions(3, sim) == {'robot1': (0.0, 0.0, -5.0), 'robot2': (9.0, 9.0, -1.0),
                                       'robot3': (0.0, 6.0, -5.0)}


def test_bad_speed_is_refused():
    with pytest.raises(ValueError, match='speed must be a finite number > 0, got 0'):
        central_plan({1: (1.0, 0.0, 0.0)}, {'a': (0.0, 0.0, 0.0)}, 0)


def test_command_line_prints_the_makespan(capsys):
    assert main([os.path.join(REPO, 'config', 'missions', 'small.yaml'), '--agents', '2', '--speed', '1.0',
                 '--routes']) == 0
    out = capsys.readouterr().out
    assert out.startswith('mission small: 4 waypoints, 2 robots at 1 m/s: central plan makespan ')
    assert '  robot1: ' in out and '  robot2: ' in out
