"""Parity of the two runtimes: the small mission on Test 1, once live (scripts/run_scenario, one
process per node, speed 5, niced) and once in batch. Both are verified, the same tasks are
completed, and the agents' PageRanks, each averaged from 30 s sim to the end of the shorter run,
agree in two ways:
  * their sum (how far the distributed PageRank has converged from the floor) within SUM_TOL;
  * each agent's own mean within AGENT_TOL.
Why two tolerances: Test 1 loses nothing, so batch gives the same numbers for every seed, but live
sim time moves in 0.05 s clock steps and every node's timers start when its process happens to
come up, so state syncs arrive at other instants, the trust values differ and the PageRank mass is
shared out differently between the agents. Measured over 13 live runs (4 of them with two CPU hogs
beside them) against batch: the sum within 0.6 %, each agent at most 13.1 % apart, and 15.1 %
(robot1) once in a CI run. A runtime that lost one agent's trust traffic would put it near the floor
(1-d)/N = 0.0375 (84 % below), one that lost all of it the sum near 0.15.
Needs the built workspace; about a minute of wall time."""
import os
import subprocess

import rosbag

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))
SMALL = os.path.join(REPO, 'config', 'missions', 'small.yaml')
ARGS = ['channel:=test1', 'agents:=3', 'seed:=0', 'mission:=%s' % SMALL, 'time_limit:=600', 'duration:=0']
SUM_TOL = 0.02
AGENT_TOL = 0.25


def run(command, bag, timeout):
    proc = subprocess.run(['nice', '-n', '10'] + command + ARGS + ['bag:=%s' % bag], stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, universal_newlines=True, timeout=timeout, cwd=REPO)
    assert proc.returncode == 0, proc.stdout[-3000:]
    return proc.stdout


def completed(bag, outdir):
    from analysis.pipeline import analyse_bag
    m = analyse_bag(bag, outdir)['metrics']
    assert m['verdict']['verified'] is True
    return sorted(i for ids in m['mission']['task_ids_per_robot'].values() for i in ids)


def pageranks(bag):
    out = {}
    with rosbag.Bag(bag) as b:
        for topic, msg, t in b.read_messages():
            if topic.endswith('/MyPagerank'):
                out.setdefault(topic.split('/')[1], []).append((t.to_sec(), msg.data))
    return out


def test_live_and_batch_agree_on_the_small_mission(tmp_path):
    live_bag, batch_bag = str(tmp_path / 'live.bag'), str(tmp_path / 'batch.bag')
    live = run([os.path.join(REPO, 'scripts', 'run_scenario'), 'speed:=5'], live_bag, 300)
    batch = run(['/usr/bin/python3', os.path.join(REPO, 'nodes', 'batch')], batch_bag, 300)
    assert 'MISSION VERIFIED: 4 tasks' in live and 'MISSION VERIFIED: 4 tasks' in batch
    assert completed(live_bag, str(tmp_path / 'live')) == completed(batch_bag, str(tmp_path / 'batch')) \
        == [10, 11, 20, 21]
    assert_pageranks_agree(live_bag, batch_bag)


def assert_pageranks_agree(live_bag, batch_bag):
    """The agents' mean PageRanks from 30 s to the end: their sums within SUM_TOL, each agent's
    within AGENT_TOL."""
    a, b = pageranks(live_bag), pageranks(batch_bag)
    assert sorted(a) == sorted(b) == ['BASE', 'robot1', 'robot2', 'robot3']
    end = min(max(t for t, _ in a['BASE']), max(t for t, _ in b['BASE']))
    assert end > 40.0
    means = {}
    for agent in sorted(a):
        x = [v for t, v in a[agent] if 30.0 <= t <= end]
        y = [v for t, v in b[agent] if 30.0 <= t <= end]
        assert len(x) > 5 and len(y) > 5
        means[agent] = (sum(x) / len(x), sum(y) / len(y))
    sum_live, sum_batch = (sum(m[i] for m in means.values()) for i in (0, 1))
    assert abs(sum_live - sum_batch) / sum_batch < SUM_TOL, ('sum', sum_live, sum_batch)
    for agent, (mean_live, mean_batch) in sorted(means.items()):
        assert abs(mean_live - mean_batch) / mean_batch < AGENT_TOL, (agent, mean_live, mean_batch)
