"""Bad scenario arguments stop run_scenario (and `make run`'s path) before any master or
node starts: exit status 2, exactly one line on stderr naming the argument as typed, nothing on
stdout (the first thing a started run prints is its master URI), back in well under 5 s wall.
`--help` lists the arguments and starts nothing. One test per kind of bad argument."""
import os
import subprocess
import time

import pytest

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))
RUNNER = os.path.join(REPO, 'scripts', 'run_scenario')
EXPERIMENT = os.path.join(REPO, 'scripts', 'experiment')


def run(cmd, cwd):
    start = time.monotonic()
    proc = subprocess.run(cmd, cwd=str(cwd), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                          universal_newlines=True, timeout=60)
    return proc, time.monotonic() - start


def assert_refused(proc, wall, typed, *expected):
    assert proc.returncode == 2, (proc.stdout[-2000:], proc.stderr[-2000:])
    lines = proc.stderr.splitlines()
    assert len(lines) == 1, proc.stderr
    assert typed in lines[0], lines[0]
    for text in expected:
        assert text in lines[0], lines[0]
    assert 'ROS_MASTER_URI' not in proc.stdout + proc.stderr   # no master was started
    assert wall < 5.0, wall


@pytest.mark.parametrize('token, expected', [
    # unknown name, with the close one
    ('chanel:=test2', ['unknown argument', 'did you mean channel:=test2?']),
    # wrong type
    ('agents:=three', ['not a whole number', 'valid: a whole number >= 1']),
    # out of range
    ('agents:=0', ['out of range', 'valid: a whole number >= 1']),
    ('agents:=-1', ['out of range', 'valid: a whole number >= 1']),
    ('speed:=0', ['out of range', 'valid: a number > 0']),
    ('step:=0', ['out of range', 'valid: a number > 0']),
    # an unknown channel name
    ('channel:=test9', ['valid: test1, test2, test3, test4, micromodem, or the path of a channel yaml']),
    # a replaced argument
    ('tick_hz:=20', ['replaced by step:=']),
    # not name:=value
    ('agents=3', ['write agents:=3']),
])
def test_bad_argument_refused_at_once(tmp_path, token, expected):
    proc, wall = run([RUNNER, 'agents:=1', token], tmp_path)
    assert_refused(proc, wall, token, 'run_scenario: ', *expected)


def test_missing_mission_file_refused_at_once(tmp_path):
    token = 'mission:=%s' % (tmp_path / 'nope.yaml')
    proc, wall = run([RUNNER, token], tmp_path)
    assert_refused(proc, wall, token, 'file not found', 'mission yaml')


def test_relative_mission_path_is_checked_from_the_current_directory(tmp_path):
    proc, wall = run([RUNNER, 'mission:=missions/nope.yaml'], tmp_path)
    assert_refused(proc, wall, 'mission:=missions/nope.yaml', 'file not found')


def test_missing_channel_file_refused_at_once(tmp_path):
    token = 'channel:=%s' % (tmp_path / 'nope.yaml')
    proc, wall = run([RUNNER, token], tmp_path)
    assert_refused(proc, wall, token, 'file does not exist', 'test1')


def test_bag_in_a_missing_directory_refused_at_once(tmp_path):
    token = 'bag:=%s' % (tmp_path / 'no' / 'run.bag')
    proc, wall = run([RUNNER, token], tmp_path)
    assert_refused(proc, wall, token, 'does not exist')


@pytest.mark.parametrize('flag', ['--help', '-h'])
def test_help_lists_arguments_and_starts_nothing(tmp_path, flag):
    import xml.etree.ElementTree as ElementTree
    proc, wall = run([RUNNER, flag, 'agents:=3'], tmp_path)
    assert proc.returncode == 0 and proc.stderr == ''
    assert wall < 5.0
    assert 'ROS_MASTER_URI' not in proc.stdout
    root = ElementTree.parse(os.path.join(REPO, 'launch', 'scenario.launch')).getroot()
    documented = [el for el in root.findall('arg') if el.get('doc')]
    assert len(documented) >= 9
    for el in documented:   # every documented launch arg with its default and its meaning
        assert '  %s ' % el.get('name') in proc.stdout
        assert el.get('doc') in proc.stdout
    assert '(default 0.05)' in proc.stdout and 'Exit status' in proc.stdout


def test_experiment_refuses_unknown_test_without_running_or_analysing(tmp_path):
    out = tmp_path / 'out'
    proc, wall = run([EXPERIMENT, 'test9', str(out), 'agents:=3'], tmp_path)
    assert_refused(proc, wall, 'channel:=test9', 'experiment: ', 'valid: test1')
    assert not out.exists()   # no run.log, no bag, no report


