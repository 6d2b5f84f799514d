"""Parity of the two runtimes: the small mission on Test 1, once live (scripts/run_scenario, one
process per node, speed 5, niced) and once in batch. Both are verified, the same tasks are
completed, and each agent's PageRank, averaged from 30 s sim to the end of the shorter run, is
within PAGERANK_TOL of the other runtime's. Why a tolerance at all: live sim time moves in
0.05 s clock steps and every node's timers start when its process happens to come up, so the
two runs send their trust tables at other instants; measured: at most 5.4 % apart (robot3),
the others 1-3 %, and 10.3 % (robot1) once with the machine overloaded (load ~30), hence 15 %.
A runtime that lost trust traffic would sit near the floor (1-d)/N = 0.0375, far outside it.
Needs the built workspace; about a minute of wall time."""
import os
import subprocess

import rosbag

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))
SMALL = os.path.join(REPO, 'config', 'missions', 'small.yaml')
ARGS = ['channel:=test1', 'agents:=3', 'seed:=0', 'mission:=%s' % SMALL, 'time_limit:=600', 'duration:=0']
PAGERANK_TOL = 0.15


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
    """Every agent's mean PageRank from 30 s to the end agrees within PAGERANK_TOL."""
    a, b = pageranks(live_bag), pageranks(batch_bag)
    assert sorted(a) == sorted(b) == ['BASE', 'robot1', 'robot2', 'robot3']
    end = min(max(t for t, _ in a['BASE']), max(t for t, _ in b['BASE']))
    assert end > 40.0
    for agent in sorted(a):
        x = [v for t, v in a[agent] if 30.0 <= t <= end]
        y = [v for t, v in b[agent] if 30.0 <= t <= end]
        assert len(x) > 5 and len(y) > 5
        mean_live, mean_batch = sum(x) / len(x), sum(y) / len(y)
        assert abs(mean_live - mean_batch) / mean_batch < PAGERANK_TOL, (agent, mean_live, mean_batch)
