"""The queue discipline through the batch runner: set:=/globalsync/queue_discipline=per_topic
reaches the channel of a saturated Test 4 run (2 AUVs, 60 sim s) and changes its queue drops.
Needs the built workspace."""
import os
import subprocess

import rosbag
import yaml

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))
BATCH = os.path.join(REPO, 'nodes', 'batch')
ARGS = ['channel:=test4', 'agents:=2', 'seed:=0', 'duration:=60']


def run(bag, *extra):
    proc = subprocess.run(['/usr/bin/python3', BATCH] + ARGS + ['bag:=%s' % bag] + list(extra),
                          stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True,
                          timeout=300, cwd=REPO)
    assert proc.returncode == 1, proc.stderr[-3000:]   # duration reached, not verified
    with rosbag.Bag(bag) as b:
        stats = [m for _, m, _ in b.read_messages(topics=['/channel/stats'])]
        scenario = [m.data for _, m, _ in b.read_messages(topics=['/scenario'])]
    return stats, scenario


def link_queues(stats):
    """The largest number of messages waiting on one link (all topics) in any stats message."""
    top = 0
    for m in stats:
        per = {}
        for ln in m.links:
            per[(ln.src, ln.dst)] = per.get((ln.src, ln.dst), 0) + ln.queue_length
        top = max([top] + list(per.values()))
    return top


def test_per_topic_reaches_the_channel_and_changes_the_drops(tmp_path):
    default, _ = run(str(tmp_path / 'default.bag'))
    per_topic, scenario = run(str(tmp_path / 'per_topic.bag'), 'set:=/globalsync/queue_discipline=per_topic')
    assert yaml.safe_load(scenario[0])['overrides'] == {'/globalsync/queue_discipline': 'per_topic'}
    drops = [sorted((ln.src, ln.dst, ln.topic, ln.dropped_queue) for ln in s[-1].links) for s in (default, per_topic)]
    assert sum(d[-1] for d in drops[0]) > 0                      # saturated: full queues drop
    assert drops[0] != drops[1]
    # one shared queue of max_queue (20) per link against one of 20 per topic
    assert link_queues(default) <= 20 < link_queues(per_topic)
