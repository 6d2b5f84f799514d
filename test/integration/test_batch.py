"""The batch runner through its command line (nodes/batch): determinism, a verified small
mission, PageRank against the centralised one on Test 1, several seeds in parallel, the exit
statuses, and `make run RUNTIME=batch`'s path (scripts/experiment). Needs the built workspace."""
import json
import os
import subprocess

import networkx
import pytest
import rosbag

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))
BATCH = os.path.join(REPO, 'nodes', 'batch')
SMALL = os.path.join(REPO, 'config', 'missions', 'small.yaml')
AGENTS = ['BASE', 'robot1', 'robot2', 'robot3']


def batch(args, hash_seed=None, timeout=600):
    env = dict(os.environ)
    if hash_seed is not None:
        env['PYTHONHASHSEED'] = str(hash_seed)
    return subprocess.run(['/usr/bin/python3', BATCH] + args, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                          universal_newlines=True, timeout=timeout, env=env, cwd=REPO)


def messages(path):
    with rosbag.Bag(path) as bag:
        return [(topic, raw[1], t.to_nsec()) for topic, raw, t in bag.read_messages(raw=True)]


def read(path, topics):
    with rosbag.Bag(path) as bag:
        return [(topic, msg, t.to_sec()) for topic, msg, t in bag.read_messages(topics=topics)]


def test_one_seed_gives_one_bag_and_another_seed_another(tmp_path):
    """Every (topic, serialised message, record time) is equal for two runs of one seed, even
    under two different str hash seeds; seed 1 draws other losses and other send jitter."""
    args = ['channel:=test4', 'agents:=3', 'duration:=150']
    bags = {}
    for name, seed, hash_seed in (('a', 0, 1), ('b', 0, 2), ('c', 1, 1)):
        bags[name] = str(tmp_path / ('%s.bag' % name))
        proc = batch(args + ['seed:=%d' % seed, 'bag:=%s' % bags[name]], hash_seed=hash_seed)
        assert proc.returncode == 1, proc.stderr[-3000:]   # duration reached, not verified
    a, b, c = (messages(bags[k]) for k in 'abc')
    assert len(a) > 10000
    assert a == b
    other = [m for m in c if m[0] != '/scenario']
    assert other != [m for m in a if m[0] != '/scenario']
    # the send jitter of taskfeed (seeded by seed/agent/node) moves BASE's task broadcasts
    times = [[t for topic, _, t in bag if topic == '/BASE/out/task'] for bag in (a, c)]
    assert times[0] != times[1]

    def dropped(path):   # loss draws of the seeded channel: drops by the last ChannelStats
        stats = [m for _, m, _ in read(path, ['/channel/stats'])][-1]
        return sorted((l.src, l.dst, l.topic, l.dropped_msgs) for l in stats.links)
    assert dropped(bags['a']) != dropped(bags['c'])


def test_the_small_mission_on_test1_is_verified(tmp_path):
    bag = str(tmp_path / 'run.bag')
    proc = batch(['channel:=test1', 'agents:=3', 'mission:=%s' % SMALL, 'time_limit:=600', 'duration:=0',
                  'bag:=%s' % bag])
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert 'MISSION VERIFIED: 4 tasks, mission time' in proc.stdout
    from analysis.pipeline import analyse_bag
    m = analyse_bag(bag, str(tmp_path / 'out'))['metrics']
    assert m['verdict']['verified'] is True
    assert sorted(i for ids in m['mission']['task_ids_per_robot'].values() for i in ids) == [10, 11, 20, 21]
    assert m['config']['channel'] == 'test1'


@pytest.mark.filterwarnings("ignore::DeprecationWarning")   # networkx 2.8 on its own scipy path
def test_pagerank_on_test1_is_the_centralised_one_in_the_last_30_s(tmp_path):
    """Each agent's own PageRank, at every sample of the last 30 s of a 120 s run, is within 2 %
    of networkx's PageRank of the latest trust table of every agent."""
    bag = str(tmp_path / 'run.bag')
    proc = batch(['channel:=test1', 'agents:=3', 'duration:=120', 'bag:=%s' % bag])
    assert proc.returncode == 1, proc.stderr[-3000:]   # duration reached, not verified
    topics = ['/%s/TrustTable' % a for a in AGENTS] + ['/%s/MyPagerank' % a for a in AGENTS]
    tables, samples = {}, 0
    for topic, msg, t in read(bag, topics):
        if topic.endswith('/TrustTable'):
            tables[msg.id] = {e.id: e.value for e in msg.data}
            continue
        if t < 90.0:
            continue
        graph = networkx.DiGraph()
        graph.add_nodes_from(AGENTS)
        graph.add_weighted_edges_from((src, dst, w) for src, row in tables.items() for dst, w in row.items() if w > 0)
        central = networkx.pagerank(graph, alpha=0.85, tol=1e-12, max_iter=10000)
        agent = topic.split('/')[1]
        assert abs(msg.data - central[agent]) / central[agent] < 0.02, (agent, t, msg.data, central[agent])
        samples += 1
    assert samples >= 4 * 29


def test_several_seeds_in_parallel_write_a_bag_and_metrics_each(tmp_path):
    out = tmp_path / 'seeds'
    proc = batch(['channel:=test1', 'agents:=2', 'mission:=%s' % SMALL, 'time_limit:=600', 'duration:=0',
                  'seeds:=0,1', 'jobs:=2', 'out:=%s' % out])
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    summary = json.loads((out / 'seeds.json').read_text())
    assert [s['seed'] for s in summary['seeds']] == [0, 1]
    for seed in (0, 1):
        folder = out / ('seed%d' % seed)
        assert (folder / 'run.bag').is_file()
        metrics = json.loads((folder / 'metrics.json').read_text())
        assert metrics['verdict']['verified'] is True
        assert metrics['config']['seed'] == seed
    assert 'batch: 2 of 2 seed(s) verified' in proc.stdout


@pytest.mark.parametrize('args, line', [
    (['agents:=three'], 'agents:=three: not a whole number'),
    (['seeds:=5-1', 'out:=/tmp'], 'seeds:=5-1: not a seed list'),
    (['mission:=%s/test/data/bad_missions/cycle.yaml' % REPO], 'cycle'),
])
def test_a_bad_argument_or_mission_is_status_2_and_one_line(args, line):
    proc = batch(args + ['duration:=5'])
    assert proc.returncode == 2, proc.stdout + proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and line in lines[0], proc.stderr


def test_experiment_with_runtime_batch_writes_the_report(tmp_path):
    """`make run RUNTIME=batch`'s path: scripts/experiment with RUNTIME=batch."""
    out = tmp_path / 'run'
    env = dict(os.environ, RUNTIME='batch')
    proc = subprocess.run([os.path.join(REPO, 'scripts', 'experiment'), 'test1', str(out), 'agents:=2',
                           'mission:=%s' % SMALL, 'time_limit:=600'], stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, universal_newlines=True, timeout=600, env=env)
    assert proc.returncode == 0, proc.stdout[-3000:]
    assert 'MISSION VERIFIED' in proc.stdout and 'report at %s/report.md' % out in proc.stdout
    metrics = json.loads((out / 'metrics.json').read_text())
    assert metrics['verdict']['verified'] is True
    assert (out / 'report.md').is_file() and (out / 'run.log').stat().st_size > 0
    assert 'real-time factor' not in ''.join(m.data for _, m, _ in read(str(out / 'run.bag'), ['/scenario/progress']))
