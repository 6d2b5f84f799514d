"""An invalid mission file stops the scenario at once: taskfeed (and the monitor) print one line
naming the file and the task, the launch ends before sim time starts, and scripts/run_scenario
exits 2. One case per rule of the issue (cycle, unknown parent or child, duplicate id, bad weight,
missing position, position outside the area) plus a missing file. Needs the built workspace."""
import os
import subprocess
import time

import pytest

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))
RUNNER = os.path.join(REPO, 'scripts', 'run_scenario')
BAD = os.path.join(REPO, 'test', 'data', 'bad_missions')


def run(tmp_path, mission):
    start = time.time()
    proc = subprocess.run([RUNNER, 'agents:=1', 'duration:=30', 'mission:=%s' % mission],
                          cwd=str(tmp_path), stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          timeout=180, universal_newlines=True)
    return proc.returncode, proc.stdout, time.time() - start


@pytest.mark.parametrize('name, expected', [
    ('cycle', 'task 1: cycle 1 -> 2 -> 1'),
    ('unknown_child', 'task 1: unknown child 99'),
    ('unknown_parent', 'task 10: unknown parent 42'),
    ('duplicate_id', 'task 10: duplicate id'),
    ('weight_nonpositive', 'task 10: weight must be a finite number > 0, got 0'),
    ('weight_nonfinite', 'task 10: weight must be a finite number > 0, got inf'),
    ('missing_position', 'task 10: a simple task (no children) needs a position'),
    ('position_outside_area', 'task 10: position [150, 0, -5] is outside the area'),
])
def test_invalid_mission_stops_launch(tmp_path, name, expected):
    path = os.path.join(BAD, name + '.yaml')
    code, out, wall = run(tmp_path, path)
    assert code == 2, out[-3000:]
    lines = [l for l in out.splitlines() if expected in l and name + '.yaml' in l]
    assert lines, out[-3000:]
    assert any('/BASE/taskfeed' in l for l in lines), out[-3000:]
    # Nothing ran: no mission progress, the clock never reached its duration, and the whole run
    # was quick. (The clock may still log 'nodes ready' when the shutdown interrupts its wait.)
    assert 'monitor: sim' not in out and 'reached duration' not in out
    assert wall < 120


def test_missing_mission_file_stops_launch(tmp_path):
    code, out, _ = run(tmp_path, str(tmp_path / 'nope.yaml'))
    assert code == 2
    assert any('nope.yaml: file not found' in l for l in out.splitlines()), out[-3000:]
