"""`mode:=improved` on Test 4 through the batch runner: BASE's seeds must reach the robots
before they claim. Seed 6 with the preset's seed wait and TaskStatus re-send rate set back to the
values of the previous preset (30 s, 0.5 Hz): the seeds arrive after the robots' own claims and
4 tasks end with a wrong winner (thesis 8.4 counting); with the preset (120 s, 2 Hz): none, and no
conflict at all. Needs the built workspace."""
import json
import os
import subprocess

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))
BATCH = os.path.join(REPO, 'nodes', 'batch')


def run(out, *args):
    proc = subprocess.run(['/usr/bin/python3', BATCH, 'channel:=test4', 'agents:=3', 'seeds:=6', 'duration:=0',
                           'jobs:=1', 'time_limit:=1500', 'mode:=improved', 'out:=%s' % out] + list(args),
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True, timeout=300,
                          cwd=REPO)
    assert proc.returncode == 0 and 'MISSION VERIFIED: 24 tasks' in proc.stdout, proc.stdout
    with open(os.path.join(str(out), 'seed6', 'metrics.json')) as f:
        return json.load(f)['conflicts']


def test_the_preset_has_no_wrong_winner_where_late_seeds_made_four(tmp_path):
    old = run(tmp_path / 'old', 'set:=/scenario/improved/seed_wait=30.0,/scenario/improved/rebroadcast_rate=0.5')
    assert old['wrong_winners'] >= 2
    assert any(r['winner_decider'] == 'BASE' for r in old['rows'])      # late seeds overturned claims
    new = run(tmp_path / 'new')
    assert (new['count'], new['wrong_winners'], new['wrong_winners_final']) == (0, 0, 0)
