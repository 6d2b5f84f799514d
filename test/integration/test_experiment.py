"""End to end through `make run`'s path (scripts/experiment): a short scenario with the small
mission runs, records a bag, and the analysis writes a report with every figure and the
monitor's verdict. Needs the built workspace (make test)."""
import json
import os
import subprocess

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))


def test_small_mission_report(tmp_path):
    out = tmp_path / 'run'
    mission = os.path.join(REPO, 'config', 'missions', 'small.yaml')
    proc = subprocess.run([os.path.join(REPO, 'scripts', 'experiment'), 'test1', str(out),
                           'agents:=2', 'speed:=5', 'mission:=%s' % mission, 'time_limit:=900'],
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True,
                          timeout=900)
    assert proc.returncode == 0, proc.stdout[-3000:]
    assert 'report at %s/report.md' % out in proc.stdout
    assert 'MISSION VERIFIED' in proc.stdout
    report = (out / 'report.md').read_text()
    metrics = json.loads((out / 'metrics.json').read_text())
    figures = ['pagerank.png', 'task_utility.png', 'nearest_neighbour.png',
               'trust_BASE.png', 'trust_robot1.png', 'trust_robot2.png']
    for name in figures:
        path = out / name
        assert path.is_file() and path.stat().st_size > 1000, name
        assert name in report
    assert metrics['verdict']['verified'] is True
    assert metrics['verdict']['text'].startswith('MISSION VERIFIED')
    assert 'MISSION VERIFIED' in report
    assert metrics['config']['channel'] == 'test1'
    assert sum(len(v) for v in metrics['mission']['task_ids_per_robot'].values()) >= 4
    # The recorder was subscribed to every topic before sim time started (swarm_runtime.ros_runtime
    # wait_for_nodes, scripts/record_when_ready): the first releases and states are in the bag.
    import rosbag
    with rosbag.Bag(str(out / 'run.bag')) as bag:
        first = {}
        for topic, _, t in bag.read_messages(topics=['/BASE/task', '/robot1/state', '/BASE/TrustTable']):
            first.setdefault(topic, t.to_sec())
    assert set(first) == {'/BASE/task', '/robot1/state', '/BASE/TrustTable'}, first
    assert max(first.values()) < 5.0, first   # a late recorder started 7-90 s in
