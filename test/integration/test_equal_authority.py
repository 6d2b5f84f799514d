"""A tie in authority (task_allocation/authority.py), through the batch runner: in Test 4 seed 2
BASE and robot3 decide task 205 for different owners at the same float32 authority. The thesis's
strict rule (the default, equal_authority keep) leaves robot1 and robot3 each believing the other
owns the task, so it is never done; the tie-break option settles every table on one owner.
Needs the built workspace."""
import os
import subprocess

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))
BATCH = os.path.join(REPO, 'nodes', 'batch')
OPTION = os.path.join(REPO, 'config', 'options', 'equal_authority.yaml')


def batch(args):
    return subprocess.run(['/usr/bin/python3', BATCH, 'channel:=test4', 'agents:=3', 'seed:=2', 'duration:=0',
                           'time_limit:=650'] + args, stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, universal_newlines=True, timeout=300, cwd=REPO)


def test_a_tie_splits_the_tables_unless_the_tie_break_settles_it():
    strict = batch([])
    assert strict.returncode == 1, strict.stdout
    assert 'Unfinished tasks: 205' in strict.stdout and 'MISSION NOT VERIFIED: 23 of 24 tasks' in strict.stdout
    settled = batch(['mode:=' + OPTION])
    assert settled.returncode == 0 and 'MISSION VERIFIED: 24 tasks' in settled.stdout, settled.stdout
