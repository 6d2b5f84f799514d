#!/usr/bin/env python3
"""Benchmark of a sweep seed's process, as the engines start it: a fresh
``python3 -m swarm_runtime.sweep.seed TASK RESULT`` per seed (how seeds started before the seed
server) against seeds forked from one seed server (``--serve``, what run_isolated does now).
Test 2 of make reproduce (default mission, 3 AUVs + BASE, no figures). Prints CPU s per seed
(the processes' user + sys, the server's start-up shared over the seeds) and checks that both
give the same metrics.json; asserts nothing else.

Usage (after `source build/setup.bash`):
  python3 bench/bench_seed_process.py [--seeds 1-4] [--test test2]
"""
import argparse
import json
import os
import pickle
import resource
import statistics
import subprocess
import sys
import tempfile
import time

from swarm_runtime.sweep import seed as seed_mod
from swarm_runtime.sweep import spec

REPO = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..')


def children_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def tasks(test, seeds, tmp):
    s = spec.load(os.path.join(REPO, 'config', 'sweeps', 'reproduce.yaml'),
                  {'out': tmp, 'seeds': seeds, 'tests': test})
    return [dict(t, figures=False) for t in s.tasks]


def metrics(path):
    with open(path, 'rb') as f:
        m = json.loads(pickle.load(f)['files']['metrics.json'])
    m.pop('source', None)
    return m


def fresh(task, tmp):
    path, out = os.path.join(tmp, 'task.pickle'), os.path.join(tmp, 'fresh_%d.pickle' % task['seed'])
    with open(path, 'wb') as f:
        pickle.dump(task, f)
    cpu, wall = children_cpu(), time.perf_counter()
    subprocess.run([sys.executable, '-m', 'swarm_runtime.sweep.seed', path, out], check=True,
                   env=dict(os.environ, PYTHONHASHSEED='0'), stdout=subprocess.DEVNULL)
    return children_cpu() - cpu, time.perf_counter() - wall, out


def main():
    p = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    p.add_argument('--seeds', default='1-4')
    p.add_argument('--test', default='test2')
    a = p.parse_args()
    try:
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})   # one core
    except (AttributeError, OSError):
        pass
    tmp = tempfile.mkdtemp(prefix='bench_seed_process_')
    todo = tasks(a.test, a.seeds, tmp)
    before = [fresh(t, tmp) for t in todo]
    cpu0, wall0 = children_cpu(), time.perf_counter()
    server = seed_mod.SeedServer()
    outs = []
    for t in todo:
        path, out = os.path.join(tmp, 'task.pickle'), os.path.join(tmp, 'served_%d.pickle' % t['seed'])
        with open(path, 'wb') as f:
            pickle.dump(t, f)
        code = server.run(path, out, os.path.join(tmp, 'served.log'), time.monotonic() + 1800)
        if code != 0:
            sys.exit('bench_seed_process: seed %d ended with %s' % (t['seed'], code))
        outs.append(out)
    server.proc.stdin.close()
    server.proc.wait()
    served_cpu, served_wall = children_cpu() - cpu0, time.perf_counter() - wall0
    idle = seed_mod.SeedServer()        # a server's start-up alone
    cpu1 = children_cpu()
    idle.proc.stdin.close()
    idle.proc.wait()
    startup = children_cpu() - cpu1
    n = len(todo)
    same = all(metrics(b[2]) == metrics(o) for b, o in zip(before, outs))
    print('sweep seed process: %s, seeds %s (%d), one core' % (a.test, a.seeds, n))
    print('  fresh process per seed:   %.2f CPU s per seed (median %.2f), %.2f s wall per seed'
          % (sum(b[0] for b in before) / n, statistics.median(b[0] for b in before), sum(b[1] for b in before) / n))
    print('  forked from a seed server: %.2f CPU s per seed, %.2f s wall per seed (the server\'s start-up, '
          '%.2f CPU s, shared over the %d seeds)' % (served_cpu / n, served_wall / n, startup, n))
    print('  CPU per seed: %.2fx less; metrics.json identical (but source): %s'
          % (sum(b[0] for b in before) / served_cpu, 'yes' if same else 'NO'))


if __name__ == '__main__':
    main()
