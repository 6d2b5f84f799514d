#!/usr/bin/env python3
"""Benchmark of how the batch runner's cost grows with the swarm: Test 4, agents:=N.

For each N, one batch run (no bag unless --bag) in a forked child pinned to one core, to
``--duration`` sim s (or the monitor's verdict): from the start of the event loop on, CPU s per
sim s of that child and the real-time factor it gives one core to itself (sim s / CPU s; the
measured sim s / wall s is printed too, it drops when other jobs share the core); the start-up
(building every node: each agent's parameters from the config files) apart; the child's peak
memory (ru_maxrss). Prints a table; asserts nothing. ``--profile N`` adds a cProfile of a run with N agents (own time grouped by module, and
the top functions). The memory curve: resident MB and the real-time factor so far every
``--sample`` sim s of each run (memory should stay flat once the swarm is running). ``--figure PNG`` plots CPU s per sim s against N (log-log); ``--live FILE``
adds the live layouts' columns from bench/bench_layout.py (a JSON file {"node": {N: cpu per sim
s}, "agent": {...}}) to the table and the figure.

Usage (after `source build/setup.bash`; nice it, it is CPU-bound):
  python3 bench/bench_scale.py [--agents 3,10,20,50,100] [--duration 120] [--channel test4]
      [--seed 0] [--bag] [--profile 100] [--figure scale.png] [--json out.json] [--live FILE]
  python3 bench/bench_scale.py --agents 100 --duration 600          # the 100-AUV goal (>= 1x)
  python3 bench/bench_scale.py --from-json before=a.json --from-json after=b.json,c.json --figure f.png
"""
import argparse
import cProfile
import io
import json
import multiprocessing
import os
import pstats
import resource
import sys
import tempfile
import time

from bench_batch import group_profile   # bench/ comes first on the path when this file is run
from swarm_runtime.batch.cli import scenario_values
from swarm_runtime.batch.runner import BatchRun


LIST_LIMIT = 64   # config/state_sync.yaml and trust.yaml max_entries


def make_run(opts, n, bag):
    argv = ['channel:=%s' % opts.channel, 'agents:=%d' % n, 'seed:=%d' % opts.seed,
            'duration:=%g' % opts.duration, 'time_limit:=0']   # duration ends it (status 1 unless verified)
    if bag:
        argv.append('bag:=%s' % bag)
    args = scenario_values(argv)
    if n + 1 > LIST_LIMIT:
        # The default 64-entry limit on received timestamp/trust lists would drop every list of
        # a larger swarm (and with them all state relaying): raise it as such a run must
        # (batch set:=/*/statemessagemanagement/max_entries=..., ...).
        args['set'] = ','.join('/*/%s/max_entries=%d' % (node, 2 * (n + 1))
                               for node in ('statemessagemanagement', 'trust', 'mypagerank'))
    return BatchRun(args, bag=bag, screen=open(os.devnull, 'w'))


