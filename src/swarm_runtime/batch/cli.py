"""The batch runner's command line (``rosrun adaptive_autonomy batch ...``, ``nodes/batch``).

    batch channel:=test2 agents:=3 seed:=0 mission:=PATH time_limit:=3000 bag:=run.bag
    batch channel:=test2 seeds:=0-29 out:=DIR [jobs:=N]
    batch --log FILE [--screen] ...   (as run_scenario: every line to FILE, the console shows
                                       progress, the verdict and errors; --screen: all of it)

Scenario arguments are those of launch/scenario.launch (checked by swarm_runtime.launch_args;
``speed`` and ``step`` are accepted and recorded in the parameters as a live run has them, but a
batch run goes as fast as it can on exact event times). Batch arguments:

  seeds:=0-29 | 0,3,5   several seeds, each in a worker process, one after the other per worker
  out:=DIR              DIR/seed<N>/run.bag, run.log and, through analysis.pipeline from the run's
                        messages in memory (swarm_runtime.batch.seed), metrics.json,
                        report.md and the figures; DIR/seeds.json: every seed's status and verdict
  jobs:=N               worker processes (default: the number of cores)
  set:=KEY=VALUE,...    override parameters of the scenario after the launch's defaults, e.g.
                        set:=/globalsync/max_queue=10,/*/statemessagemanagement/relay_threshold=1
                        (* = every agent); a key the scenario does not have is an error
  verbose:=true         every node's log lines on the screen, not only the launch's screen nodes

Exit status (as run_scenario; the verdict decides): 0 MISSION VERIFIED, 1 not verified (the
monitor's MISSION NOT VERIFIED at ``time_limit``, or ``duration`` reached without MISSION
VERIFIED), 2 a bad argument, parameter or mission file (one line names it), 3 a node raised, 130
interrupted; with several seeds the largest of theirs, 4 if the analysis of a bag failed. A
warning at start says so when time_limit exceeds duration (duration > 0).

Determinism: the same arguments give the same bag. The hash seed of str keys is pinned
(PYTHONHASHSEED=0 unless set), so not even the iteration order of a set of agent names can
differ between two runs; the channel's draws and the senders' jitter follow ``seed``.
"""
import json
import os
import signal
import sys

BATCH_ARGS = ('seeds', 'out', 'jobs', 'verbose', 'set')


class UsageError(ValueError):
    """A bad batch argument; str() is the one line to print."""


def parse_seeds(text):
    """'0-29' -> [0..29]; '0,3,5' -> [0, 3, 5]; mixed '0-2,7' too."""
    seeds = []
    try:
        for part in text.split(','):
            part = part.strip()
            if '-' in part:
                lo, hi = (int(x) for x in part.split('-', 1))
                if lo > hi:
                    raise ValueError
                seeds.extend(range(lo, hi + 1))
            else:
                seeds.append(int(part))
    except ValueError:
        raise UsageError('seeds:=%s: not a seed list; valid: 0-29, 0,3,5 or 0-2,7 (whole numbers >= 0)' % text)
    if not seeds or min(seeds) < 0:
        raise UsageError('seeds:=%s: not a seed list; valid: whole numbers >= 0' % text)
    return sorted(set(seeds))


def split_args(argv):
    """(batch options dict, scenario tokens)."""
    options, rest = {}, []
    for token in argv:
        name, sep, value = token.partition(':=')
        if sep and name in BATCH_ARGS:
            options[name] = value
        else:
            rest.append(token)
    return options, rest


def scenario_values(tokens):
    """Every scenario.launch argument as the text a launch would see (defaults filled in)."""
    from swarm_main.world.fault_file import load_faults
    from swarm_runtime import launch_args
    spec = launch_args.spec_from_launch()
    try:
        values, given = launch_args.parse(tokens, spec, load_faults=load_faults)
    except launch_args.ArgError as err:
        raise UsageError(str(err))
    # run_scenario hands roslaunch the checked values (paths absolute) of the given arguments;
    # the others keep the launch's default text.
    return {name: (str(values[name]) if name in given else spec[name].default) for name in spec}


