"""The verdict decides the exit status, in both runtimes and both live layouts: 0 only for
MISSION VERIFIED; 1 when the run ends by time_limit or by duration unverified (the clock's
status follows the monitor's latched verdict, swarm_main.nodes.clock.Clock.end_status); a
warning at start when time_limit exceeds duration. Needs the built workspace (batch: a few
seconds a run; each live run about 30 s wall)."""
import os
import re
import subprocess

import pytest

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))
BATCH = os.path.join(REPO, 'nodes', 'batch')
RUNNER = os.path.join(REPO, 'scripts', 'run_scenario')
FAULTS = os.path.join(REPO, 'config', 'faults', 'lose_robot2.yaml')
WARNING = 'exceeds duration'


def run(cmd, tmp_path, timeout=300):
    return subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True,
                          timeout=timeout, cwd=str(tmp_path))


def test_batch_verified_is_0_and_a_verdict_that_reached_the_clock_at_duration_too(tmp_path):
    verified = run([BATCH, 'channel:=test1', 'duration:=0', 'time_limit:=3000'], tmp_path)
    assert verified.returncode == 0, verified.stderr[-2000:]
    assert WARNING not in verified.stderr
    mission_time = float(re.search(r'MISSION VERIFIED: 24 tasks, mission time ([\d.]+) s', verified.stdout).group(1))
    # duration falls in the monitor's linger (config/mission.yaml linger: 1 s) after the verdict:
    # the clock ends the run, and the verdict it has heard is MISSION VERIFIED.
    at_duration = run([BATCH, 'channel:=test1', 'duration:=%.2f' % (mission_time + 0.5)], tmp_path)
    assert at_duration.returncode == 0, at_duration.stderr[-2000:]
    assert 'clock: reached duration' in at_duration.stdout and 'MISSION VERIFIED' in at_duration.stdout


def test_batch_that_stops_at_the_default_duration_unverified_is_1_with_a_warning(tmp_path):
    """The reported case: time_limit:=1200 over the launch's default duration of 600 s."""
    proc = run([BATCH, 'channel:=test1', 'faults:=%s' % FAULTS, 'time_limit:=1200'], tmp_path)
    assert proc.returncode == 1, proc.stderr[-2000:]
    assert 'MISSION NOT VERIFIED: 21 of 24 tasks after 600.0 s' in proc.stdout
    assert 'time_limit:=1200 exceeds duration:=600' in proc.stderr.splitlines()[0]


def test_batch_at_time_limit_unverified_is_1_and_several_seeds_give_the_largest(tmp_path):
    proc = run([BATCH, 'channel:=test1', 'faults:=%s' % FAULTS, 'duration:=0', 'time_limit:=700'], tmp_path)
    assert proc.returncode == 1 and 'MISSION NOT VERIFIED: 21 of 24 tasks after 700.0 s' in proc.stdout
    assert WARNING not in proc.stderr
    seeds = run([BATCH, 'channel:=test1', 'duration:=40', 'time_limit:=0', 'seeds:=0-1', 'jobs:=1',
                 'out:=%s' % (tmp_path / 'seeds')], tmp_path)
    assert seeds.returncode == 1 and 'batch: 0 of 2 seed(s) verified' in seeds.stdout, seeds.stdout[-2000:]


@pytest.mark.parametrize('layout', ['node', 'agent'])
def test_live_run_that_reaches_duration_unverified_is_1(tmp_path, layout):
    proc = run([RUNNER, 'channel:=test1', 'duration:=20', 'speed:=5', 'layout:=%s' % layout,
                'time_limit:=100'], tmp_path)
    assert proc.returncode == 1, proc.stdout[-2000:] + proc.stderr[-2000:]
    assert 'run_scenario: status 1, the clock reached duration, MISSION NOT VERIFIED' in proc.stdout
    assert 'monitor: MISSION NOT VERIFIED: 0 of 24 tasks after 20.0 s' in proc.stdout
    assert 'time_limit:=100 exceeds duration:=20' in proc.stderr.splitlines()[0]
