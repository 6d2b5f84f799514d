"""Thesis 8, end to end in the batch runtime: on the Test 2 channel a state sent between agents
closer than min_dist arrives within one channel tick (the batch clock has no coarser step) and
none is lost, while links in the 7-20 m band congest."""
import json
import os
import subprocess

import pytest

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))


def _env():
    env = dict(os.environ)
    env['PATH'] = '/usr/bin:' + env.get('PATH', '')
    return env


@pytest.fixture(scope='module')
def test2_bag(tmp_path_factory):
    out = tmp_path_factory.mktemp('fidelity')
    bag = str(out / 'run.bag')
    cmd = 'source %s/build/setup.bash && rosrun adaptive_autonomy batch channel:=test2 agents:=3 seed:=0 ' \
          'time_limit:=200 bag:=%s' % (REPO, bag)
    proc = subprocess.run(['bash', '-c', cmd], env=_env(), capture_output=True, text=True, timeout=300)
    assert proc.returncode in (0, 1), proc.stderr[-2000:]
    return bag


def test_inside_min_dist_nothing_is_lost_or_late_and_the_band_congests(test2_bag):
    from analysis.bagreader import read_run
    from analysis import metrics
    run = read_run(test2_bag)
    got = metrics.state_delivery_by_band(run.state_relays, run.odom, run.agents, 7.0, 20.0,
                                         fixed={'BASE': (0.0, 0.0, 0.0)})
    inside, band = got['inside'], got['band']
    tick = float(run.scenario['channel_tick'])
    assert inside['offered'] > 100
    assert inside['lost'] == 0, json.dumps(got)
    assert inside['latency_max'] <= tick + 1e-6, json.dumps(got)
    # The band is where the thesis's channel is the bottleneck.
    assert band['offered'] > 100 and band['lost_share'] > 0.2
