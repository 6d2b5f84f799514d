"""`mode:=improved` (the improved mode's preset) on Test 1 through the batch runner: the small mission
reaches the verdict, and the thesis 8.4 counting finds no wrong winner. Needs the built workspace."""
import json
import os
import subprocess

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))
BATCH = os.path.join(REPO, 'nodes', 'batch')
SMALL = os.path.join(REPO, 'config', 'missions', 'small.yaml')


def test_improved_mode_on_test1_is_verified_with_no_wrong_winner(tmp_path):
    proc = subprocess.run(['/usr/bin/python3', BATCH, 'channel:=test1', 'agents:=3', 'seeds:=0',
                           'out:=%s' % tmp_path, 'jobs:=1', 'mission:=%s' % SMALL, 'time_limit:=600',
                           'mode:=improved'], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          universal_newlines=True, timeout=600, cwd=REPO)
    assert proc.returncode == 0, proc.stdout
    metrics = json.loads((tmp_path / 'seed0' / 'metrics.json').read_text())
    assert metrics['verdict']['verified'] is True
    assert metrics['verdict']['text'].startswith('MISSION VERIFIED: 4 tasks')
    assert metrics['conflicts']['wrong_winners'] == 0
    assert all(r['winner_bid'] >= r['loser_bid'] for r in metrics['conflicts']['rows'])
