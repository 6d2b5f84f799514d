"""The energy model and energy-aware allocation through the batch runner: one robot on the small
mission with a battery too small for it (0.05 % of 1 kWh: ~75 s at 0.5 m/s). With the energy model
alone it runs out on its route, farther than home_radius from BASE (stranded); energy-aware, it
comes home in time, releasing its unfinished tasks, and runs out at BASE instead. Needs the built
workspace; two batch runs of ~15 s each."""
import math
import os
import subprocess

import rosbag

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))
BATCH = os.path.join(REPO, 'nodes', 'batch')
SMALL = os.path.join(REPO, 'config', 'missions', 'small.yaml')
SET = ('/vehicle_simulator/start_charge=0.05,/vehicle_simulator/home_radius=6,/*/bidding/home_radius=6,'
       '/*/bidding/energy_reserve=0.05')


def batch(mode, bag):
    return subprocess.run(['/usr/bin/python3', BATCH, 'channel:=test1', 'agents:=1', 'seed:=0', 'duration:=0',
                           'time_limit:=200', 'mission:=' + SMALL, 'mode:=config/options/%s.yaml' % mode,
                           'set:=' + SET, 'bag:=%s' % bag], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          universal_newlines=True, timeout=300, cwd=REPO)


def read(bag):
    out = {'home': [], 'released': [], 'last': None}
    with rosbag.Bag(str(bag)) as b:
        for topic, msg, t in b.read_messages(topics=['/robot1/home', '/robot1/energy_released', '/robot1/odom']):
            if topic == '/robot1/home':
                out['home'].append((t.to_sec(), msg.data))
            elif topic == '/robot1/energy_released':
                out['released'].append(msg.data)
            else:
                p = msg.pose.pose.position
                out['last'] = (p.x, p.y, p.z)
    return out


def test_without_the_option_the_robot_strands_with_it_comes_home(tmp_path):
    off = batch('energy_model', tmp_path / 'off.bag')
    assert off.returncode == 1, off.stdout
    assert 'robot1 ran out of energy' in off.stdout and '(stranded)' in off.stdout, off.stdout
    assert 'monitor: Energy: 1 robot stranded (robot1 ' in off.stdout, off.stdout
    seen = read(tmp_path / 'off.bag')
    assert seen['home'] == [] and seen['released'] == []
    assert math.dist(seen['last'], (0.0, 0.0, 0.0)) > 6.0

    on = batch('energy', tmp_path / 'on.bag')
    assert on.returncode == 1, on.stdout      # the battery is too small for the whole mission either way
    assert 'monitor: Energy: 0 robots stranded; 1 out of energy at BASE (robot1)' in on.stdout, on.stdout
    seen = read(tmp_path / 'on.bag')
    assert [d for _, d in seen['home']] == [True]
    assert seen['released'] and len(set(seen['released'])) == len(seen['released'])
    assert math.dist(seen['last'], (0.0, 0.0, 0.0)) <= 6.0
