"""fidelity_table: Tests 1-4 under each queue discipline of the channel (batch runtime), the claims
of every discipline (analysis.multiseed -> OUT/<discipline>/summary.md) and one table of verdicts,
PageRank floor share, mission time and latency per discipline (analysis.fidelity -> OUT/table.md).

usage: fidelity_table [seeds:=0-19] [out:=results/fidelity] [jobs:=1] [tests:="test1 test2 test3 test4"]
                      [disciplines:="drop_newest drop_oldest unbounded per_topic"] [reuse:=1]
                      [share_unlimited:=1] [summary:=1]

Each argument may also come from the environment in upper case (SEEDS=0-4 JOBS=2 fidelity_table;
`make fidelity` sets SEEDS, OUT and JOBS); an argument wins over the environment. A discipline is
the channel's ``queue_discipline`` (config/channel.yaml) with the default ``max_queue``, or
``unbounded`` (``max_queue: 0``, one FIFO per link). Test 1 (unlimited channel: nothing ever waits)
runs under the first discipline only, the others link to it (share_unlimited:=0 runs it under
each). summary:=0 only runs (no summaries, no table). reuse:=1 (default) runs only the seeds
without a run.bag in OUT/<discipline>/<test>/seeds/seed<N>/ (a seed whose analysis failed is
analysed again from its bag); reuse:=0 runs every seed again. Long
(about 4 x the CPU of `make reproduce`); not in make test. Needs a sourced workspace.

Exit status: 0 the table is written (an unverified seed is a result, not a failure), 2 a bad
argument, else the table's.
"""
import os
import subprocess
import sys

DISCIPLINES = ('drop_newest', 'drop_oldest', 'unbounded', 'per_topic')
DEFAULTS = (('seeds', '0-19'), ('out', 'results/fidelity'), ('jobs', '1'),
            ('tests', 'test1 test2 test3 test4'), ('disciplines', ' '.join(DISCIPLINES)), ('reuse', '1'),
            ('share_unlimited', '1'), ('summary', '1'))
# Tests whose channel is unlimited at every distance (min_dist inf, config/channel.yaml): a
# message never waits in a queue, so the discipline cannot change a run (a drop_newest and a
# per_topic bag of Test 1 seed 0 are identical); with share_unlimited:=1 they run under the
# first discipline only and the others link to it.
UNLIMITED_TESTS = ('test1',)


def options(argv, environ):
    """The settings: name:=value arguments over the environment's NAME over the defaults;
    ValueError (the one line to print) for an unknown argument or discipline."""
    opts = {name: environ.get(name.upper()) or default for name, default in DEFAULTS}
    for token in argv:
        name, sep, value = token.partition(':=')
        if not sep or name not in opts:
            raise ValueError('%s: valid: %s (name:=value)' % (token, ', '.join(n for n, _ in DEFAULTS)))
        opts[name] = value
    for d in opts['disciplines'].split():
        if d not in DISCIPLINES:
            raise ValueError('disciplines:=%s: %s is not one of %s' % (opts['disciplines'], d, ', '.join(DISCIPLINES)))
    return opts


def overrides(discipline):
    """The batch runner's set:= for a discipline."""
    if discipline == 'unbounded':
        return '/globalsync/max_queue=0'
    return '/globalsync/queue_discipline=%s' % discipline


def missing(out, seeds):
    """The seeds of the seed list without a run.bag in OUT/seed<N>/, as a seeds:= text ('' when none)."""
    from swarm_runtime.batch.cli import parse_seeds
    todo = [s for s in parse_seeds(seeds) if not os.path.isfile(os.path.join(out, 'seed%d' % s, 'run.bag'))]
    return ','.join(map(str, todo))


