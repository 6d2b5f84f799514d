"""CBBA as the allocator (mode:=config/options/cbba.yaml) through the batch runner on Test 1 (a
perfect channel) and the default mission, every task released at round 0: the mission is
verified, no task is completed by two robots, and the tasks each robot completed are those a
plain sequential greedy auction (SGA, written here) gives on the same scores: the time-discounted
reward of config/cbba.yaml from the anchors (position, time) the robots logged when they built
their first bundle. Needs the built workspace."""
import json
import math
import os
import re
import subprocess

import yaml

from task_allocation.cbba import Score
from task_allocation.mission import load_mission

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))
BATCH = os.path.join(REPO, 'nodes', 'batch')
MISSION = os.path.join(REPO, 'config', 'missions', 'default.yaml')
ANCHOR = re.compile(r'cbba: (\S+) anchor \(([-\d.]+), ([-\d.]+), ([-\d.]+)\) at ([\d.]+) s')


def sga(agents, anchors, tasks, score):
    """Repeatedly the (robot, task) pair of the highest marginal gain, capped at the robot's
    previous bid as CBBA caps it; ties to the lower robot index, then the lower task id."""
    paths = {a: [] for a in agents}
    last = {a: math.inf for a in agents}
    out, free = {}, set(tasks)
    while free:
        best = None
        for a in agents:
            for t in sorted(free):
                gain, new = score.marginal(anchors[a], paths[a], t, tasks)
                bid = min(gain, last[a])
                if bid > 0.0 and (best is None or bid > best[0]):
                    best = (bid, a, t, new)
        if best is None:
            break
        bid, a, t, new = best
        out[t], paths[a], last[a] = a, new, bid
        free.discard(t)
    return out


def test_cbba_on_test1_verifies_without_duplicates_and_matches_sga(tmp_path):
    run = subprocess.run(['/usr/bin/python3', BATCH, 'channel:=test1', 'agents:=3', 'seeds:=0', 'duration:=0',
                          'jobs:=1', 'time_limit:=600', 'mission:=' + MISSION,
                          'mode:=' + os.path.join(REPO, 'config', 'options', 'cbba.yaml'), 'out:=%s' % tmp_path],
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True, timeout=600,
                         cwd=REPO)
    assert run.returncode == 0 and 'MISSION VERIFIED: 24 tasks' in run.stdout, run.stdout
    with open(os.path.join(str(tmp_path), 'seed0', 'metrics.json')) as f:
        m = json.load(f)
    assert m['completions']['duplicated_tasks'] == []
    log = (tmp_path / 'seed0' / 'run.log').read_text()
    anchors = {g[0]: ((float(g[1]), float(g[2]), float(g[3])), float(g[4])) for g in ANCHOR.findall(log)}
    robots = ['robot1', 'robot2', 'robot3']
    assert sorted(anchors) == robots
    with open(os.path.join(REPO, 'config', 'cbba.yaml')) as f:
        cfg = yaml.safe_load(f)
    score = Score(cfg['score'], cfg['discount'], cfg['speed'])
    tree = load_mission(MISSION)
    tasks = {t: (tuple(tree.tasks[t].position), tree.effective_value(t)) for t in tree.simple_tasks()}
    done = {t: r for r, ids in m['mission']['task_ids_per_robot'].items() for t in ids}
    assert done == sga(robots, anchors, tasks, score)


def test_recovery_releases_a_lost_winners_tasks_to_the_others():
    """robot2 is lost at 100 s holding tasks: with recovery:=true the others' CBBA releases them
    and the mission verifies; without recovery it cannot."""
    def run(recovery):
        return subprocess.run(['/usr/bin/python3', BATCH, 'channel:=test1', 'agents:=3', 'seed:=0', 'duration:=0',
                               'time_limit:=1500', 'mode:=' + os.path.join(REPO, 'config', 'options', 'cbba.yaml'),
                               'faults:=' + os.path.join(REPO, 'config', 'faults', 'lose_robot2.yaml'),
                               'recovery:=%s' % recovery],
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True, timeout=600)
    with_recovery, without = run('true'), run('false')
    assert with_recovery.returncode == 0, with_recovery.stdout[-2000:]
    assert 'MISSION VERIFIED: 24 tasks' in with_recovery.stdout
    assert without.returncode == 1 and 'MISSION NOT VERIFIED' in without.stdout