def test_make_run_refuses_unknown_test(tmp_path):
    out = tmp_path / 'out'
    proc, wall = run(['make', '-s', '-C', REPO, 'run', 'TEST=test9', 'OUT=%s' % out], tmp_path)
    assert proc.returncode == 2, proc.stderr
    lines = [l for l in proc.stderr.splitlines() if not l.startswith('make: Entering')
             and not l.startswith('make: Leaving')]
    assert len(lines) == 1 and 'TEST=test9' in lines[0] and 'valid: test1' in lines[0], proc.stderr
    assert 'experiment:' not in proc.stdout + proc.stderr   # stopped before setup and the run
    assert not out.exists()
    assert wall < 5.0


def test_make_run_refuses_bad_agents(tmp_path):
    proc, wall = run(['make', '-s', '-C', REPO, 'run', 'AGENTS=three'], tmp_path)
    assert proc.returncode == 2
    assert 'AGENTS=three: not a whole number' in proc.stderr
    assert wall < 5.0


@pytest.mark.parametrize('var, expected', [
    ('FAULTS=no/such/faults.yaml', 'FAULTS=no/such/faults.yaml: file not found'),
    ('RECOVERY=yes', 'RECOVERY=yes: unknown value; valid: true, false'),
])
def test_make_run_refuses_a_bad_fault_variable_before_setup(tmp_path, var, expected):
    proc, wall = run(['make', '-s', '-C', REPO, 'run', var, 'OUT=%s' % (tmp_path / 'out')], tmp_path)
    assert proc.returncode == 2, proc.stderr
    assert expected in proc.stderr and 'experiment:' not in proc.stdout + proc.stderr
    assert wall < 5.0


@pytest.mark.parametrize('program', ['run_scenario', 'experiment', 'sweep',
                                     'record_when_ready', 'replay_play'])
def test_every_program_is_a_shim_with_help(program):
    """scripts/<name> is at most 10 lines over swarm_runtime.programs.<name>, whose main(argv)
    returns the status; --help prints the usage and exits 0, starting nothing."""
    import importlib
    path = os.path.join(REPO, 'scripts', program)
    with open(path) as f:
        text = f.read()
    assert len(text.splitlines()) <= 10 and 'swarm_runtime.programs.%s import main' % program in text
    proc, wall = run([path, '--help'], REPO)
    assert proc.returncode == 0 and proc.stdout.strip() and proc.stderr == '', proc.stderr
    assert 'usage' in proc.stdout.lower() and 'ROS_MASTER_URI' not in proc.stdout
    module = importlib.import_module('swarm_runtime.programs.%s' % program)
    assert callable(module.main)


# -- the console filter of run_scenario, fed lines as the nodes write them (no ROS needed)

def load_runner():
    from swarm_runtime.programs import run_scenario
    return run_scenario


def console_with(module, outcome):
    import io
    console = module.Console(io.StringIO(), outcome, screen=False)
    console.term_out, console.term_err = io.StringIO(), io.StringIO()
    return console


def feed(console, out=(), err=()):
    for line in out:
        console.on_stdout(line)
    for line in err:
        console.on_stderr(line)
    return console.term_out.getvalue().splitlines(), console.term_err.getvalue().splitlines()


def test_console_shows_progress_and_verdict_and_hides_the_rest():
    module = load_runner()
    outcome = module.Outcome()
    console = console_with(module, outcome)
    shown, errors = feed(console, out=[
        '[INFO] [1797139504.1, 0.000000]: monitor: MISSION NOT VERIFIED: 0 of 4 tasks after 0.0 s',
        '[INFO] [1797139504.2, 0.000000]: clock: 45 nodes ready after 5.4 s wall; running at 5.0x',
        '[INFO] [1797139505.0, 12.0]: monitor: sim 12.0 s: task 3 completed by robot1 reached BASE (1/4)',
        '[INFO] [1797139506.0, 50.3]: progress: sim 50.3 s, real-time factor 5.00, 2/4 tasks done at BASE',
        '\x1b[1mprocess[clock-2]: started with pid [1]\x1b[0m',
    ], err=[
        '\x1b[33m[ WARN] [1797139504.581017735]: /use_sim_time set to true and no clock published.\x1b[0m',
        '[WARN] [1.0, 2.0]: /robot1/auction: dropped bad message (bad id); 1 dropped so far',
        '[WARN] [1.0, 2.0]: /robot1/trust: parameter ~rate is not read by this node (misspelt or left over?)',
    ])
    # A verdict before sim time started (a start-up failure) is not shown; per-task lines and
    # roslaunch's chatter stay in the log.
    assert shown == ['clock: 45 nodes ready after 5.4 s wall; running at 5.0x',
                     'progress: sim 50.3 s, real-time factor 5.00, 2/4 tasks done at BASE']
    assert errors == ['/robot1/trust: parameter ~rate is not read by this node (misspelt or left over?)']
    shown, _ = feed(console, out=[
        '[INFO] [1797139507.0, 59.7]: monitor: MISSION VERIFIED: 4 tasks, mission time 59.5 s',
        '[INFO] [1797139508.0, 62.0]: progress: sim 62.0 s, real-time factor 5.00, 4/4 tasks done at BASE',
    ])
    assert shown[-1] == 'monitor: MISSION VERIFIED: 4 tasks, mission time 59.5 s'   # no progress after it
    outcome.process_died('BASE/monitor-45', 0)   # the monitor exits after its verdict
    shown, errors = feed(console, err=['[ERROR] [1.0, 2.0]: /robot1/auction: lost connection during shutdown',
            'Traceback (most recent call last):', '  File "x", line 1', 'KeyboardInterrupt'])
    assert shown[-1] == 'monitor: MISSION VERIFIED: 4 tasks, mission time 59.5 s'   # no progress after it
    # the teardown after a normal end is not shown: only the warning from before it
    assert errors == ['/robot1/trust: parameter ~rate is not read by this node (misspelt or left over?)']
    assert outcome.status() == 0