def measure(opts, n, conn):
    """In the forked child: one run, its numbers sent back on conn."""
    try:
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})   # one core
    except (AttributeError, OSError):
        pass
    folder = tempfile.mkdtemp(prefix='bench_scale_')
    bag = os.path.join(folder, 'run.bag') if opts.bag else None
    run = make_run(opts, n, bag)
    # Building the nodes (each agent's parameters from the config yaml files) is a start-up
    # cost: timed apart, from the start of the event loop on, the cost per sim s.
    loop = {}
    scheduler_run = run.scheduler.run

    memory = []   # (sim s, resident MB, loop CPU s) every --sample sim s: does the run grow?

    def timed_loop(until=None):
        loop['cpu'], loop['wall'] = time.process_time(), time.perf_counter()
        step = 0.0
        while True:   # the same events in the same order, the loop only paused to sample
            step += opts.sample
            end = step if until is None or step < until else until
            scheduler_run(until=end)
            memory.append((run.scheduler.now, resident_mb(), time.process_time() - loop['cpu']))
            if run.scheduler.stopped or not run.scheduler.heap or end == until:
                return
    run.scheduler.run = timed_loop
    wall0, cpu0 = time.perf_counter(), time.process_time()
    status = run.run()
    wall1, cpu1 = time.perf_counter(), time.process_time()
    loop.setdefault('cpu', cpu1)
    loop.setdefault('wall', wall1)
    cpu, wall = cpu1 - loop['cpu'], wall1 - loop['wall']
    bag_mb = 0.0
    if bag:
        bag_mb = os.path.getsize(bag) / 1e6
        os.remove(bag)
    os.rmdir(folder)
    sim = run.scheduler.now
    if not sim:
        conn.send({'agents': n, 'status': status, 'error': 'exit status %s at sim 0' % status})
        return
    conn.send({'agents': n, 'status': status, 'sim_s': sim, 'wall_s': wall, 'cpu_s': cpu,
               'startup_cpu_s': loop['cpu'] - cpu0, 'startup_wall_s': loop['wall'] - wall0,
               'cpu_per_sim_s': cpu / sim, 'rtf': sim / wall if wall else None, 'rtf_cpu': sim / cpu if cpu else None,
               'peak_mb': resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
               'events_per_sim_s': run.scheduler.events / sim if sim else None, 'bag_mb': bag_mb,
               'memory': memory})
    conn.close()


def resident_mb():
    """This process's resident memory now (MB), from /proc (ru_maxrss is only the peak)."""
    try:
        with open('/proc/self/statm') as f:
            return int(f.read().split()[1]) * os.sysconf('SC_PAGE_SIZE') / 1e6
    except (OSError, ValueError):
        return float('nan')


def print_memory(rows):
    """The memory curve of each run: resident MB and the real-time factor so far."""
    for r in rows:
        if r.get('error') or not r.get('memory'):
            continue
        print('\nmemory and real-time factor over the run, %d AUVs (sim s: resident MB, sim s / loop CPU s so far):'
              % r['agents'])
        print('  ' + ', '.join('%.0f s: %.0f MB %.1fx' % (t, mb, t / cpu if cpu else float('nan'))
                               for t, mb, cpu in r['memory']))
    sys.stdout.flush()


def in_child(opts, n):
    ctx = multiprocessing.get_context('fork')
    parent, child = ctx.Pipe(duplex=False)
    proc = ctx.Process(target=measure, args=(opts, n, child))
    proc.start()
    child.close()
    result = parent.recv()
    proc.join()
    return result


def profile(opts, n, top):
    run = make_run(opts, n, None)
    profiler = cProfile.Profile()
    profiler.enable()
    run.run()
    profiler.disable()
    stats = pstats.Stats(profiler)
    total = sum(v[2] for v in stats.stats.values())
    print('\nwhere the time goes, %d agents, %.0f sim s (cProfile, own time, %.1f s profiled):'
          % (n, run.scheduler.now, total))
    for label, t in group_profile(stats):
        print('  %5.1f %%  %s' % (100.0 * t / total, label))
    out = io.StringIO()
    pstats.Stats(profiler, stream=out).strip_dirs().sort_stats('tottime').print_stats(top)
    print('\ntop %d functions by own time:' % top)
    print('\n'.join(line for line in out.getvalue().splitlines()[6:] if line.strip()))


