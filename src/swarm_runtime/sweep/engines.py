"""The engines a sweep runs its seeds on; each gives ``submit(task) -> future``, ``close()``.

- ``LocalEngine(jobs)``: ``jobs`` threads, each driving one seed process at a time
  (seed.run_isolated: forked by the thread's seed server), so every seed runs in a process of
  its own;
- ``DaskEngine(jobs, scheduler)``: Dask distributed. With ``scheduler`` (tcp://HOST:8786) the
  client joins that cluster; without, it starts a LocalCluster of ``jobs`` worker processes of
  one thread each. Every seed is one task (seed.run_isolated, the task's files inside it);
  results come back to the client, which writes the folders.

A future has ``done()`` and ``result()``; ``EngineLost`` from result() means the engine went
away (a Dask scheduler that stopped answering).
"""
import concurrent.futures

from swarm_runtime.sweep import seed as seed_mod


class EngineLost(RuntimeError):
    """The engine went away; str() is the line to print."""


class LocalEngine(object):
    name = 'local'

    def __init__(self, jobs):
        self.jobs = jobs
        self.pool = concurrent.futures.ThreadPoolExecutor(jobs, thread_name_prefix='sweep-seed')

    def describe(self):
        return 'engine local, %d worker(s)' % self.jobs

    def submit(self, task, wall_limit):
        return self.pool.submit(seed_mod.run_isolated, task, wall_limit)

    def check(self):
        pass

    def close(self, interrupted=False):
        if interrupted:
            self.pool.shutdown(wait=False, cancel_futures=True)
            seed_mod.kill_all()
        self.pool.shutdown(wait=True, cancel_futures=True)
        seed_mod.close_servers()


class DaskEngine(object):
    name = 'dask'

    def __init__(self, jobs, scheduler=None):
        import logging
        from distributed import Client, LocalCluster
        logging.getLogger('distributed').setLevel(logging.ERROR)
        self.cluster = None
        self.scheduler = scheduler
        if scheduler:
            try:
                self.client = Client(scheduler, timeout='10s')
            except (OSError, TimeoutError) as err:
                raise EngineLost('scheduler:=%s: no Dask scheduler answers (%s)' % (scheduler, err))
        else:
            self.cluster = LocalCluster(n_workers=jobs, threads_per_worker=1, processes=True,
                                        dashboard_address=None, silence_logs=logging.ERROR)
            self.client = Client(self.cluster)
        self.jobs = jobs

    def describe(self):
        n = len(self.client.scheduler_info().get('workers', {}))
        return 'engine dask, %s, %d worker(s)' % (self.scheduler or 'local cluster', n)

    def submit(self, task, wall_limit):
        key = 'sweep-%s-%s-seed%d-%s' % (task['point'], task['test'], task['seed'], task['hash'][:12])
        return _DaskFuture(self, task, self.client.submit(seed_mod.run_isolated, task, wall_limit, key=key, pure=False))

    def check(self):
        if self.client.status not in ('running', 'connecting'):
            raise EngineLost('the Dask scheduler %s went away (client %s)'
                             % (self.scheduler or 'of the local cluster', self.client.status))

    def close(self, interrupted=False):
        try:
            self.client.close(timeout=10)
        except Exception:   # a scheduler already gone: nothing to close
            pass
        if self.cluster is not None:
            try:
                self.cluster.close(timeout=20)
            except Exception:
                pass


class _DaskFuture(object):
    def __init__(self, engine, task, future):
        self.engine, self.task, self.future = engine, task, future

    def done(self):
        return self.future.done()

    def result(self):
        from distributed.scheduler import KilledWorker
        try:
            return self.future.result()
        except KilledWorker:   # the seed was on more dying workers than allowed-failures: a failed seed
            return seed_mod._failed(self.task, 3, 0.0, 'its Dask workers died (more than '
                                    'distributed.scheduler.allowed-failures times)')
        except concurrent.futures.CancelledError:
            raise EngineLost('the Dask scheduler %s went away: the seed was cancelled'
                             % (self.engine.scheduler or 'of the local cluster'))


def make(settings):
    if settings['engine'] == 'dask':
        return DaskEngine(settings['jobs'], settings['scheduler'])
    return LocalEngine(settings['jobs'])
