"""sweep: run a sweep file (config/sweeps/*.yaml, format in docs/sweeps.md) on an engine.

usage: sweep FILE [out:=DIR] [engine:=local|dask] [jobs:=N] [scheduler:=tcp://HOST:8786]
             [tests:=test1,test2] [seeds:=0-19] [points:=a,b] [fresh:=true] [keep_bags:=true]
             [figures:=true] [wall_limit:=SECONDS]

FILE is a path or the name of a file of config/sweeps/ (reproduce, sensitivity, faults,
improved). Every (point, test, seed) is one task that runs in a process of its own; its folder
OUT/<point>/<test>/seed<N>/ (the sweep's layout) holds what ``batch seeds:=`` writes for a seed
(run.log, metrics.json, report.md; figures only with figures:=true or for each point and test's
first seed, run.bag only with keep_bags:=true) and sweep.json (status, configuration hash).
Then OUT/summary.md and summary.json, and the sweep file's tables.

  out:=DIR          default results/sweeps/<file name>; one sweep at a time (a lock)
  engine:=local     jobs:=N worker processes on this host (default: every core)
  engine:=dask      Dask distributed: scheduler:=URL joins a running cluster (docs/many-machines.md),
                    else a local cluster of jobs:=N single-threaded workers
  tests:= seeds:= points:=   run a part of the file (points by name)
  fresh:=true       recompute every seed (default: skip a seed whose folder has the same
                    configuration hash, the package's commit included)
  wall_limit:=S     stop a seed that runs longer than S wall seconds (default: the file's, else 1800)

Progress: a bar on a terminal, else a line every 10 s; a failed seed is named with its status
and log. Exit status: the largest of the seeds' (0 verified, 1 not verified, 3 a node raised or
the seed was stopped), 4 if an analysis failed, 2 a bad sweep file or option (one line names the
key) or OUT in use, 5 the engine went away, 130 interrupted by Ctrl-C or SIGTERM (only complete
seed folders remain).
Needs a sourced workspace.
"""
import signal
import sys


def main(argv=None):
    """sweep's command line; returns the exit status (module docstring)."""
    argv = sys.argv[1:] if argv is None else list(argv)
    if not argv or any(a in ('-h', '--help') for a in argv):
        sys.stdout.write(__doc__)
        return 0 if argv else 2
    # Ctrl-C and SIGTERM end the sweep the same way (130, complete folders only), also when it
    # was started with SIGINT ignored (a background job of a script), as the batch runner does.
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, signal.default_int_handler)
    from swarm_runtime.sweep import driver, spec
    try:
        path, opts = spec.parse_options(argv)
        sweep = spec.load(path, opts)
    except spec.SweepError as err:
        sys.stderr.write('sweep: %s\n' % err)
        return 2
    try:
        return driver.run(sweep)
    except KeyboardInterrupt:
        sys.stderr.write('sweep: interrupted\n')
        return driver.INTERRUPTED