def figure(path, curves, live):
    """curves: [(label, rows)], one line each; live: bench_layout's {layout: {N: CPU s per sim s}}."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for label, rows in curves:
        rows = [r for r in rows if not r.get('error')]
        ax.plot([r['agents'] for r in rows], [r['cpu_per_sim_s'] for r in rows], 'o-', label=label)
    for layout, values in sorted(live.items()):
        ns = sorted(int(k) for k in values)
        ax.plot(ns, [values[str(k)] if str(k) in values else values[k] for k in ns], 's--',
                label='live, layout:=%s' % layout)
    ax.axhline(1.0, color='grey', lw=0.8, ls=':')   # above: slower than real time on one core
    ax.set_xscale('log')
    ax.set_yscale('log')
    ax.set_xlabel('AUVs (+ BASE)')
    ax.set_ylabel('CPU s per sim s')
    ax.set_title('Cost per sim second against the swarm size, Test 4, one core')
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def print_table(rows, live):
    head = ('| AUVs | CPU s per sim s | real-time factor, one core (sim s / CPU s) | measured (sim s / wall s) '
            '| start-up CPU s | peak MB | events per sim s | status |')
    print(head + ''.join(' live %s CPU s/sim s |' % k for k in sorted(live)))
    print('|' + '---|' * (8 + len(live)))
    for r in rows:
        print_row(r, live)


def print_row(r, live):
    n = r['agents']
    if r.get('error'):
        print('| %d | failed: %s |' % (n, r['error']))
        return
    cols = ''.join(' %s |' % live[k].get(str(n), '') for k in sorted(live))
    print('| %d | %.3f | %.2fx | %.2fx | %.1f | %.0f | %.0f | %s |%s' % (
        n, r['cpu_per_sim_s'], r['rtf_cpu'], r['rtf'], r['startup_cpu_s'], r['peak_mb'],
        r['events_per_sim_s'], r['status'], cols))
    sys.stdout.flush()


def main():
    p = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    p.add_argument('--agents', default='3,10,20,50,100', help='comma-separated N')
    p.add_argument('--duration', type=float, default=120.0, help='sim s per run')
    p.add_argument('--channel', default='test4')
    p.add_argument('--seed', type=int, default=0)
    p.add_argument('--sample', type=float, default=30.0, help='sim s between memory samples')
    p.add_argument('--bag', action='store_true', help='record a bag (deleted after) as a real run does')
    p.add_argument('--profile', type=int, default=0, metavar='N', help='also profile a run with N agents')
    p.add_argument('--top', type=int, default=15)
    p.add_argument('--figure', metavar='PNG')
    p.add_argument('--json', metavar='FILE', help='write the rows as JSON')
    p.add_argument('--from-json', metavar='LABEL=FILE', action='append', default=[],
                   help='no runs: table and figure from saved --json files (several: one curve each)')
    p.add_argument('--live', metavar='FILE', help="bench_layout's JSON: {layout: {N: CPU s per sim s}}")
    opts = p.parse_args()
    live = {}
    if opts.live:
        with open(opts.live) as f:
            live = json.load(f)
    if opts.from_json:
        curves = []
        for item in opts.from_json:
            label, _, path = item.rpartition('=')
            rows = []
            for one in path.split(','):
                with open(one) as f:
                    rows += json.load(f)['rows']
            rows.sort(key=lambda r: r['agents'])
            curves.append((label or path, rows))
            print('%s:' % (label or path))
            print_table(rows, live)
        if opts.figure:
            figure(opts.figure, curves, live)
            print('figure: %s' % opts.figure)
        return
    ns = [int(x) for x in opts.agents.split(',') if x.strip()]
    # Import every node class before forking: each child then runs the code as it was when
    # the benchmark started (so editing the tree during a long sweep cannot mix versions).
    from swarm_runtime.node_table import NODES, node_class
    for name in NODES:
        node_class(name)
    print('batch scale benchmark: %s, seed %d, %g sim s per run, one core, %s'
          % (opts.channel, opts.seed, opts.duration, 'bag recorded' if opts.bag else 'no bag'))
    print_table([], live)
    rows = []
    for n in ns:
        rows.append(in_child(opts, n))
        print_row(rows[-1], live)
    print_memory(rows)
    if opts.json:
        with open(opts.json, 'w') as f:
            json.dump({'channel': opts.channel, 'seed': opts.seed, 'duration': opts.duration,
                       'bag': opts.bag, 'rows': rows}, f, indent=1)
    if opts.figure:
        figure(opts.figure, [('batch (one process)', rows)], live)
        print('figure: %s' % opts.figure)
    if opts.profile:
        profile(opts, opts.profile, opts.top)


if __name__ == '__main__':
    main()
