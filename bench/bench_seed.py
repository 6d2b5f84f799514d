#!/usr/bin/env python3
"""Benchmark of one sweep seed's parts: Test 2 (or --channel), 3 AUVs + BASE, the default
mission, to the verdict, in this process pinned to one core. Prints the CPU s of each part;
asserts nothing.

  run, messages kept in memory   the batch run as a sweep seed runs it (no bag; the bytes of
                                 the topics the analysis reads kept, swarm_runtime.batch.seed)
  run, bag written               the same run writing run.bag (keep_bags, `batch seeds:=`)
  analysis from memory           metrics.json and report.md from the kept messages
  figures                        the PNGs on top (figures, or the sweep's one figure seed)

Each part runs --repeat times after a first, untimed, pass (imports, caches); the median is
printed. Usage (after `source build/setup.bash`):
  python3 bench/bench_seed.py [--channel test2] [--seed 0] [--repeat 3]
"""
import argparse
import os
import shutil
import statistics
import tempfile
import time

from swarm_runtime.batch.cli import scenario_values
from swarm_runtime.batch.runner import BatchRun
from swarm_runtime.batch.seed import analyse_records, analysed_topic

MISSION = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'config', 'missions', 'default.yaml')


def cpu(fn):
    t = time.process_time()
    out = fn()
    return time.process_time() - t, out


def main():
    p = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    p.add_argument('--channel', default='test2')
    p.add_argument('--seed', type=int, default=0)
    p.add_argument('--repeat', type=int, default=3)
    opts = p.parse_args()
    try:
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})   # one core
    except (AttributeError, OSError):
        pass
    folder = tempfile.mkdtemp(prefix='bench_seed_')
    bag = os.path.join(folder, 'run.bag')
    args = scenario_values(['channel:=%s' % opts.channel, 'seed:=%d' % opts.seed, 'mission:=%s' % os.path.abspath(MISSION),
                            'time_limit:=3000', 'duration:=0', 'bag:=%s' % bag])
    quiet = open(os.devnull, 'w')

    def run(with_bag):
        r = BatchRun(args, bag=bag if with_bag else None, screen=quiet, keep_records=analysed_topic())
        r.run()
        return r
    parts = {}
    for k in range(opts.repeat + 1):
        t_mem, r = cpu(lambda: run(False))
        t_bag, _ = cpu(lambda: run(True))
        t_an, _ = cpu(lambda: analyse_records(r.recorder.records, folder, figures=False))
        t_fig, _ = cpu(lambda: analyse_records(r.recorder.records, folder, figures=True))
        if k:   # the first pass pays the imports (matplotlib, networkx, ...)
            for name, t in (('run, messages kept in memory', t_mem), ('run, bag written', t_bag),
                            ('analysis from memory', t_an), ('figures', t_fig - t_an)):
                parts.setdefault(name, []).append(t)
    kept = sum(1 for rec in r.recorder.records if rec[5] is not None)
    shutil.rmtree(folder, ignore_errors=True)
    print('sweep seed benchmark: %s, 3 AUVs + BASE, seed %d, default mission, to the verdict (sim %.1f s), '
          'one core, median of %d' % (opts.channel, opts.seed, r.scheduler.now, opts.repeat))
    for name, ts in parts.items():
        print('  %-32s %5.2f CPU s  (min %.2f, max %.2f)' % (name, statistics.median(ts), min(ts), max(ts)))
    print('  messages: %d recorded, %d with their bytes kept for the analysis' % (len(r.recorder.records), kept))


if __name__ == '__main__':
    main()
