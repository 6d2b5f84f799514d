"""The modem channel (config/channels/micromodem.yaml) in the batch runner: a short run of the
small mission gives the same bag twice with one seed, publishes /channel/modem_stats with no
collision under TDMA, and codec:=ros is refused with one line and status 2."""
import os
import subprocess

import rosbag

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))
BATCH = os.path.join(REPO, 'nodes', 'batch')
SMALL = os.path.join(REPO, 'config', 'missions', 'small.yaml')


def batch(args, timeout=300):
    return subprocess.run(['/usr/bin/python3', BATCH] + args, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                          universal_newlines=True, timeout=timeout, cwd=REPO)


def messages(path):
    with rosbag.Bag(path) as bag:
        return [(topic, raw[1], t.to_nsec()) for topic, raw, t in bag.read_messages(raw=True)]


def test_a_micromodem_run_repeats_and_publishes_modem_stats(tmp_path):
    bags = [str(tmp_path / ('%s.bag' % k)) for k in 'ab']
    for bag in bags:
        proc = batch(['channel:=micromodem', 'mission:=' + SMALL, 'seed:=0', 'time_limit:=1000',
                      'duration:=0', 'bag:=' + bag])
        assert proc.returncode == 0, proc.stderr[-3000:]   # the small mission is verified
    a, b = (messages(p) for p in bags)
    assert a == b
    with rosbag.Bag(bags[0]) as bag:
        stats = [m for _, m, _ in bag.read_messages(topics=['/channel/modem_stats'])]
    assert stats and stats[-1].mac == 'tdma'
    last = stats[-1].links
    assert sum(ln.packets for ln in last) > 0
    assert sum(ln.dropped_collision + ln.dropped_half_duplex for ln in last) == 0
    assert all(0 < ln.bytes_used <= ln.bytes_capacity for ln in last)


def test_codec_ros_is_refused_on_a_modem_channel(tmp_path):
    proc = batch(['channel:=micromodem', 'codec:=ros', 'mission:=' + SMALL, 'duration:=10',
                  'bag:=' + str(tmp_path / 'x.bag')])
    assert proc.returncode == 2, proc.stderr[-3000:]
    lines = [ln for ln in proc.stderr.splitlines() if 'codec' in ln]
    assert len(lines) == 1 and "parameter ~codec: invalid value 'ros' with model modem" in lines[0], proc.stderr
