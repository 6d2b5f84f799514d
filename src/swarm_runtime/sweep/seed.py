"""One seed of a sweep: ``run_seed(task) -> result`` and ``run_isolated(task, wall_limit)``.

``run_seed`` runs the batch runner and the analysis of its messages in memory
(swarm_runtime.batch.seed.run_seed: BatchRun, then analysis.pipeline, no bag read back) in a
scratch folder and returns the folder's files as bytes with the run's status: metrics.json,
report.md and run.log; run.bag is written only with ``keep_bags``, the figures drawn only with
``figures`` (the task's: spec.py sets it for every seed with ``figures: true``, else for the
lowest seed of the sweep file's range per point and test). The files a task names travel in it
(``materialise``): a worker needs the package, not the client's file system.

``run_isolated`` is what the engines call: ``run_seed`` in a subprocess of its own
(``python3 -m swarm_runtime.sweep.seed``) with PYTHONHASHSEED=0, whatever the worker's
environment (a Dask worker does not inherit the batch runner's pinned hash seed, and the
iteration order of a set of agent names must not differ), stopped at ``wall_limit`` wall
seconds (status 3, ``timeout``). The subprocess dies with the thread that started it
(PR_SET_PDEATHSIG), so a killed worker leaves no seed running.
"""
import hashlib
import os
import pickle
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time

TIMEOUT_STATUS = 3
_running = set()            # the seed subprocesses of this process (killed on Ctrl-C)
_lock = threading.Lock()


def materialise(task, root=None):
    """The task's arguments with every file argument at a path holding its contents: the
    client's path when this host has the same file there (so the recorded configuration is the
    same on every engine), else <tmp>/adaptive_autonomy_sweep/<sha256>/<name>."""
    args = dict(task['args'])
    for key, f in task['files'].items():
        path = f['path']
        try:
            with open(path, 'rb') as fh:
                same = fh.read() == f['content']
        except OSError:
            same = False
        if not same:
            digest = hashlib.sha256(f['content']).hexdigest()[:16]
            folder = os.path.join(root or tempfile.gettempdir(), 'adaptive_autonomy_sweep', digest)
            os.makedirs(folder, exist_ok=True)
            path = os.path.join(folder, os.path.basename(f['path']))
            if not os.path.isfile(path):
                tmp = '%s.%d' % (path, os.getpid())
                with open(tmp, 'wb') as fh:
                    fh.write(f['content'])
                os.replace(tmp, path)
        args[key] = path
    return args


def run_seed(task):
    """The seed in this process; {'status', 'verdict', 'mission_time', 'wall_s', 'analysis_error',
    'workdir', 'files': {name: bytes}}. Needs PYTHONHASHSEED pinned for a reproducible bag."""
    from swarm_runtime.batch.seed import run_seed as batch_seed
    args = materialise(task)
    work = tempfile.mkdtemp(prefix='sweep_seed_')
    try:
        folder = os.path.join(work, 'seed%d' % task['seed'])
        r = batch_seed(dict(args, seed=str(task['seed'])), folder, keep_bag=task['keep_bags'],
                       figures=task['figures'])
        files = {}
        for name in sorted(os.listdir(folder)):
            with open(os.path.join(folder, name), 'rb') as f:
                files[name] = f.read()
        return {'seed': task['seed'], 'status': r['status'], 'verdict': r['verdict'],
                'mission_time': r['mission_time'], 'wall_s': r['wall_s'], 'analysis_error': r['analysis_error'],
                'workdir': folder, 'files': files, 'timeout': False}
    finally:
        shutil.rmtree(work, ignore_errors=True)


def _die_with_parent():
    try:
        import ctypes
        ctypes.CDLL('libc.so.6', use_errno=True).prctl(1, signal.SIGKILL)   # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass


def run_isolated(task, wall_limit=1800.0):
    """run_seed in a subprocess with PYTHONHASHSEED=0, stopped after wall_limit s (engines' call)."""
    env = dict(os.environ, PYTHONHASHSEED='0')
    start = time.monotonic()
    with tempfile.TemporaryDirectory(prefix='sweep_task_') as tmp:
        out = os.path.join(tmp, 'result.pickle')
        with open(os.path.join(tmp, 'task.pickle'), 'wb') as f:
            pickle.dump(task, f)
        log = open(os.path.join(tmp, 'stderr'), 'w+')
        proc = subprocess.Popen([sys.executable, '-m', 'swarm_runtime.sweep.seed', os.path.join(tmp, 'task.pickle'), out],
                                env=env, stdin=subprocess.DEVNULL, stdout=log, stderr=log,
                                start_new_session=True, preexec_fn=_die_with_parent)
        with _lock:
            _running.add(proc)
        try:
            proc.wait(timeout=wall_limit)
        except subprocess.TimeoutExpired:
            _kill(proc)
            return _failed(task, TIMEOUT_STATUS, time.monotonic() - start, 'stopped at the wall limit of %.0f s'
                           % wall_limit, timeout=True)
        finally:
            with _lock:
                _running.discard(proc)
        if proc.returncode == 0 and os.path.isfile(out):
            with open(out, 'rb') as f:
                return pickle.load(f)
        log.seek(0)
        tail = log.read()[-2000:]
        return _failed(task, TIMEOUT_STATUS if proc.returncode < 0 else 3, time.monotonic() - start,
                       'seed process ended with %d: %s' % (proc.returncode, tail.strip().splitlines()[-1:] or ''))


def _failed(task, status, wall, why, timeout=False):
    return {'seed': task['seed'], 'status': status, 'verdict': None, 'mission_time': None,
            'wall_s': round(wall, 1), 'analysis_error': None, 'error': why, 'timeout': timeout,
            'workdir': None, 'files': {'run.log': ('sweep: %s\n' % why).encode()}}


def _kill(proc):
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except OSError:
        pass
    proc.wait()


def kill_all():
    """Stop every seed subprocess of this process (the local engine on Ctrl-C)."""
    with _lock:
        procs = list(_running)
    for p in procs:
        _kill(p)


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    with open(argv[0], 'rb') as f:
        task = pickle.load(f)
    result = run_seed(task)
    with open(argv[1] + '.tmp', 'wb') as f:
        pickle.dump(result, f)
    os.replace(argv[1] + '.tmp', argv[1])
    return 0


if __name__ == '__main__':
    sys.exit(main())