def parse(argv):
    """(scenario args text dict, options dict). Raises UsageError."""
    options, tokens = split_args(argv)
    args = scenario_values(tokens)
    if 'jobs' in options:
        try:
            options['jobs'] = int(options['jobs'])
            if options['jobs'] < 1:
                raise ValueError
        except ValueError:
            raise UsageError('jobs:=%s: valid: a whole number >= 1' % options['jobs'])
    else:
        options['jobs'] = os.cpu_count() or 1
    verbose = options.get('verbose', 'false').lower()
    if verbose not in ('true', 'false'):
        raise UsageError('verbose:=%s: valid: true or false' % options['verbose'])
    options['verbose'] = verbose == 'true'
    if 'seeds' in options:
        options['seeds'] = parse_seeds(options['seeds'])
        if 'out' not in options:
            raise UsageError('seeds:=%s: needs out:=DIR (one bag and one metrics.json per seed)'
                             % ','.join(map(str, options['seeds'])))
    elif 'out' in options:
        options['seeds'] = [int(args['seed'])]
    if options.get('set'):
        from swarm_runtime.batch.paramtree import scenario_tree
        args['set'] = options['set']
        try:
            scenario_tree(args)      # every key must exist: a typo is one line, status 2
        except ValueError as err:
            raise UsageError('set:=%s' % err)
    if 'out' in options:
        out = os.path.abspath(options['out'])
        if os.path.exists(out) and not os.path.isdir(out):
            raise UsageError('out:=%s: valid: a directory' % options['out'])
        options['out'] = out
    return args, options


_running = []   # the BatchRun in its event loop in this process, for on_signal


def on_signal(_sig, _frame):
    """SIGINT and SIGTERM: a run in its loop stops after the current event (its bag is closed
    whole) and run_one raises KeyboardInterrupt; anywhere else KeyboardInterrupt at once."""
    if _running and _running[-1].wall_start is not None:
        _running[-1].interrupt()
    else:
        raise KeyboardInterrupt


def run_one(args, bag=None, screen=None, verbose=False, log=None):
    """One run's status; KeyboardInterrupt if a signal stopped it (its bag is closed)."""
    from swarm_runtime.batch.runner import BatchRun, Interrupted
    run = BatchRun(args, bag=bag, screen=screen, verbose=verbose, log_file=log)
    _running.append(run)
    try:
        return run.run()
    except Interrupted:
        raise KeyboardInterrupt
    finally:
        _running.remove(run)


def seed_job(job):
    """One seed in a worker: the run (its screen lines into run.log, its bag into run.bag),
    then the analysis from the run's messages in memory (the metrics.json of that bag)."""
    from swarm_runtime.batch.seed import run_seed
    args, seed, out, verbose = job
    folder = os.path.join(out, 'seed%d' % seed)
    r = run_seed(dict(args, seed=str(seed)), folder, keep_bag=True, figures=True, verbose=verbose)
    return {'seed': seed, 'status': r['status'], 'verdict': r['verdict'], 'mission_time': r['mission_time'],
            'wall_s': r['wall_s'], 'analysis_error': r['analysis_error']}


def analyse(bag, outdir):
    import logging
    logging.getLogger('matplotlib').setLevel(logging.WARNING)
    from analysis.pipeline import analyse_bag
    analyse_bag(bag, outdir)


