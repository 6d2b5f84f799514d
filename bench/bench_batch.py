#!/usr/bin/env python3
"""Benchmark of the batch runner: 3 AUVs + BASE, Test 2, the default mission, to the
monitor's verdict, in one process pinned to one core. Prints numbers; asserts nothing.

  real-time factor = sim s / wall s (goal >= 50x); also sim s / CPU s of this process, which
  does not depend on what else the machine runs
  events, publishes and bag messages per sim second
  a cProfile of a second, identical run: the functions with the most own time, and the time
  grouped by where it goes (bag writing, (de)serialisation, the event loop, node code)

Usage (after `source build/setup.bash`):
  python3 bench/bench_batch.py [--channel test2] [--agents 3] [--seed 0] [--no-bag] [--no-profile]
"""
import argparse
import cProfile
import io
import os
import pstats
import tempfile
import time

from swarm_runtime.batch.cli import scenario_values
from swarm_runtime.batch.runner import BatchRun

GROUPS = [   # (label, substrings of the profiled function's file name), first match wins
    ('bag writing (rosbag)', ('rosbag/',)),
    ('message (de)serialisation (genpy, generated classes)', ('genpy/', '/msg/_', '/srv/_', 'struct')),
    ('batch runtime (scheduler, delivery, contexts)', ('swarm_runtime/batch/',)),
    ('channel model (globalsync)', ('swarm_main/channel/model.py', 'swarm_main/nodes/globalsync.py')),
    ('PageRank and trust', ('pagerank_trust/',)),
    ('state sync', ('state_sync.py', 'statemessagemanagement.py', 'localstatemessage.py')),
    ('task allocation', ('task_allocation/',)),
    ('other swarm_main nodes (simulator, formation, ...)', ('swarm_main/',)),
]


def scenario(opts, bag):
    argv = ['channel:=%s' % opts.channel, 'agents:=%d' % opts.agents, 'seed:=%d' % opts.seed,
            'time_limit:=%g' % opts.time_limit, 'duration:=0']
    if bag:
        argv.append('bag:=%s' % bag)
    return BatchRun(scenario_values(argv), bag=bag, screen=open(os.devnull, 'w'))


def timed_run(opts, bag):
    run = scenario(opts, bag)
    wall, cpu = time.perf_counter(), time.process_time()
    status = run.run()
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    return run, status, wall, cpu


def group_profile(stats):
    totals = {}
    for (path, _, _), (_, _, tottime, _, _) in stats.stats.items():
        label = 'other (Python, yaml, ...)'
        for name, keys in GROUPS:
            if any(k in path for k in keys):
                label = name
                break
        totals[label] = totals.get(label, 0.0) + tottime
    return sorted(totals.items(), key=lambda kv: -kv[1])


def main():
    p = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    p.add_argument('--channel', default='test2')
    p.add_argument('--agents', type=int, default=3)
    p.add_argument('--seed', type=int, default=0)
    p.add_argument('--time-limit', type=float, default=3000.0)
    p.add_argument('--no-bag', action='store_true')
    p.add_argument('--no-profile', action='store_true')
    p.add_argument('--top', type=int, default=20)
    opts = p.parse_args()
    try:
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})   # one core
    except (AttributeError, OSError):
        pass
    folder = tempfile.mkdtemp(prefix='bench_batch_')
    bag = None if opts.no_bag else os.path.join(folder, 'run.bag')
    run, status, wall, cpu = timed_run(opts, bag)
    sim = run.scheduler.now
    verdict = run.nodes.get('/BASE/monitor')
    verdict = getattr(verdict, 'verdict', None)
    print('batch benchmark: %s, %d AUVs + BASE, seed %d, default mission, one core%s'
          % (opts.channel, opts.agents, opts.seed, '' if bag else ', no bag'))
    print('  exit status %s: %s' % (status, verdict))
    print('  sim time %.1f s in %.2f s wall, %.2f s CPU' % (sim, wall, cpu))
    print('  real-time factor %.0fx (sim/wall), %.0fx (sim/CPU)   [goal >= 50x]'
          % (sim / wall, sim / cpu))
    bag_msgs = run.recorder.count if run.recorder else 0
    print('  per sim second: %.0f events, %.0f bag messages; bag %.1f MB'
          % (run.scheduler.events / sim, bag_msgs / sim,
             os.path.getsize(bag) / 1e6 if bag else 0.0))
    if bag:
        os.remove(bag)
    if opts.no_profile:
        return
    bag = None if opts.no_bag else os.path.join(folder, 'profiled.bag')
    run = scenario(opts, bag)
    profiler = cProfile.Profile()
    profiler.enable()
    run.run()
    profiler.disable()
    if bag:
        os.remove(bag)
    os.rmdir(folder)
    stats = pstats.Stats(profiler)
    total = sum(v[2] for v in stats.stats.values())
    print('\nwhere the time goes (cProfile, own time, %.1f s profiled):' % total)
    for label, t in group_profile(stats):
        print('  %5.1f %%  %s' % (100.0 * t / total, label))
    out = io.StringIO()
    pstats.Stats(profiler, stream=out).strip_dirs().sort_stats('tottime').print_stats(opts.top)
    print('\ntop %d functions by own time:' % opts.top)
    print('\n'.join(line for line in out.getvalue().splitlines()[6:] if line.strip()))


if __name__ == '__main__':
    main()