def test_console_shows_a_start_up_error_once_and_a_crash_as_its_exception():
    module = load_runner()
    outcome = module.Outcome()
    console = console_with(module, outcome)
    outcome.process_died('globalsync-3', 2)
    _, errors = feed(console, err=[
        '[FATAL] [1797139784.481368, 0.000000]: /globalsync: parameter ~max_bps: invalid value -5',
        '/globalsync: parameter ~max_bps: invalid value -5',
        "INFO: cannot create a symlink to latest log directory: [Errno 17] File exists",
        'Traceback (most recent call last):', '  File "/x/nodes/trust", line 3, in <module>',
        '    main()', 'ZeroDivisionError: division by zero'])
    assert errors == ['/globalsync: parameter ~max_bps: invalid value -5', 'ZeroDivisionError: division by zero']
    assert outcome.status() == 2
    # What the other nodes print while roslaunch stops them stays in the log.
    outcome.end_time -= 2.0
    _, errors = feed(console, err=['rospy.exceptions.ROSInitException: init_node interrupted',
                                   '/globalsync: late line of the node that died'])
    outcome.end_time += 2.0   # nodes being stopped: not news even right after the death
    _, errors = feed(console, err=['KeyboardInterrupt', 'rospy.exceptions.ROSInitException: init_node interrupted '
                                   'before it could complete'])
    assert errors[-2:] == ['ZeroDivisionError: division by zero', '/globalsync: late line of the node that died']
    assert errors[-2:] == ['ZeroDivisionError: division by zero', '/globalsync: late line of the node that died']


@pytest.mark.parametrize('first, status, closing', [
    (('BASE/monitor-45', 0), 0, 'status 0, MISSION VERIFIED'),
    (('BASE/monitor-45', 1), 1, 'status 1, MISSION NOT VERIFIED'),
    (('clock-2', 0), 0, 'status 0, the clock reached duration, MISSION VERIFIED'),
    (('clock-2', 1), 1, 'status 1, the clock reached duration, MISSION NOT VERIFIED'),
    (('clock-2', 3), 3, 'status 3, node /clock died (exit code 3)'),
    (('globalsync-3', 2), 2, 'status 2, node /globalsync stopped on a bad parameter or mission file'),
    (('robot1/trust-9', -9), 3, 'status 3, node /robot1/trust died (killed by signal 9)'),
    (('robot1/trust-9', 0), 3, 'status 3, node /robot1/trust died (exit code 0)'),
    (('BASE/monitor-45', 3), 3, 'status 3, node /BASE/monitor died (exit code 3)'),
])
def test_status_and_closing_line(tmp_path, first, status, closing):
    module = load_runner()
    outcome = module.Outcome()
    outcome.process_died(*first)
    outcome.process_died('clock-2', 0)   # only the first death counts
    assert outcome.status() == status
    line = module.closing_line(outcome, status, '', '/log/console.log')
    assert line.startswith('run_scenario: ' + closing), line
    assert line.endswith('; nothing saved: no bag:= given; log /log/console.log')
    bag = tmp_path / 'run.bag'
    bag.write_bytes(b'x' * 2000)
    assert 'bag %s (0.0 MB)' % bag in module.closing_line(outcome, status, str(bag), 'l')


def test_interrupted_run_has_status_130():
    module = load_runner()
    outcome = module.Outcome()
    outcome.interrupted = True
    assert outcome.status() == 130


def test_a_signal_before_the_verdict_is_130_and_after_it_keeps_the_verdict():
    module = load_runner()
    early = module.Outcome()
    early.interrupt()                          # roslaunch then stops the nodes: their deaths do not count
    early.process_died('BASE/monitor-47', 0)
    assert early.status() == 130 and early.first is None
    late = module.Outcome()
    late.process_died('BASE/monitor-47', 0)    # MISSION VERIFIED ended the run first
    late.interrupt()
    assert late.status() == 0


def test_a_launch_that_ends_without_any_node_ending_it_is_not_verified():
    assert load_runner().Outcome().status() == 1


def test_a_bad_fault_entry_is_one_line_before_anything_starts(tmp_path):
    bad = tmp_path / 'faults.yaml'
    bad.write_text('faults:\n  - {lose: robot9, at: 100}\n')
    token = 'faults:=%s' % bad
    proc, wall = run([RUNNER, token], tmp_path)
    assert_refused(proc, wall, token, "unknown robot 'robot9'")
