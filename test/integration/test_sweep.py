"""The sweep command on real engines: the same metrics.json with engine:=local jobs:=1, jobs:=2
and a real Dask cluster (a `dask scheduler` and two `dask worker --nthreads 1` on localhost,
started without PYTHONHASHSEED); a rerun skips what is done; a Dask worker killed with SIGKILL
in the middle of a sweep (with and without its nanny) costs no seed and leaves no partial
folder. Test 1, the small mission, 2-3 seeds. Needs the built workspace."""
import json
import os
import signal
import socket
import subprocess
import sys
import time

import pytest

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))
SWEEP = os.path.join(REPO, 'scripts', 'sweep')
SMALL = """
description: two points of Test 1 on the small mission
tests: [test1]
seeds: 0-1
wall_limit: 300
defaults: {mission: config/missions/small.yaml, time_limit: 600}
points:
  default: {}
  k06: {set: {/*/statemessagemanagement/reward_k: 0.6}}
"""


def env_without_hash_seed():
    return {k: v for k, v in os.environ.items() if k != 'PYTHONHASHSEED'}


def sweep(args, cwd):
    return subprocess.run([sys.executable, SWEEP] + args, cwd=str(cwd), capture_output=True, text=True,
                          env=env_without_hash_seed(), timeout=600)


def free_port():
    with socket.socket() as s:
        s.bind(('127.0.0.1', 0))
        return s.getsockname()[1]


def metrics(out):
    """{relative seed folder: metrics.json without 'source'} of a sweep's OUT."""
    found = {}
    for folder, _dirs, files in os.walk(out):
        if 'metrics.json' in files:
            with open(os.path.join(folder, 'metrics.json')) as f:
                m = json.load(f)
            assert m.pop('source').startswith(folder)
            found[os.path.relpath(folder, out)] = m
    return found


class Cluster(object):
    """A dask scheduler and two single-threaded workers on free localhost ports."""

    def __init__(self, tmp, nanny=True):
        self.port = free_port()
        self.url = 'tcp://127.0.0.1:%d' % self.port
        env = env_without_hash_seed()
        self.procs = [subprocess.Popen(['dask', 'scheduler', '--host', '127.0.0.1', '--port', str(self.port),
                                        '--no-dashboard'], cwd=str(tmp), env=env,
                                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)]
        for _ in range(2):
            self.procs.append(subprocess.Popen(
                ['dask', 'worker', self.url, '--nthreads', '1', '--no-dashboard', '--nanny' if nanny else '--no-nanny'],
                cwd=str(tmp), env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True))
        from distributed import Client
        self.client = Client(self.url, timeout='60s')
        self.client.wait_for_workers(2, timeout=120)

    def worker_pids(self):
        return list(self.client.run(os.getpid).values())

    def stop(self):
        try:
            self.client.close()
        finally:
            for p in reversed(self.procs):
                try:
                    os.killpg(p.pid, signal.SIGKILL)
                except OSError:
                    pass
                p.wait()


def children(pid):
    """Pids whose parent is pid (/proc)."""
    out = []
    for name in os.listdir('/proc'):
        if name.isdigit():
            try:
                with open('/proc/%s/stat' % name) as f:
                    if int(f.read().rsplit(')', 1)[1].split()[1]) == pid:
                        out.append(int(name))
            except (OSError, ValueError, IndexError):
                pass
    return out


@pytest.fixture
def sweep_file(tmp_path):
    path = tmp_path / 'small.yaml'
    path.write_text(SMALL)
    return str(path)


