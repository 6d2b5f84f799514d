"""Config errors stop the scenario at once, with one line naming the parameter and the value,
and a non-zero status from scripts/run_scenario. Needs the built workspace (make test)."""
import os
import subprocess

import pytest

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))
RUNNER = os.path.join(REPO, 'scripts', 'run_scenario')


def run(tmp_path, *args):
    proc = subprocess.run([RUNNER, 'agents:=1', 'duration:=30'] + list(args), cwd=str(tmp_path),
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=180,
                          universal_newlines=True)
    return proc.returncode, proc.stdout


CHANNEL_BASE = {'min_dist': 7, 'max_dist': 20, 'max_bps': 1000, 'max_loss': 0.1}


@pytest.mark.parametrize('override, expected', [
    ({'max_bps': -5}, 'parameter ~max_bps: invalid value -5'),
    ({'min_dist': 30}, 'parameter min_dist: invalid value 30'),
    ({'max_loss': 1.5}, 'parameter ~max_loss: invalid value 1.5'),
    ({'fixed_positions': {'robot9': [0, 0, 0]}}, "parameter ~fixed_positions: unknown agent name 'robot9'"),
])
def test_bad_channel_config_stops_launch(tmp_path, override, expected):
    import yaml
    cfg = dict(CHANNEL_BASE, **override)
    path = tmp_path / 'channel.yaml'
    path.write_text(yaml.safe_dump(cfg))
    code, out = run(tmp_path, 'channel:=%s' % path)
    assert code == 2, out[-2000:]
    lines = [l for l in out.splitlines() if expected in l]
    assert lines, out[-2000:]
    # Nothing ran: the clock never started sim time.
    assert 'reached duration' not in out


def test_missing_config_file_stops_launch(tmp_path):
    code, out = run(tmp_path, 'channel:=%s' % (tmp_path / 'nope.yaml'))
    assert code == 2
    assert 'nope.yaml' in out and 'does not exist' in out


def test_unknown_channel_name_stops_launch(tmp_path):
    code, out = run(tmp_path, 'channel:=test9')
    assert code == 2 and 'test9.yaml' in out
