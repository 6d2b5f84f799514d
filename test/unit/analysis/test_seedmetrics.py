"""analysis.seedmetrics: the per-seed numbers of the claims on hand-made RunData."""
import json

import pytest

from analysis import seedmetrics
from analysis.bagreader import RunData


def test_volatility_by_hand():
    s = [(0.0, 0.2), (10.0, 0.3), (20.0, 0.1), (35.0, 0.1)]
    # grid 0, 10, 20, 30 -> 0.2, 0.3, 0.1, 0.1: |changes| 0.1, 0.2, 0 -> mean 0.1
    assert seedmetrics.volatility(s, window=10.0, start=0.0) == pytest.approx(0.1)
    # from 15 s: grid 20, 30 -> 0.1, 0.1
    assert seedmetrics.volatility(s, window=10.0, start=15.0) == 0.0
    assert seedmetrics.volatility(s, window=10.0, start=60.0) is None      # fewer than two grid points
    assert seedmetrics.volatility([], 10.0, 0.0) is None


def test_pagerank_volatility_relative_to_an_even_share():
    pr = {'BASE': [(0.0, 0.5), (10.0, 0.5), (20.0, 0.5)], 'robot1': [(0.0, 0.4), (10.0, 0.6), (20.0, 0.4)]}
    v = seedmetrics.pagerank_volatility(pr, ['robot1'], window=10.0, start=0.0)
    assert v['per_agent'] == {'BASE': 0.0, 'robot1': pytest.approx(0.2)}
    assert v['mean'] == pytest.approx(0.1) and v['robots_mean'] == pytest.approx(0.2)
    assert v['relative'] == pytest.approx(0.2)        # 0.1 / (1/2)


def test_trust_volatility_counts_a_missing_entry_as_zero():
    trust = {'robot1': [(0.0, {'BASE': 1.0}), (10.0, {}), (20.0, {'BASE': 1.0})]}
    v = seedmetrics.trust_volatility(trust, window=10.0, start=0.0)
    assert v['per_agent']['robot1'] == pytest.approx(1.0) and v['mean'] == pytest.approx(1.0)


def test_convergence_first_within_settled_and_share():
    central = {'a': [(5.0, 0.5)], 'b': [(5.0, 0.5)]}
    own = {'a': [(0.0, 0.1), (6.0, 0.3), (7.0, 0.499), (8.0, 0.6), (9.0, 0.5), (10.0, 0.503)],
           'b': [(6.0, 0.2), (7.0, 0.2)]}
    c = seedmetrics.convergence(own, central, tolerance=0.01)
    a = c['per_agent']['a']
    # the sample at 0 s has no centralised value yet; within at 7, 9, 10 (|0.503-0.5| <= 0.005)
    assert a['samples'] == 5 and a['first_within'] == 7.0 and a['settled'] == 9.0
    assert a['share_within'] == pytest.approx(3 / 4)
    assert c['per_agent']['b']['first_within'] is None and c['per_agent']['b']['settled'] is None
    assert c['all_first_within'] is None and c['agents_within'] == 1
    c = seedmetrics.convergence({'a': own['a']}, central)
    assert c['all_first_within'] == 7.0 and c['all_settled'] == 9.0


def test_robot_spread_over_the_second_half():
    pr = {'robot1': [(0.0, 0.9), (60.0, 0.3), (100.0, 0.3)], 'robot2': [(0.0, 0.1), (60.0, 0.2), (100.0, 0.2)]}
    s = seedmetrics.robot_spread(pr, ['robot1', 'robot2'], 100.0)
    assert s['robots'] == {'robot1': pytest.approx(0.3), 'robot2': pytest.approx(0.2)}
    assert s['relative_spread'] == pytest.approx(0.1 / 0.25)


def status(t, agent, task, st, owner):
    return {'t': t, 'agent': agent, 'sender': agent, 'task': task, 'status': st, 'stamp': t,
            'owner': owner, 'authority': 0.3, 'bid': 0.1}


def test_busy_intervals_follow_the_robots_own_table():
    sts = [status(10, 'robot1', 1, 'assigned', 'robot1'),
           status(12, 'robot2', 1, 'assigned', 'robot1'),           # another agent's table: ignored
           status(15, 'robot1', 2, 'assigned', 'robot1'),
           status(20, 'robot1', 1, 'completed', 'robot1'),
           status(30, 'robot1', 2, 'assigned', 'robot2'),            # overturned: no longer ours
           status(40, 'robot1', 3, 'assigned', 'robot1')]
    assert seedmetrics.busy_intervals(sts, 'robot1') == [(10, True), (30, False), (40, True)]