def run_seeds(args, options, screen=sys.stdout):
    import multiprocessing
    out = options['out']
    os.makedirs(out, exist_ok=True)
    jobs = [(args, s, out, options['verbose']) for s in options['seeds']]
    n = min(options['jobs'], len(jobs))
    screen.write('batch: %d seed(s) %s, %d worker(s) -> %s\n'
                 % (len(jobs), ','.join(str(s) for s in options['seeds']), n, out))
    results = []
    if n == 1:
        iterator = map(seed_job, jobs)
        pool = None
    else:
        pool = multiprocessing.get_context('fork').Pool(n, maxtasksperchild=1)
        iterator = pool.imap_unordered(seed_job, jobs)
    interrupted = False
    try:
        for r in iterator:
            results.append(r)
            screen.write('batch: seed %d: status %d, %s (%.1f s wall)%s\n'
                         % (r['seed'], r['status'], r['verdict'] or 'no verdict', r['wall_s'],
                            '; analysis failed: ' + r['analysis_error'] if r['analysis_error'] else ''))
            screen.flush()
            if r['status'] == 130:
                raise KeyboardInterrupt
    except KeyboardInterrupt:
        interrupted = True
    finally:
        if pool is not None:
            # the workers got the Ctrl-C too (or get SIGTERM here): each closes its bag and ends
            (pool.terminate if interrupted else pool.close)()
            pool.join()
    results.sort(key=lambda r: r['seed'])
    with open(os.path.join(out, 'seeds.json'), 'w') as f:
        json.dump({'args': args, 'seeds': results, 'interrupted': interrupted}, f, indent=1, sort_keys=True)
    if interrupted:
        screen.write('batch: status 130, interrupted after %d of %d seed(s); bags in %s\n'
                     % (sum(1 for r in results if r['status'] != 130), len(jobs), out))
        return 130
    status = max(r['status'] for r in results)
    if status == 0 and any(r['analysis_error'] for r in results):
        status = 4
    screen.write('batch: %d of %d seed(s) verified; summary in %s\n'
                 % (sum(1 for r in results if r['verdict'] and r['verdict'].startswith('MISSION VERIFIED')),
                    len(results), os.path.join(out, 'seeds.json')))
    return status


def pin_hash_seed(argv):
    """Re-execute with PYTHONHASHSEED=0 unless the caller chose one."""
    if os.environ.get('PYTHONHASHSEED') in (None, '', 'random'):
        os.environ['PYTHONHASHSEED'] = '0'
        os.execv(sys.executable, [sys.executable] + argv)


def main(argv=None):
    """The batch command line; returns the exit status (module docstring). Ctrl-C or SIGTERM at
    any point: 130 and one line naming the bag (closed whole: see on_signal)."""
    argv = list(sys.argv if argv is None else argv)
    if any(a in ('-h', '--help') for a in argv[1:]):
        sys.stdout.write(__doc__)
        return 0
    pin_hash_seed(argv)
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, on_signal)
    bag = ''
    try:
        rest, log_path, screen = [], None, False
        tokens = iter(argv[1:])
        for token in tokens:
            if token == '--log':
                log_path = next(tokens, '')
            elif token == '--screen':
                screen = True
            else:
                rest.append(token)
        try:
            if log_path == '':
                raise UsageError('--log: needs a file name')
            args, options = parse(rest)
        except UsageError as err:
            sys.stderr.write('%s\n' % err)
            return 2
        bag = args.get('bag') or ''
        options['verbose'] = options['verbose'] or screen
        from swarm_runtime.launch_args import end_warning
        warning = end_warning(args)
        if warning:
            sys.stderr.write('batch: %s\n' % warning)
        return _run(args, options, log_path)
    except KeyboardInterrupt:   # a run's bag is closed on the way out (BatchRun.run)
        sys.stderr.write('batch: status 130, interrupted; %s\n' % (
            'bag %s (closed)' % bag if bag and os.path.isfile(bag) else 'nothing saved'))
        return 130


def _run(args, options, log_path):
    if 'seeds' in options:
        return run_seeds(args, options)
    bag = args.get('bag') or None
    if log_path is None:
        return run_one(args, bag=bag, verbose=options['verbose'])
    with open(log_path, 'w') as log:
        status = run_one(args, bag=bag, verbose=options['verbose'], log=log)
    sys.stdout.write('batch: status %d; bag %s, log %s\n' % (status, bag or '(none)', log_path))
    return status