def batch(opts, test, discipline, out, seeds):
    """One batch run of a test over the seeds; its status is not checked (an unverified seed is a result)."""
    cmd = [sys.executable, '-m', 'swarm_runtime.batch', 'channel:=%s' % test, 'agents:=3', 'seeds:=%s' % seeds,
           'out:=%s' % out, 'jobs:=%s' % opts['jobs'], 'duration:=0', 'time_limit:=3000', 'set:=%s' % overrides(discipline)]
    env = dict(os.environ)
    env.setdefault('PYTHONHASHSEED', '0')   # as the batch runtime pins it (without re-executing)
    print('fidelity_table: %s' % ' '.join(cmd[2:]), flush=True)
    subprocess.call(cmd, env=env)


def run_all(opts):
    disciplines = opts['disciplines'].split()
    for discipline in disciplines:
        for test in opts['tests'].split():
            out = os.path.join(opts['out'], discipline, test, 'seeds')
            if opts['share_unlimited'] == '1' and test in UNLIMITED_TESTS and discipline != disciplines[0]:
                link = os.path.join(opts['out'], discipline, test)
                if not os.path.lexists(link):
                    os.makedirs(os.path.dirname(link), exist_ok=True)
                    os.symlink(os.path.join('..', disciplines[0], test), link)
                print('fidelity_table: %s %s: the %s runs (unlimited channel, no queue)' % (discipline, test, disciplines[0]),
                      flush=True)
                continue
            seeds = missing(out, opts['seeds']) if opts['reuse'] == '1' else opts['seeds']
            if not seeds:
                print('fidelity_table: %s %s: every seed reused' % (discipline, test), flush=True)
                continue
            batch(opts, test, discipline, out, seeds)


def analyse_missing(folder):
    """analysis.pipeline for every seed of a folder with a run.bag but no metrics.json (an analysis
    that failed); returns the seeds analysed."""
    from analysis import pipeline
    done = []
    for name in sorted(os.listdir(folder)) if os.path.isdir(folder) else []:
        seed = os.path.join(folder, name)
        if os.path.isfile(os.path.join(seed, 'run.bag')) and not os.path.isfile(os.path.join(seed, 'metrics.json')):
            try:
                pipeline.analyse_bag(os.path.join(seed, 'run.bag'), seed)
                done.append(name)
            except Exception as err:   # a damaged bag: the seed stays out of the summary
                print('fidelity_table: %s: analysis failed (%s: %s)' % (seed, type(err).__name__, err), flush=True)
    return done


def summarise(opts):
    """analysis.multiseed over each discipline's folder (summary.md, summary.json there)."""
    from analysis import multiseed
    for discipline in opts['disciplines'].split():
        for test in opts['tests'].split():
            again = analyse_missing(os.path.join(opts['out'], discipline, test, 'seeds'))
            if again:
                print('fidelity_table: %s %s: analysed again: %s' % (discipline, test, ' '.join(again)), flush=True)
        print('fidelity_table: summarise_seeds %s' % os.path.join(opts['out'], discipline), flush=True)
        multiseed.main(['-q', os.path.join(opts['out'], discipline)])


def write_table(opts):
    """analysis.fidelity over OUT, to the screen and OUT/table.md; its status."""
    from analysis import fidelity
    text = fidelity.table(opts['out'], opts['disciplines'].split())
    sys.stdout.write(text)
    with open(os.path.join(opts['out'], 'table.md'), 'w') as f:
        f.write(text)
    return 0


def main(argv=None):
    """fidelity_table's command line; returns the exit status (module docstring)."""
    argv = sys.argv[1:] if argv is None else list(argv)
    if any(a in ('-h', '--help') for a in argv):
        sys.stdout.write(__doc__)
        return 0
    try:
        opts = options(argv, os.environ)
    except ValueError as err:
        sys.stderr.write('fidelity_table: %s\n' % err)
        return 2
    run_all(opts)
    if opts['summary'] != '1':
        return 0
    os.makedirs(opts['out'], exist_ok=True)
    summarise(opts)
    return write_table(opts)
