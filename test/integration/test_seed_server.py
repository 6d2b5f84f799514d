"""The seed server (swarm_runtime.sweep.seed): a seed forked from it gives the metrics.json of a
fresh `python3 -m swarm_runtime.sweep.seed` process, also as the server's second seed; a seed
over its wall limit is killed (no process left) and the same server runs the next one; a
server that dies is started again. Test 1, the small mission. Needs the built workspace."""
import json
import os
import pickle
import subprocess
import sys
import threading

import pytest

from swarm_runtime.sweep import seed, spec

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))
SMALL = """
tests: [test1]
seeds: 0-1
defaults: {mission: config/missions/small.yaml, time_limit: 600}
"""


@pytest.fixture
def tasks(tmp_path):
    path = tmp_path / 'small.yaml'
    path.write_text(SMALL)
    return spec.load(str(path), {'out': str(tmp_path / 'out')}).tasks


def metrics(result):
    m = json.loads(result['files']['metrics.json'])
    m.pop('source')
    return m


def in_thread(fn, *args):
    """fn(*args) in a thread of its own (each thread has its own seed server), its result."""
    out = []
    t = threading.Thread(target=lambda: out.append(fn(*args)))
    t.start()
    t.join()
    return out[0]


def fresh(task, tmp_path):
    path, out = tmp_path / 'task.pickle', tmp_path / 'fresh.pickle'
    path.write_bytes(pickle.dumps(task))
    subprocess.run([sys.executable, '-m', 'swarm_runtime.sweep.seed', str(path), str(out)], check=True,
                   env=dict(os.environ, PYTHONHASHSEED='0'), capture_output=True, timeout=300)
    return pickle.loads(out.read_bytes())


def alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    with open('/proc/%d/stat' % pid) as f:
        return f.read().split(')')[-1].split()[0] != 'Z'


def test_a_served_seed_equals_a_fresh_process_also_as_the_second(tasks, tmp_path):
    def two():
        first = seed.run_isolated(tasks[1], 300)
        second = seed.run_isolated(tasks[1], 300)
        server = seed._local.server
        server.close()          # in its thread: the server dies with the thread that started it
        return first, second, server
    first, second, server = in_thread(two)
    assert server.proc.returncode == 0
    assert first['status'] in (0, 1) and first['files']['metrics.json']
    assert metrics(first) == metrics(second) == metrics(fresh(tasks[1], tmp_path))


def test_a_server_dies_with_the_thread_that_started_it(tasks):
    server = in_thread(lambda: (seed.run_isolated(tasks[0], 300), seed._local.server)[1])
    assert server.proc.wait(timeout=30) == -9


def test_a_seed_over_its_wall_limit_is_killed_and_the_server_runs_the_next(tasks):
    pids = []
    real_run = seed.SeedServer.run

    def run(self, *args):     # note the seed's pid as the server reports it
        line = real_run(self, *args)
        pids.append(self.last_child)
        return line

    def both():
        stopped = seed.run_isolated(tasks[0], 0.3)
        server = seed._local.server
        pids.append(server.last_exit)
        done = seed.run_isolated(tasks[0], 300)
        after = seed._local.server
        after.close()
        return stopped, done, server, after
    seed.SeedServer.run = run
    try:
        stopped, done, server, after = in_thread(both)
    finally:
        seed.SeedServer.run = real_run
    assert stopped['status'] == seed.TIMEOUT_STATUS and stopped['timeout']
    assert 'wall limit of 0 s' in stopped['error']
    assert pids[1] == -9 and not alive(pids[0])      # killed, and reaped
    assert after is server and done['status'] in (0, 1) and done['files']['metrics.json']


def test_a_dead_server_is_started_again(tasks):
    def twice():
        seed.run_isolated(tasks[0], 300)
        first = seed._local.server
        first.kill()
        again = seed.run_isolated(tasks[0], 300)
        second = seed._local.server
        alive = second.alive()
        second.close()
        return first, second, alive, again
    first, second, alive, again = in_thread(twice)
    assert second is not first and alive
    assert again['status'] in (0, 1)
