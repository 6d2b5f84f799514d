"""The worked examples of docs/experiment.md and docs/extending.md run as written.

docs/experiment.md: every bash block after a ``<!-- worked example: NAME -->`` line is run as it
stands (``results/example`` replaced by a temporary folder): one batch run with the example mission
and fault file, verified, then analysed into metrics.json; two seeds with a ``set:=`` override,
both verified, summarised. docs/extending.md: the example node, trust source and bid rule of
docs/examples/ run in a whole batch scenario, each added by the node table edit the page shows.
Needs the built workspace."""
import json
import os
import re
import subprocess
from unittest import mock

import rosbag

from swarm_runtime import node_table
from swarm_runtime.batch.cli import scenario_values
from swarm_runtime.batch.runner import BatchRun
from unit.docs.examples import config_path, load

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))
EXAMPLE = os.path.join(REPO, 'config', 'missions', 'example.yaml')
FAULTS = os.path.join(REPO, 'config', 'faults', 'example_mission.yaml')
BLOCK = re.compile(r'^<!-- worked example: (?P<name>[\w-]+) -->\n```bash\n(?P<code>.*?)^```', re.M | re.S)


def page_blocks(page):
    return {m.group('name'): m.group('code') for m in BLOCK.finditer(open(os.path.join(REPO, 'docs', page)).read())}


def run_block(name, out):
    code = page_blocks('experiment.md')[name]
    assert 'results/example' in code
    proc = subprocess.run(['bash', '-e', '-c', code.replace('results/example', str(out))], cwd=REPO,
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True, timeout=900)
    assert proc.returncode == 0, proc.stdout[-3000:]
    return proc.stdout


def test_the_page_has_its_worked_examples():
    assert sorted(page_blocks('experiment.md')) == ['run', 'sweep']


def test_one_run_with_the_example_mission_and_faults_is_verified_and_analysed(tmp_path):
    out = run_block('run', tmp_path)
    assert 'MISSION VERIFIED: 7 tasks' in out
    metrics = json.loads((tmp_path / 'run' / 'metrics.json').read_text())
    assert metrics['verdict']['verified'] is True
    assert (tmp_path / 'run' / 'report.md').is_file()


def test_the_sweep_runs_every_seed_and_summarises_them(tmp_path):
    out = run_block('sweep', tmp_path)
    seeds = tmp_path / 'relay5' / 'test1' / 'seeds'
    listing = json.loads((seeds / 'seeds.json').read_text())
    assert listing['args']['set'] == '/*/statemessagemanagement/relay_threshold=5.0'
    assert [s['status'] for s in listing['seeds']] == [0, 0]
    for s in (0, 1):
        assert (seeds / ('seed%d' % s) / 'metrics.json').is_file()
    assert 'test1 2 seeds' in out
    summary = json.loads((tmp_path / 'relay5' / 'summary.json').read_text())
    assert sorted(summary['tests']['test1']['seeds']) == ['0', '1']


# -- docs/extending.md: the examples in a scenario ------------------------------------------

def batch(tmp_path, entries, bag=None):
    """A batch run of Test 1 with the example mission and the node table changed by ``entries``."""
    args = scenario_values(['channel:=test1', 'mission:=' + EXAMPLE, 'time_limit:=1500', 'duration:=0'])
    with mock.patch.dict(node_table.NODES, entries):
        run = BatchRun(args, bag=bag and str(tmp_path / bag), screen=open(os.devnull, 'w'))
        status = run.run()
    return run, status


def test_a_new_node_runs_in_every_robot(tmp_path):
    load('example_odometer')
    entry = node_table._node('example_odometer:OdometerNode', 'robot', [config_path('example_odometer')])
    run, status = batch(tmp_path, {'odometer': entry}, bag='odometer.bag')
    assert status == 0
    with rosbag.Bag(str(tmp_path / 'odometer.bag')) as bag:
        odometer = [m.data for _, m, _ in bag.read_messages(topics=['/robot1/odometer'])]
        path = [m.pose.pose.position for _, m, _ in bag.read_messages(topics=['/robot1/odom'])]
    steps = sum(((a.x - b.x) ** 2 + (a.y - b.y) ** 2 + (a.z - b.z) ** 2) ** 0.5 for a, b in zip(path, path[1:]))
    assert len(odometer) >= 90 and odometer == sorted(odometer)          # 1 Hz over a mission of ~90 s
    assert 5.0 < odometer[-1] <= steps + 1e-6 and odometer[-1] > 0.95 * steps
    assert all('/%s/odometer' % r in run.nodes for r in ('robot1', 'robot2', 'robot3'))
    assert '/BASE/odometer' not in run.nodes


def test_a_new_trust_source_adds_rewards_to_the_trust_path(tmp_path):
    load('example_proximity_trust')
    entry = node_table._node('example_proximity_trust:ProximityTrust', 'agent',
                             [config_path('example_proximity_trust')])
    _, status = batch(tmp_path, {}, bag='plain.bag')
    assert status == 0
    run, status = batch(tmp_path, {'proximitytrust': entry}, bag='proximity.bag')
    assert status == 0 and '/BASE/proximitytrust' in run.nodes
    counts = []
    for name in ('plain.bag', 'proximity.bag'):
        with rosbag.Bag(str(tmp_path / name)) as bag:
            counts.append(bag.get_message_count('/robot1/reward'))
    # one reward per near agent every 2 s on top of the state rewards (robots start 3 m apart)
    assert counts[1] > counts[0] + 40


def test_a_new_bid_rule_allocates_the_mission(tmp_path):
    module = load('example_bid_rule')
    entry = node_table.NODES['bidding']._replace(cls='example_bid_rule:LoadAwareBidding')
    run, status = batch(tmp_path, {'bidding': entry})
    assert status == 0
    assert all(isinstance(run.nodes['/%s/bidding' % r].core, module.LoadAwareBidder)
               for r in ('robot1', 'robot2', 'robot3'))
