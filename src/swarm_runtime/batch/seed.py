"""One seed of a sweep, analysed from memory: ``run_seed(args, outdir)``.

The batch run's recorder keeps every message (topic, record time, class, bytes) in memory; the
analysis builds its RunData from them (analysis.bagreader.run_from_records, the same RunData
``read_run`` gives for the bag of that run) and writes ``metrics.json`` and ``report.md`` into
``outdir`` without writing and re-reading a bag. ``keep_bag`` also writes ``outdir/run.bag``
(the same bytes as ``batch bag:=``); ``figures`` draws the PNGs. The run's arguments name
``outdir/run.bag`` either way, so the run (its parameters, its /scenario) is the one
``batch bag:=outdir/run.bag`` makes: metrics.json equals that bag's ``analyse_bag`` output
(``source`` is the bag's path with ``keep_bag``, the folder without).
"""
import os
import sys
import time


def run_seed(args, outdir, keep_bag=False, figures=False, verbose=False, log_name='run.log'):
    """Run the scenario ``args`` (batch scenario arguments as text) into ``outdir``; returns
    {'status', 'verdict', 'mission_time', 'wall_s', 'analysis_error', 'metrics'} (metrics: the
    metrics.json dict, None if the analysis failed)."""
    from swarm_runtime.batch.runner import BatchRun
    os.makedirs(outdir, exist_ok=True)
    bag = os.path.join(outdir, 'run.bag')
    args = dict(args, bag=bag)
    wall = time.monotonic()
    run = None
    with open(os.path.join(outdir, log_name), 'w') as log, open(os.devnull, 'w') as quiet:
        stderr = sys.stderr
        sys.stderr = quiet     # every line is in the log; the caller prints one line per seed
        try:
            run = BatchRun(args, bag=bag if keep_bag else None, screen=quiet, verbose=verbose,
                           log_file=log, keep_records=analysed_topic())
            status = run.run()
        except KeyboardInterrupt:   # the bag is closed; nothing analysed
            status = 130
        finally:
            sys.stderr = stderr
    wall = time.monotonic() - wall
    metrics, error = None, None
    if status != 130:
        try:
            metrics = analyse_records(run.recorder.records, outdir, figures=figures,
                                      source=os.path.abspath(bag if keep_bag else outdir))
        except Exception as err:   # the run's status stands; the caller says what failed
            error = '%s: %s' % (type(err).__name__, err)
        run.recorder.records = None
    verdict = (metrics or {}).get('verdict') or {}
    return {'status': status, 'verdict': verdict.get('text'), 'mission_time': verdict.get('time'),
            'wall_s': round(wall, 1), 'analysis_error': error, 'metrics': metrics}


def analysed_topic():
    """The recorder's ``keep``: the bytes of the topics the analysis reads, of the others only
    that they were sent (counts and times: analysis.bagreader.run_from_records)."""
    from analysis.bagreader import _wanted
    return _wanted


def analyse_records(records, outdir, figures=False, source=None):
    """metrics.json (and report.md, and with ``figures`` the PNGs) in ``outdir`` from a
    recorder's in-memory records; returns the metrics dict. ``source``: metrics' ``source``
    (default: ``outdir``)."""
    import logging
    logging.getLogger('matplotlib').setLevel(logging.WARNING)
    from analysis.bagreader import run_from_records
    from analysis.pipeline import analyse_run
    run = run_from_records(records, source=source or os.path.abspath(outdir), name='run')
    return analyse_run(run, outdir, draw_figures=figures)['metrics']
