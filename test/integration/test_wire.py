"""The wire format through the batch runner: Test 2 with the compact codec and authenticated frames
still verifies the (small) mission, and the intruder of config/faults/intruder.yaml gets none of
its frames accepted with auth on. Needs the built workspace; each run takes well under a minute."""
import os
import subprocess

import rosbag
import yaml

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))
BATCH = os.path.join(REPO, 'nodes', 'batch')
SMALL = os.path.join(REPO, 'config', 'missions', 'small.yaml')
INTRUDER = os.path.join(REPO, 'config', 'faults', 'intruder.yaml')


def batch(args):
    return subprocess.run(['/usr/bin/python3', BATCH] + args, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                          universal_newlines=True, timeout=600, cwd=REPO)


def last(bag_path, topic):
    out = None
    with rosbag.Bag(bag_path) as bag:
        for _, msg, _ in bag.read_messages(topics=[topic]):
            out = msg
    return out


def first_completions(bag_path):
    """(first time BASE heard each task completed, first time a robot completed it)."""
    base, truth = {}, {}
    with rosbag.Bag(bag_path) as bag:
        for topic, msg, t in bag.read_messages():
            if topic == '/BASE/in/taskstatus' and msg.status == 'completed':
                base.setdefault(msg.id, t.to_sec())
            elif topic.startswith('/robot') and topic.endswith('/completed'):
                truth.setdefault(msg.id, t.to_sec())
    return base, truth


def test_test2_compact_authenticated_verifies_the_mission(tmp_path):
    bag = str(tmp_path / 'run.bag')
    proc = batch(['channel:=test2', 'agents:=3', 'seed:=0', 'mission:=' + SMALL, 'time_limit:=600',
                  'codec:=compact', 'auth:=true', 'bag:=' + bag])
    assert proc.returncode == 0, proc.stderr[-3000:] + proc.stdout[-2000:]
    assert 'MISSION VERIFIED' in last(bag, '/BASE/mission_status').data
    assert (tmp_path / 'keys.yaml').exists()
    stats = last(bag, '/channel/stats')
    state = [ln for ln in stats.links if ln.topic == 'state' and ln.delivered_msgs]
    assert state and all(ln.delivered_bytes == 32 * ln.delivered_msgs for ln in state)
    assert sum(ln.dropped_bad_tag + ln.dropped_unknown_sender + ln.dropped_undecodable for ln in stats.links) == 0


def test_intruder_gets_no_frame_accepted_with_auth(tmp_path):
    bag = str(tmp_path / 'run.bag')
    proc = batch(['channel:=test2', 'agents:=3', 'seed:=0', 'mission:=' + SMALL, 'time_limit:=600',
                  'codec:=compact', 'auth:=true', 'faults:=' + INTRUDER, 'bag:=' + bag])
    assert proc.returncode == 0, proc.stderr[-3000:] + proc.stdout[-2000:]
    summary = yaml.safe_load(last(bag, '/channel/adversary').data)
    assert summary['intruder_sent']['forged'] > 0 and summary['intruder_sent']['replay'] > 0
    assert summary['intruder_accepted']['forged'] == 0
    assert 'MISSION VERIFIED' in last(bag, '/BASE/mission_status').data
    base, truth = first_completions(bag)
    assert base and all(task in truth and truth[task] <= t for task, t in base.items())
    stats = last(bag, '/channel/stats')
    from_intruder = [ln for ln in stats.links if ln.src == 'intruder']
    assert sum(ln.dropped_bad_tag for ln in from_intruder) > 0
    assert sum(ln.dropped_unknown_sender for ln in from_intruder) > 0


RECEIVER = os.path.join(REPO, 'config', 'options', 'receiver_authority.yaml')


def decisions_of(bag_path, decider, receivers=('robot1', 'robot3', 'BASE')):
    """Authorities of ``decider``'s decisions as the receivers' authority nodes accepted them."""
    topics = ['/%s/taskstatus' % r for r in receivers]
    with rosbag.Bag(bag_path) as bag:
        return [msg.authority for _, msg, _ in bag.read_messages(topics=topics)
                if msg.status == 'assigned' and msg.sender == decider]


def test_receiver_authority_in_the_authority_node_bounds_a_selfish_claim(tmp_path):
    faults = tmp_path / 'claim.yaml'
    faults.write_text(yaml.safe_dump({'faults': [{'selfish': 'robot2', 'strategy': 'claim', 'from': 0}]}))
    got = {}
    for mode in ('faithful', RECEIVER):
        bag = str(tmp_path / ('%s.bag' % ('recv' if mode == RECEIVER else 'claimed')))
        proc = batch(['channel:=test2', 'agents:=3', 'seed:=0', 'mission:=' + SMALL, 'time_limit:=600',
                      'codec:=compact', 'auth:=true', 'faults:=' + str(faults), 'mode:=' + mode, 'bag:=' + bag])
        assert proc.returncode == 0, proc.stderr[-3000:] + proc.stdout[-2000:]
        got[mode] = decisions_of(bag, 'robot2')
    assert got['faithful'] and all(a == 1.0 for a in got['faithful'])   # the claim reaches every table
    assert got[RECEIVER] and all(a < 0.9 for a in got[RECEIVER])        # each receiver's own PageRank
