"""Ctrl-C and SIGTERM end a run with status 130, its bag closed and named, no traceback and no
verdict: a real signal to a real run, in both runtimes and both live layouts, at start-up and
mid-run. Each run starts in a process group of its own (as a shell's job is); the signal goes
when a line appears on its stdout (read from the pipe: no sleeps), to the group (Ctrl-C) or to
the process alone (SIGTERM, as `timeout` or `kill` send it). The runs go side by side (one
fixture), so the file takes about one live run's wall time; needs the built workspace."""
import os
import re
import signal
import subprocess
import threading
import time

import pytest
import rosbag

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))
FAST_PROGRESS = 'set:=/clock/progress_period=0.2'   # batch: a progress line within a second
LIVE = ['rosrun', 'adaptive_autonomy', 'run_scenario', 'agents:=1', 'duration:=0', 'time_limit:=3000']
BATCH = ['rosrun', 'adaptive_autonomy', 'batch', 'duration:=0', 'time_limit:=3000', FAST_PROGRESS]
# name: (command, the line that triggers the signal, signal, to the group?)
CASES = {
    'live node, Ctrl-C mid-run': (LIVE + ['layout:=node'], 'progress: ', signal.SIGINT, True),
    'live agent, Ctrl-C mid-run': (LIVE + ['layout:=agent'], 'progress: ', signal.SIGINT, True),
    'live node, SIGTERM to run_scenario alone': (LIVE, 'nodes ready', signal.SIGTERM, False),
    'live, Ctrl-C at start-up': (LIVE, 'node output in', signal.SIGINT, True),
    'batch, Ctrl-C mid-run': (BATCH, 'progress: ', signal.SIGINT, True),
    'batch, SIGTERM alone': (BATCH, 'progress: ', signal.SIGTERM, False),
    'experiment (make run), Ctrl-C mid-run': (['scripts/experiment', 'test2', 'OUT', 'duration:=0', FAST_PROGRESS],
                                              'progress: ', signal.SIGINT, True),
}
VERDICT = re.compile(r'MISSION (NOT )?VERIFIED')


def run_and_signal(command, trigger, sig, group, folder):
    """(exit status, output, bag path, whether the signal was sent)."""
    if 'OUT' in command:   # experiment: OUT/run.bag
        bag = os.path.join(folder, 'OUT', 'run.bag')
        command = [os.path.join(folder, 'OUT') if c == 'OUT' else c for c in command]
    else:
        bag = os.path.join(folder, 'run.bag')
        command = command + ['bag:=%s' % bag]
    env = dict(os.environ, RUNTIME='batch', PYTHONUNBUFFERED='1')
    proc = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, cwd=REPO, env=env,
                            start_new_session=True)
    timer = threading.Timer(240, proc.kill)   # a hung run fails the test instead of the suite
    timer.start()
    lines, sent = [], False
    for raw in proc.stdout:
        line = raw.decode('utf-8', 'replace')
        lines.append(line)
        if not sent and trigger in line:
            sent = True
            if group:
                os.killpg(proc.pid, sig)
            else:
                proc.send_signal(sig)
    status = proc.wait()
    timer.cancel()
    return status, ''.join(lines), bag, sent


@pytest.fixture(scope='module')
def results(tmp_path_factory):
    out, threads = {}, []
    for i, (name, case) in enumerate(CASES.items()):
        folder = str(tmp_path_factory.mktemp('run%d' % i))
        thread = threading.Thread(target=lambda n=name, c=case, f=folder: out.__setitem__(n, run_and_signal(*c, f)))
        thread.start()
        threads.append(thread)
    start = time.monotonic()
    for thread in threads:
        thread.join()
    print('test_signals: %d runs in %.0f s wall' % (len(CASES), time.monotonic() - start))
    return out


@pytest.mark.parametrize('name', list(CASES))
def test_a_signal_ends_the_run_with_130_and_a_closed_bag(results, name):
    status, output, bag, sent = results[name]
    assert sent, 'the trigger line never came:\n' + output[-3000:]
    assert status == 130, output[-3000:]
    assert 'Traceback' not in output and 'Fatal Python error' not in output, output[-3000:]
    # no verdict: the mission did not end (the monitor publishes none when stopped from outside)
    assert not VERDICT.search(output), output[-3000:]
    assert 'status 130, interrupted' in output, output[-3000:]
    assert not os.path.exists(bag + '.active')
    if 'start-up' in name and not os.path.exists(bag):
        return   # stopped before the recorder started: nothing saved, and the line says so
    assert bag in output.splitlines()[-1] or 'bag %s' % bag in output, output[-2000:]
    with rosbag.Bag(bag) as b:   # opens without a reindex: closed cleanly
        topics = b.get_type_and_topic_info().topics
        assert '/scenario' in topics and b.get_message_count() > 0
        assert '/BASE/mission_status' not in topics or not any(
            True for _ in b.read_messages(topics=['/BASE/mission_status']))