def test_local_and_dask_give_the_same_metrics_and_a_rerun_skips(tmp_path, sweep_file):
    one = sweep([sweep_file, 'out:=%s' % (tmp_path / 'one'), 'jobs:=1', 'points:=k06'], tmp_path)
    assert one.returncode == 0, one.stderr
    two = sweep([sweep_file, 'out:=%s' % (tmp_path / 'two'), 'jobs:=2', 'points:=k06'], tmp_path)
    assert two.returncode == 0, two.stderr
    cluster = Cluster(tmp_path)
    try:
        dask = sweep([sweep_file, 'out:=%s' % (tmp_path / 'dask'), 'engine:=dask', 'scheduler:=' + cluster.url,
                      'points:=k06'], tmp_path)
    finally:
        cluster.stop()
    assert dask.returncode == 0, dask.stderr
    ref = metrics(tmp_path / 'one')
    assert sorted(ref) == ['k06/test1/seed0', 'k06/test1/seed1']
    assert metrics(tmp_path / 'two') == ref
    assert metrics(tmp_path / 'dask') == ref
    assert ref['k06/test1/seed0']['config']['overrides']['/robot1/statemessagemanagement/reward_k'] == '0.6'
    summary = json.loads((tmp_path / 'one' / 'summary.json').read_text())
    assert summary['points']['k06']['test1']['seeds'] == 2
    again = sweep([sweep_file, 'out:=%s' % (tmp_path / 'one'), 'jobs:=2', 'points:=k06'], tmp_path)
    assert again.returncode == 0 and '0 to run, 2 done before' in again.stdout, again.stdout + again.stderr
    seed1 = sweep([sweep_file, 'out:=%s' % (tmp_path / 'one'), 'seeds:=1', 'points:=k06', 'fresh:=true'], tmp_path)
    assert '1 to run, 0 done before' in seed1.stdout and seed1.returncode == 0, seed1.stderr
    assert metrics(tmp_path / 'one') == ref


@pytest.mark.parametrize('nanny', [True, False], ids=['nanny', 'no-nanny'])
def test_a_killed_dask_worker_costs_no_seed(tmp_path, sweep_file, nanny):
    out = tmp_path / 'out'
    cluster = Cluster(tmp_path, nanny=nanny)
    try:
        proc = subprocess.Popen([sys.executable, SWEEP, sweep_file, 'out:=%s' % out, 'engine:=dask', 'points:=default',
                                 'seeds:=0-1', 'scheduler:=' + cluster.url], cwd=str(tmp_path),
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env_without_hash_seed())
        victim, deadline = None, time.monotonic() + 120
        while victim is None and time.monotonic() < deadline and proc.poll() is None:
            busy = [pid for pid in cluster.worker_pids() if children(pid)]   # a seed subprocess runs there
            victim = busy[0] if busy else None
            time.sleep(0.1)   # polling /proc for the seed to start; not a stand-in for synchronisation
        assert victim is not None, 'no worker started a seed'
        os.kill(victim, signal.SIGKILL)
        stdout, stderr = proc.communicate(timeout=300)
    finally:
        cluster.stop()
    assert proc.returncode == 0, stdout + stderr
    folder = out / 'default' / 'test1'
    assert sorted(os.listdir(folder)) == ['seed0', 'seed1', 'seeds.json']
    for s in range(2):
        rec = json.loads((folder / ('seed%d' % s) / 'sweep.json').read_text())
        assert rec['status'] == 0 and (folder / ('seed%d' % s) / 'metrics.json').is_file()
    assert not [d for d in os.listdir(folder) if d.startswith('.')]


def test_ctrl_c_leaves_only_complete_folders(tmp_path, sweep_file):
    out = tmp_path / 'out'
    proc = subprocess.Popen([sys.executable, SWEEP, sweep_file, 'out:=%s' % out, 'jobs:=2'], cwd=str(tmp_path),
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True,
                            env=env_without_hash_seed())
    first, deadline = out / 'default' / 'test1' / 'seed0' / 'sweep.json', time.monotonic() + 200
    while not first.is_file() and time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.1)   # polling for the first folder; not a stand-in for synchronisation
    os.killpg(proc.pid, signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 130 and 'sweep: interrupted' in stderr, stdout + stderr
    for folder, dirs, files in os.walk(out):
        assert not [d for d in dirs if d.startswith('.')]
        if os.path.basename(folder).startswith('seed'):
            assert 'sweep.json' in files and 'metrics.json' in files
    seeds = [d for d in os.listdir(out / 'default' / 'test1') if d.startswith('seed')]
    assert 'seed0' in seeds
    assert not (out / 'summary.md').exists()