def test_execution_time_starts_at_the_later_of_assignment_and_previous_completion():
    sts = [status(10, 'robot1', 1, 'assigned', 'robot1'), status(11, 'robot1', 2, 'assigned', 'robot1'),
           status(25, 'robot1', 1, 'completed', 'robot1'), status(40, 'robot1', 2, 'completed', 'robot1'),
           status(50, 'robot2', 3, 'assigned', 'robot2'), status(58, 'robot2', 3, 'completed', 'robot2')]
    comp = {'tasks': [{'task': 1, 'done_t': 25, 'done_by': 'robot1'}, {'task': 2, 'done_t': 40, 'done_by': 'robot1'},
                      {'task': 3, 'done_t': 58, 'done_by': 'robot2'}, {'task': 4, 'done_t': None, 'done_by': None}]}
    busy, since = seedmetrics.execution_times(sts, comp)
    assert busy == {1: 15, 2: 15, 3: 8} and since == {1: 15, 2: 29, 3: 8}


def _run():
    """Two robots and BASE for 100 s: robot1 busy 10-30 s far from robot2, idle near it after."""
    run = RunData(source='x', name='x', duration=100.0)
    run.agents = ['BASE', 'robot1', 'robot2']
    run.robots = ['robot1', 'robot2']
    run.odom = {'robot1': [(0.0, 0, 0, 0), (10.0, 10, 0, 0), (30.0, 2, 0, 0), (100.0, 2, 0, 0)],
                'robot2': [(0.0, 0, 0, 0), (100.0, 0, 0, 0)]}
    tab = {'BASE': {'robot1': 0.5, 'robot2': 0.5}, 'robot1': {'BASE': 0.5, 'robot2': 0.5},
           'robot2': {'BASE': 0.5, 'robot1': 0.5}}
    run.trust = {a: [(float(t), dict(tab[a])) for t in range(0, 101, 2)] for a in tab}
    run.pagerank = {a: [(float(t), 1 / 3 if t >= 30 else 0.05) for t in range(0, 101)] for a in tab}
    run.taskstatus = [status(10, 'robot1', 1, 'assigned', 'robot1'), status(30, 'robot1', 1, 'completed', 'robot1'),
                      status(31, 'BASE', 1, 'completed', 'robot1')]
    run.base_in_taskstatus = [{'t': 31, 'agent': 'BASE', 'sender': 'robot1', 'task': 1, 'status': 'completed',
                               'owner': 'robot1'}]
    run.scenario = {'bid_period': 8.0, 'auction_period': 2.0}
    return run


def test_compute_on_a_run():
    m = seedmetrics.compute(_run())
    json.dumps(m, allow_nan=False)
    conv = m['pagerank_convergence']
    # symmetric trust among three agents: the centralised PageRank is 1/3 each; own reaches it at 30 s
    assert conv['all_first_within'] == 30.0 and conv['share_within_mean'] == 1.0
    assert m['pagerank_spread']['relative_spread'] == pytest.approx(0.0)
    # from 60 s on nothing changes
    assert m['pagerank_volatility']['mean'] == 0.0 and m['trust_volatility']['mean'] == 0.0
    nn = m['nearest_neighbour']
    assert nn['busy_samples'] == 20 and nn['idle_samples'] == 2 * 101 - 20
    assert nn['busy_median'] > 5 and nn['idle_median'] == pytest.approx(2.0)
    ex = m['task_execution']
    assert ex['median'] == 20 and ex['round_period'] == 10.0 and ex['round_period_source'] == 'scenario'
    assert m['duplicates'] == {'tasks': 0, 'extra_completions': 0}


def test_compute_on_an_empty_run():
    m = seedmetrics.compute(RunData(source='x', name='x'))
    json.dumps(m, allow_nan=False)
    assert m['pagerank_volatility']['mean'] is None and m['pagerank_convergence']['all_first_within'] is None
    assert m['task_execution']['round_period'] == 20.0      # config/mission.yaml: 15 + 5
