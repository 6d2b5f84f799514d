"""One seed of a sweep: ``run_seed(task) -> result`` and ``run_isolated(task, wall_limit)``.

``run_seed`` runs the batch runner and the analysis of its messages in memory
(swarm_runtime.batch.seed.run_seed: BatchRun, then analysis.pipeline, no bag read back) in a
scratch folder and returns the folder's files as bytes with the run's status: metrics.json,
report.md and run.log; run.bag is written only with ``keep_bags``, the figures drawn only with
``figures`` (the task's: spec.py sets it for every seed with ``figures: true``, else for the
lowest seed of the sweep file's range per point and test). The files a task names travel in it
(``materialise``): a worker needs the package, not the client's file system.

``run_isolated`` is what the engines call: ``run_seed`` in a process of its own with
PYTHONHASHSEED=0, whatever the worker's environment (a Dask worker does not inherit the batch
runner's pinned hash seed, and the iteration order of a set of agent names must not differ),
stopped at ``wall_limit`` wall seconds (status 3, ``timeout``). That process is forked from a
seed server (``python3 -m swarm_runtime.sweep.seed --serve``, one per engine thread, started
with PYTHONHASHSEED=0), which has imported the batch runner, every node module and the
analysis once: a seed skips about half a CPU second of imports, and every seed still starts
from the same state, that of a server that has run nothing. The server dies with the thread
that started it, and a seed with its server (PR_SET_PDEATHSIG), so a killed worker leaves no
seed running.
"""
import hashlib
import os
import pickle
import select
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time

TIMEOUT_STATUS = 3
_lock = threading.Lock()
_local = threading.local()  # this thread's SeedServer
_servers = set()            # every SeedServer of this process (killed on Ctrl-C, else closed)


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
    """run_seed in a process of its own (forked by this thread's seed server), stopped after
    wall_limit s (the engines' call)."""
    start = time.monotonic()
    server = getattr(_local, 'server', None)
    if server is None or not server.alive():
        server = _local.server = SeedServer()
    with tempfile.TemporaryDirectory(prefix='sweep_task_') as tmp:
        out = os.path.join(tmp, 'result.pickle')
        with open(os.path.join(tmp, 'task.pickle'), 'wb') as f:
            pickle.dump(task, f)
        log = os.path.join(tmp, 'stderr')
        code = server.run(os.path.join(tmp, 'task.pickle'), out, log, start + wall_limit)
        if code is None:
            return _failed(task, TIMEOUT_STATUS, time.monotonic() - start, 'stopped at the wall limit of %.0f s'
                           % wall_limit, timeout=True)
        if code == 0 and os.path.isfile(out):
            with open(out, 'rb') as f:
                return pickle.load(f)
        tail = ''
        if os.path.isfile(log):
            with open(log, errors='replace') as f:
                tail = f.read()[-2000:]
        return _failed(task, TIMEOUT_STATUS if code < 0 else 3, time.monotonic() - start,
                       'seed process ended with %d: %s' % (code, tail.strip().splitlines()[-1:] or ''))


class ServerLost(RuntimeError):
    """The seed server ended (it is started again for the next seed)."""


class SeedServer(object):
    """A ``--serve`` process of this thread: ``run(task, result, log, deadline)`` -> the seed's
    exit code, or None when it was killed at the deadline (time.monotonic())."""

    def __init__(self):
        self.errors = tempfile.TemporaryFile()
        self.proc = subprocess.Popen([sys.executable, '-m', 'swarm_runtime.sweep.seed', '--serve'],
                                     env=dict(os.environ, PYTHONHASHSEED='0'), stdin=subprocess.PIPE,
                                     stdout=subprocess.PIPE, stderr=self.errors, start_new_session=True,
                                     preexec_fn=_die_with_parent)
        self.buffer = b''
        self.child = self.last_child = None     # the pid of the seed running, of the last one
        self.last_exit = None                   # the last seed's exit code (-9: killed)
        with _lock:
            _servers.add(self)

    def alive(self):
        return self.proc.poll() is None

    def run(self, task_path, result_path, log_path, deadline):
        try:
            self.proc.stdin.write(('%s\t%s\t%s\n' % (task_path, result_path, log_path)).encode())
            self.proc.stdin.flush()
            self.child = self.last_child = int(self._line(None).split()[1])
            line = self._line(deadline)
            if line is None:     # the wall limit: kill the seed, then hear the server reap it
                self.kill_child()
                self.last_exit = int(self._line(None).split()[1])
                return None
            self.last_exit = int(line.split()[1])
            return self.last_exit
        except (OSError, ValueError, IndexError, ServerLost):
            self.kill()
            self.errors.seek(0)
            why = self.errors.read().decode(errors='replace').strip().splitlines()[-1:]
            with open(log_path, 'a') as f:
                f.write('sweep: the seed server ended: %s\n' % (why[0] if why else 'no message'))
            return 1
        finally:
            self.child = None

    def _line(self, deadline):
        """The server's next line, or None at the deadline; ServerLost if it ended."""
        fd = self.proc.stdout.fileno()
        while b'\n' not in self.buffer:
            wait = None if deadline is None else max(0.0, deadline - time.monotonic())
            if not select.select([fd], [], [], wait)[0]:
                return None
            chunk = os.read(fd, 4096)
            if not chunk:
                raise ServerLost('seed server ended')
            self.buffer += chunk
        line, self.buffer = self.buffer.split(b'\n', 1)
        return line.decode()

    def kill_child(self):
        pid = self.child
        if pid is None:
            return
        for kill in (lambda: os.killpg(pid, signal.SIGKILL), lambda: os.kill(pid, signal.SIGKILL)):
            try:
                kill()
            except OSError:
                pass

    def close(self):
        """End the server when it is idle (its stdin closed), else kill it."""
        try:
            self.proc.stdin.close()
            self.proc.wait(timeout=10)
        except (OSError, subprocess.TimeoutExpired):
            self.kill()
        self.errors.close()

    def kill(self):
        self.kill_child()
        try:
            os.killpg(self.proc.pid, signal.SIGKILL)
        except OSError:
            pass
        self.proc.wait()


