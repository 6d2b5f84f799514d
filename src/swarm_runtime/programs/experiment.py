"""experiment: one thesis test end to end.

usage: experiment TEST OUT [name:=value ...]    (TEST: test1..test4 or a channel yaml)

Runs the scenario on the simulated clock until the mission is verified or the time limit passes
(run_scenario, or with RUNTIME=batch in the environment the batch runtime: one process, exact
sim time), records every topic to OUT/run.bag, analyses the bag into OUT/ (figures, report.md,
metrics.json; analysis.cli) and says where the report is. Every argument is checked first
(swarm_runtime.launch_args, fault files' entries included): a bad one is one line, nothing is
created or run. Needs the workspace sourced (`make run` sources it).

The console shows the runner's lines (master URI, progress, verdict, errors, closing line);
everything the nodes print is in OUT/run.log.

Exit status: 0 MISSION VERIFIED, 1 not verified (time_limit, or duration reached without
MISSION VERIFIED), 2 a bad argument, parameter or mission file (nothing run, nothing analysed),
3 a node died, 4 the analysis failed or there was no bag to analyse, 130 interrupted. With 1,
3 and 130 the bag, if any, is still analysed. Ctrl-C or SIGTERM: the runner is told (it closes
its bag and ends with 130) and the status is 130; one during the analysis stops it, also 130.
"""
import os
import signal
import subprocess
import sys
import time

from swarm_main.world.fault_file import load_faults
from swarm_runtime import launch_args

RUNTIMES = ('live', 'batch')


def check(test, rest, runtime):
    """The one-line error for bad arguments, or ''."""
    if runtime not in RUNTIMES:
        return 'RUNTIME=%s: unknown value; valid: %s' % (runtime, ', '.join(RUNTIMES))
    if runtime == 'batch':   # the batch runner's own arguments (set:=) are its to check
        from swarm_runtime.batch.cli import split_args
        rest = split_args(rest)[1]
    try:
        launch_args.parse(['channel:=%s' % test] + rest, load_faults=load_faults)
    except launch_args.ArgError as err:
        return str(err)
    return ''


def runner(runtime):
    """The command that runs the scenario: the same programs as the shims, by module."""
    if runtime == 'batch':
        return [sys.executable, '-m', 'swarm_runtime.batch']
    return [sys.executable, '-m', 'swarm_runtime.programs.run_scenario']


def analyse(bag, out):
    """analysis.cli on the bag; True if it wrote the report."""
    from analysis.cli import main as analyse_bag
    try:
        return analyse_bag(['-q', bag, out]) == 0
    except Exception as err:   # the run's status stands; say what failed
        sys.stderr.write('experiment: analysis raised %s: %s\n' % (type(err).__name__, err))
        return False


def main(argv=None):
    """experiment's command line; returns the exit status (module docstring)."""
    signal.signal(signal.SIGTERM, signal.default_int_handler)   # SIGTERM as Ctrl-C
    try:
        return _main(sys.argv[1:] if argv is None else list(argv))
    except KeyboardInterrupt:
        sys.stderr.write('experiment: status 130, interrupted\n')
        return 130


def _main(argv):
    if any(a in ('-h', '--help') for a in argv):
        sys.stdout.write(__doc__)
        return 0
    if len(argv) < 2:
        sys.stderr.write('usage: experiment TEST OUT [name:=value ...]\n')
        return 2
    test, out, rest = argv[0], argv[1], argv[2:]
    runtime = os.environ.get('RUNTIME') or 'live'
    message = check(test, rest, runtime)
    if message:   # before anything is created or started
        sys.stderr.write('experiment: %s\n' % message)
        return 2
    out = os.path.abspath(out)
    os.makedirs(out, exist_ok=True)
    bag = os.path.join(out, 'run.bag')
    for stale in (bag, bag + '.active'):
        if os.path.exists(stale):
            os.remove(stale)
    print('experiment: %s -> %s (progress every 10 s of wall time)' % (test, out), flush=True)
    env = dict(os.environ)
    env.setdefault('PYTHONHASHSEED', '0')   # the batch runtime pins it anyway (by re-executing)
    start = time.monotonic()
    proc = subprocess.Popen(runner(runtime) + ['--log', os.path.join(out, 'run.log'),
                                               'channel:=%s' % test, 'bag:=%s' % bag] + rest, env=env)
    interrupted = False
    while True:
        try:
            status = proc.wait()
            break
        except KeyboardInterrupt:
            # Ctrl-C reaches the runner too, SIGTERM or a signal to this process alone does not:
            # pass it on (a second one is harmless); the runner closes its bag and ends with 130
            if not interrupted:
                interrupted = True
                proc.send_signal(signal.SIGINT)
    if status < 0:
        status = 130 if status in (-signal.SIGINT, -signal.SIGTERM) else 3
    print('experiment: scenario ended with status %d after %d s wall' % (status, time.monotonic() - start),
          flush=True)
    if status == 2:
        sys.stderr.write('experiment: nothing analysed (the line above names the bad argument, parameter or file)\n')
        return 2
    if not os.path.isfile(bag):
        bag += '.active'   # a recorder that did not close its bag
    if not os.path.isfile(bag):
        sys.stderr.write('experiment: no bag at %s/run.bag, nothing to analyse; the run\'s output is in '
                         '%s/run.log\n' % (out, out))
        return 4 if status <= 1 else status
    try:
        analysed = analyse(bag, out)
    except KeyboardInterrupt:
        sys.stderr.write('experiment: status 130, interrupted during the analysis; bag %s\n' % bag)
        return 130
    if not analysed:
        sys.stderr.write('experiment: analysis failed\n')
        return 4 if status <= 1 else status
    print('experiment: report at %s' % os.path.join(out, 'report.md'))
    return status


if __name__ == '__main__':
    sys.exit(main())
