"""auv_speed:= in a batch run: the robots move at that top speed, the finish-time bids assume it,
and /scenario records it (Test 1, small mission, improved mode: bid_rule finish_time). Needs the
built workspace; a few seconds."""
import math
import os
import subprocess

import rosbag
import yaml

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))
BATCH = os.path.join(REPO, 'nodes', 'batch')
SMALL = os.path.join(REPO, 'config', 'missions', 'small.yaml')
ROBOTS = ('robot1', 'robot2')


def odometry(bag, robot):
    """[(t, (x, y, z), speed)] of a robot's odometry."""
    return [(t.to_sec(), (m.pose.pose.position.x, m.pose.pose.position.y, m.pose.pose.position.z),
             m.twist.twist.linear.x) for _, m, t in bag.read_messages(topics=['/%s/odom' % robot])]


def position_at(odom, when):
    """The odometry position at sim time `when`, linear between the two samples around it."""
    for (t0, p0, _), (t1, p1, _) in zip(odom, odom[1:]):
        if t0 <= when <= t1:
            f = 0.0 if t1 == t0 else (when - t0) / (t1 - t0)
            return tuple(a + f * (b - a) for a, b in zip(p0, p1))
    raise AssertionError('no odometry around %s s' % when)


def test_robots_move_at_auv_speed_and_bids_assume_it(tmp_path):
    path = str(tmp_path / 'run.bag')
    proc = subprocess.run(['/usr/bin/python3', BATCH, 'channel:=test1', 'agents:=2', 'mission:=' + SMALL,
                           'mode:=improved', 'auv_speed:=1.5', 'time_limit:=300', 'duration:=0', 'bag:=' + path],
                          stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True,
                          timeout=300, cwd=REPO)
    assert proc.returncode == 0, proc.stderr[-3000:]
    with rosbag.Bag(path) as bag:
        scenario = yaml.safe_load(next(bag.read_messages(topics=['/scenario']))[1].data)
        tasks = {m.id: (m.position.x, m.position.y, m.position.z)
                 for _, m, _ in bag.read_messages(topics=['/BASE/out/task'])}
        odom = {r: odometry(bag, r) for r in ROBOTS}
        bids = {r: [m for _, m, _ in bag.read_messages(topics=['/%s/out/bid' % r]) if m.sender == r]
                for r in ROBOTS}
    assert scenario['auv_speed'] == 1.5
    for robot in ROBOTS:
        # top speed 1.5 m/s, reached, never exceeded (odometry every 0.2 s)
        assert abs(max(s for _, _, s in odom[robot]) - 1.5) < 1e-9
        steps = [math.dist(p0, p1) / (t1 - t0) for (t0, p0, _), (t1, p1, _) in zip(odom[robot], odom[robot][1:])]
        assert max(steps) <= 1.5 + 1e-6 and max(steps) > 1.4
        # the first bid (empty route) is -(now + distance / bid_speed): the speed it implies is 1.5
        first = bids[robot][0]
        now = first.stamp.to_sec()
        distance = math.dist(position_at(odom[robot], now), tasks[first.id])
        implied = distance / (-first.bid - now)
        assert abs(implied - 1.5) < 0.02 * 1.5, (robot, first, implied)