def _failed(task, status, wall, why, timeout=False):
    return {'seed': task['seed'], 'status': status, 'verdict': None, 'mission_time': None,
            'wall_s': round(wall, 1), 'analysis_error': None, 'error': why, 'timeout': timeout,
            'workdir': None, 'files': {'run.log': ('sweep: %s\n' % why).encode()}}


def kill_all():
    """Stop every seed of this process and its server (the local engine on Ctrl-C)."""
    for s in _take_servers():
        s.kill()


def close_servers():
    """End every seed server of this process (the local engine's close)."""
    for s in _take_servers():
        s.close()


def _take_servers():
    with _lock:
        servers = list(_servers)
        _servers.clear()
    return servers


def preload():
    """Import what a seed runs: the batch runner, every node's module, the analysis."""
    import importlib
    from swarm_runtime import node_table
    modules = {'swarm_runtime.batch.seed', 'swarm_runtime.batch.runner', 'analysis.pipeline', 'rosbag'}
    for node in node_table.NODES.values():
        modules.add(node.cls.split(':')[0])
        modules.update(ref.split(':')[0] for ref in (node.uses or {}).values())
    for name in sorted(modules):
        importlib.import_module(name)


def serve():
    """The seed server: reads 'TASK\\tRESULT\\tLOG' lines, forks a child per line that runs main
    on it with its output in LOG, and writes 'pid N' and then 'exit CODE' for each."""
    import gc
    preload()
    gc.collect()
    gc.freeze()     # the imported modules: no child copies or scans them again
    for line in sys.stdin:
        task_path, result_path, log_path = line.rstrip('\n').split('\t')
        sys.stdout.flush()
        sys.stderr.flush()
        pid = os.fork()
        if pid == 0:
            _child(task_path, result_path, log_path)
        sys.stdout.write('pid %d\n' % pid)
        sys.stdout.flush()
        _, status = os.waitpid(pid, 0)
        sys.stdout.write('exit %d\n' % os.waitstatus_to_exitcode(status))
        sys.stdout.flush()
    return 0


def _child(task_path, result_path, log_path):
    """A forked seed: its own session, dies with the server, output in LOG; never returns."""
    code = 1
    try:
        os.setsid()
        _die_with_parent()
        fd = os.open(log_path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
        os.dup2(fd, 1)
        os.dup2(fd, 2)
        os.close(fd)
        fd = os.open(os.devnull, os.O_RDONLY)
        os.dup2(fd, 0)
        os.close(fd)
        code = main([task_path, result_path])
    except SystemExit as err:
        code = err.code if isinstance(err.code, int) else 1
    except BaseException:
        import traceback
        traceback.print_exc()
    finally:
        try:
            sys.stdout.flush()
            sys.stderr.flush()
        finally:
            os._exit(code)


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if argv == ['--serve']:
        return serve()
    with open(argv[0], 'rb') as f:
        task = pickle.load(f)
    result = run_seed(task)
    with open(argv[1] + '.tmp', 'wb') as f:
        pickle.dump(result, f)
    os.replace(argv[1] + '.tmp', argv[1])
    return 0


if __name__ == '__main__':
    sys.exit(main())
