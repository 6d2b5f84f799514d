"""A sweep from its tasks to OUT: lock, skip what is done, run the rest on an engine, write each
seed's folder as its result arrives, then seeds.json, the summary and the tables.

Exit status (as ``batch seeds:=``): the largest of the seeds' statuses, 4 if an analysis failed
(and no seed did worse), 130 on Ctrl-C (only complete folders are left), 5 when the engine went
away (a Dask scheduler that stopped answering: the seeds done so far are complete folders, the
others are not started again and no summary is written).
"""
import os
import sys
import time

from swarm_runtime.sweep import engines, spec, store, summary

INTERRUPTED = 130
ENGINE_LOST = 5
PLAIN_PERIOD = 10.0   # s between progress lines when stderr is not a terminal


class Progress(object):
    """A tqdm bar on a terminal (done/total, failed, elapsed, ETA); else one line every 10 s."""

    def __init__(self, total, done, stream=sys.stderr):
        self.total, self.done, self.initial_done, self.failed = total, done, done, 0
        self.stream, self.start, self.last = stream, time.monotonic(), time.monotonic()
        self.bar = None
        if stream.isatty():
            from tqdm import tqdm
            self.bar = tqdm(total=total, initial=done, file=stream, unit='seed', dynamic_ncols=True,
                            desc='sweep', postfix={'failed': 0})

    def advance(self, failed):
        self.done += 1
        self.failed += bool(failed)
        if self.bar is not None:
            self.bar.set_postfix(failed=self.failed, refresh=False)
            self.bar.update(1)
        self.tick()

    def note(self, line):
        if self.bar is not None:
            self.bar.write(line, file=self.stream)
        else:
            self.stream.write(line + '\n')
            self.stream.flush()

    def tick(self, force=False):
        now = time.monotonic()
        if self.bar is not None or not (force or now - self.last >= PLAIN_PERIOD):
            return
        self.last = now
        elapsed = now - self.start
        ran = self.done - self.initial_done
        eta = '%.0f s' % (elapsed / ran * (self.total - self.done)) if ran else '-'
        self.note('sweep: %d/%d seeds done, %d failed, %.0f s elapsed, ETA %s'
                  % (self.done, self.total, self.failed, elapsed, eta))

    def close(self):
        if self.bar is not None:
            self.bar.close()


def run(sweep, screen=sys.stdout):
    """Run a checked Sweep (spec.load); returns the exit status."""
    s = sweep.settings
    out = s['out']
    try:
        held = store.lock(out)
    except store.LockedError as err:
        sys.stderr.write('sweep: %s\n' % err)
        return 2
    try:
        return _run_locked(sweep, out, screen)
    finally:
        held.close()


def _run_locked(sweep, out, screen):
    s = sweep.settings
    store.clean_partials(out, sweep.tasks)
    commit = store.commit()
    todo, statuses, analysis_failed = [], [], False
    for task in sweep.tasks:
        task['hash'] = spec.config_hash(task, commit)
        folder = os.path.join(out, task['folder'])
        if not s['fresh'] and store.is_done(folder, task['hash']):
            statuses.append(store.record(folder)['status'])
        else:
            todo.append(task)
    screen.write('sweep: %s: %d point(s) x tests x seeds = %d seed(s), %d to run, %d done before -> %s\n'
                 % (sweep.name, len(sweep.points), len(sweep.tasks), len(todo), len(sweep.tasks) - len(todo), out))
    screen.flush()
    progress = Progress(len(sweep.tasks), len(sweep.tasks) - len(todo))
    engine = None
    interrupted = lost = False
    try:
        if todo:
            engine = engines.make(s)
            screen.write('sweep: %s\n' % engine.describe())
            screen.flush()
            pending = {engine.submit(t, s['wall_limit']): t for t in todo}
            while pending:
                finished = [f for f in pending if f.done()]
                if not finished:
                    engine.check()
                    progress.tick()
                    time.sleep(0.2)
                    continue
                for f in finished:
                    task = pending.pop(f)
                    result = f.result()
                    rec = store.write_seed(out, task, result, task['hash'])
                    statuses.append(rec['status'])
                    analysis_failed = analysis_failed or bool(rec['analysis_error'])
                    failed = rec['status'] not in (0, 1) or rec['analysis_error']
                    if failed:
                        progress.note('sweep: %s %s seed %d: status %d%s; log %s'
                                      % (task['point'], task['test'], task['seed'], rec['status'],
                                         ' (%s)' % (rec.get('error') or 'analysis failed: %s' % rec['analysis_error']),
                                         os.path.join(out, task['folder'], 'run.log')))
                    progress.advance(failed)
    except KeyboardInterrupt:
        interrupted = True
    except engines.EngineLost as err:
        lost = True
        progress.close()
        sys.stderr.write('sweep: %s; %d seed(s) not run, the folders written are complete, no summary\n'
                         % (err, len(sweep.tasks) - len(statuses)))
    finally:
        progress.close()
        if engine is not None:
            engine.close(interrupted=interrupted or lost)
    if interrupted:
        store.clean_partials(out, sweep.tasks)
        sys.stderr.write('sweep: interrupted; %d of %d seed(s) have complete folders in %s\n'
                         % (len(statuses), len(sweep.tasks), out))
        return INTERRUPTED
    if lost:
        return ENGINE_LOST
    store.write_seeds_json(out, sweep)
    if s['summary'] == 'claims':
        res = summary.claims_summary(sweep)
        screen.write('sweep: summary at %s\n' % res['md'])
    else:
        summary.sweep_summary(sweep)
        screen.write('sweep: summary at %s\n' % os.path.join(out, 'summary.md'))
    for kind, path in summary.tables(sweep):
        screen.write('sweep: %s table at %s\n' % (kind, path))
    status = max(statuses) if statuses else 0
    if status == 0 and analysis_failed:
        status = 4
    verified = sum(1 for st in statuses if st == 0)
    screen.write('sweep: %d of %d seed(s) verified; status %d\n' % (verified, len(statuses), status))
    return status
