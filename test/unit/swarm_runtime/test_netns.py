"""The namespaced swarm's bookkeeping (swarm_runtime.netns): arguments, names, the address plan,
the ip steps, the kill schedule and teardown, with a fake host (no root, no namespaces)."""
import ipaddress
import os
import signal

import pytest
import yaml

from swarm_runtime import netns
from swarm_runtime.programs import netns_swarm
from unit import REPO

ECHO = ['agent_command:=echo {agent}', 'server_command:=echo server']


def opts(tmp_path, *extra):
    return netns.parse(['out:=%s' % (tmp_path / 'out')] + list(extra), package_dir=REPO)


def test_run_scenario_arguments_pass_through_checked(tmp_path):
    o = opts(tmp_path, 'agents:=2', 'channel:=test1', 'recovery:=true', 'seed:=4')
    assert o['agents'] == ['BASE', 'robot1', 'robot2']
    assert o['args'] == ['agents:=2', 'channel:=test1', 'recovery:=true', 'seed:=4']
    assert o['out'] == str(tmp_path / 'out')
    assert o['decider'] == 'BASE' and o['kills'] == {} and o['run'] is None
    assert o['default_commands']


@pytest.mark.parametrize('argv, match', [
    (['codec:=ros'], r'^codec:=ros: the namespaced swarm carries only'),
    (['chanel:=test2'], r'^chanel:=test2: unknown argument \(did you mean channel:=test2\?\)'),
    (['agents:=0'], r'^agents:=0: '),
    (['bag:=x.bag'], r'^bag:=.*one bag per agent'),
    (['kill:=robot9@10'], r'^kill:=robot9@10: expected AGENT@T \(wall s\), AGENT one of BASE, robot1, robot2, robot3$'),
    (['kill:=robot2'], r'^kill:=robot2: expected AGENT@T'),
    (['kill:=robot2@-1'], r'^kill:=robot2@-1: T must be a number >= 0'),
    (['kill:=robot2@nan'], r'^kill:=robot2@nan: T must be a number >= 0'),
    (['run:=256'], r'^run:=256: a whole number 0..255'),
    (['decider:=robot7'], r'^decider:=robot7: one of BASE, robot1, robot2, robot3, server$'),
    (['agent_command:=echo "x'], r'^agent_command:=echo "x: No closing quotation'),
    (['agents:=252'], r'^agents:=252: at most 251 robots and BASE'),
])
def test_bad_arguments_are_one_line(tmp_path, argv, match):
    with pytest.raises(netns.NetnsError, match=match):
        opts(tmp_path, *argv)


def test_out_is_required_and_its_parent_must_exist(tmp_path):
    with pytest.raises(netns.NetnsError, match=r'^out:= is missing'):
        netns.parse([], package_dir=REPO)
    with pytest.raises(netns.NetnsError, match=r'^out:=/nonexistent/x: directory /nonexistent does not exist'):
        netns.parse(['out:=/nonexistent/x'], package_dir=REPO)


def test_kills_accumulate_and_commands_split(tmp_path):
    o = opts(tmp_path, 'kill:=robot2@100,robot1@5.5', 'kill:=robot3@0', 'agent_command:=sh -c "echo {agent}"')
    assert dict(o['kills']) == {'robot2': 100.0, 'robot1': 5.5, 'robot3': 0.0}
    assert o['agent_command'] == ['sh', '-c', 'echo {agent}']
    assert not o['default_commands']


def test_plan_names_and_addresses():
    agents = ['BASE'] + ['robot%d' % i for i in range(1, 252)]
    layout = netns.plan(7, agents)
    assert list(layout)[:3] == ['server', 'BASE', 'robot1']
    assert layout['server']['ns'] == 'aa-7-server' and layout['robot3']['ns'] == 'aa-7-robot3'
    assert layout['server']['addr'] == '10.213.7.1' and layout['BASE']['addr'] == '10.213.7.2'
    assert layout['robot1']['addr'] == '10.213.7.3'
    net = ipaddress.ip_network('10.213.7.0/24')
    addrs = [ipaddress.ip_address(e['addr']) for e in layout.values()]
    assert len(set(addrs)) == len(addrs) and all(a in net and a not in (net.network_address, net.broadcast_address)
                                                 for a in addrs)
    assert all(len(e['peer']) <= 15 for label, e in layout.items() if label != 'server')   # IFNAMSIZ
    with pytest.raises(netns.NetnsError, match='at most 252'):
        netns.plan(7, agents + ['robot252'])


def test_free_run_skips_namespaces_in_use():
    agents = ['BASE', 'robot1']
    assert netns.free_run([], agents) == 1
    assert netns.free_run(['aa-1-server', 'aa-2-robot9', 'other'], agents) == 3
    assert netns.parse_netns_list('aa-1-BASE (id: 3)\naa-1-server\n\n') == ['aa-1-BASE', 'aa-1-server']


def test_build_steps_never_put_a_link_on_the_host():
    layout = netns.plan(3, ['BASE', 'robot1'])
    steps = netns.build_steps(layout)
    made = [ns for ns, _ in steps if ns]
    assert made == ['aa-3-server', 'aa-3-BASE', 'aa-3-robot1']
    for _, argv in steps:
        if argv[:3] == ['ip', 'link', 'add']:   # the only host-level ip form: both ends named into a namespace
            assert argv.count('netns') == 2, argv
        else:
            assert argv[:3] == ['ip', 'netns', 'add'] or argv[1] == '-n', argv
    # every namespace's loopback goes up
    assert sorted(a[2] for _, a in steps if a[3:] == ['link', 'set', 'lo', 'up']) == sorted(made)


def test_expand_fills_placeholders_and_args():
    fields = {'agent': 'robot1', 'addr': '10.0.0.3'}
    assert netns.expand(['run', 'agent:={agent}', '{args}', '@{addr}'], fields, ['a:=1', 'b:=2']) == \
        ['run', 'agent:=robot1', 'a:=1', 'b:=2', '@10.0.0.3']
    with pytest.raises(netns.NetnsError, match=r"command token '\{nope\}': unknown placeholder 'nope'"):
        netns.expand(['{nope}'], fields, [])


def test_commands_carry_each_agents_master_and_address(tmp_path):
    o = opts(tmp_path, 'agents:=1', 'channel:=test1', *ECHO)
    layout = netns.plan(4, o['agents'], o['config']['subnet'])
    cmds = netns.commands(layout, o)
    argv, env = cmds['robot1']
    assert argv == ['ip', 'netns', 'exec', 'aa-4-robot1', 'echo', 'robot1']
    assert env['ROS_MASTER_URI'] == 'http://10.213.4.3:11311' and env['ROS_IP'] == '10.213.4.3'
    assert env['ROS_LOG_DIR'] == os.path.join(o['out'], 'logs', 'robot1') and 'ROS_HOSTNAME' not in env
    assert cmds['server'][0][:4] == ['ip', 'netns', 'exec', 'aa-4-server']


def test_the_default_commands_are_a_master_and_the_vehicle_launch(tmp_path):
    o = opts(tmp_path, 'agents:=1', 'channel:=test1')
    layout = netns.plan(4, o['agents'], o['config']['subnet'])
    argv = netns.commands(layout, o)['robot1'][0][4:]
    assert argv == ['roslaunch', '-p', '11311', 'adaptive_autonomy', 'vehicle.launch', 'agent:=robot1',
                    'server:=10.213.4.1:11611', 'bag:=%s' % os.path.join(o['out'], 'robot1.bag'),
                    'agents:=1', 'channel:=test1']


def test_kill_schedule_fires_each_once_in_time_order():
    s = netns.KillSchedule({'robot2': 100.0, 'robot1': 5.0, 'robot3': 5.0})
    assert s.due(4.9) == []
    assert s.due(5.0) == ['robot1', 'robot3']
    assert s.due(99.0) == []
    assert s.due(1e9) == ['robot2'] and s.due(1e9) == []


class FakeProc(object):
    def __init__(self, pid):
        self.pid = pid
        self.code = None

    def poll(self):
        return self.code

    def wait(self, timeout=None):
        if self.code is None:
            self.code = -signal.SIGTERM
        return self.code


class FakeHost(object):
    """Records ip commands and signals; ``fail_at`` makes the n-th ip command fail."""

    def __init__(self, fail_at=None):
        self.calls, self.signals, self.namespaces = [], [], []
        self.fail_at = fail_at
        self.pids = {}
        self.next_pid = 1000
        self.t = 0.0

    def ip(self, argv):
        self.calls.append(argv)
        if self.fail_at is not None and len(self.calls) == self.fail_at:
            raise netns.NetnsError('%s: RTNETLINK answers: File exists' % ' '.join(argv))
        if argv[1:3] == ['netns', 'add']:
            self.namespaces.append(argv[3])
        elif argv[1:3] == ['netns', 'del']:
            self.namespaces.remove(argv[3])
            self.pids.pop(argv[3], None)
        return ''

    def netns_list(self):
        return list(self.namespaces)

    def netns_pids(self, ns):
        return list(self.pids.get(ns, []))

    def start(self, argv, env, log_path):
        self.next_pid += 1
        self.pids.setdefault(argv[3], []).append(self.next_pid)
        return FakeProc(self.next_pid)

    def signal_group(self, pgid, sig):
        self.signals.append(('group', pgid, sig))

    def signal_pid(self, pid, sig):
        self.signals.append(('pid', pid, sig))
        for pids in self.pids.values():
            if pid in pids:
                pids.remove(pid)

    def monotonic(self):
        return self.t


def test_a_failing_step_tears_down_exactly_what_was_made(tmp_path):
    o = opts(tmp_path, 'agents:=2', *ECHO)
    layout = netns.plan(5, o['agents'])
    steps = netns.build_steps(layout)
    fail_at = [i for i, (_, argv) in enumerate(steps) if argv[:4] == ['ip', 'netns', 'add', 'aa-5-robot1']][0] + 3
    host = FakeHost(fail_at=fail_at)
    swarm = netns.Swarm(5, layout, o, host)
    with pytest.raises(netns.NetnsError, match='File exists'):
        swarm.build()
    assert swarm.created == ['aa-5-server', 'aa-5-BASE', 'aa-5-robot1']
    assert swarm.teardown() == []
    deleted = [a[3] for a in host.calls if a[1:3] == ['netns', 'del']]
    assert deleted == ['aa-5-robot1', 'aa-5-BASE', 'aa-5-server'] and host.namespaces == []


def test_teardown_stops_every_group_and_every_pid_left_in_a_namespace(tmp_path):
    o = opts(tmp_path, 'agents:=2', *ECHO)
    layout = netns.plan(6, o['agents'])
    host = FakeHost()
    swarm = netns.Swarm(6, layout, o, host)
    swarm.build()
    swarm.start()
    host.pids['aa-6-robot2'].append(4242)   # a daemon the command left behind
    swarm.procs['robot1'].code = 1           # exited by itself
    assert swarm.poll() == [('robot1', 1)]
    host.t = 12.5
    swarm.kill('robot2')
    assert swarm.killed['robot2'] == {'at': 12.5, 'pids': sorted([swarm.procs['robot2'].pid, 4242])}
    assert ('pid', 4242, signal.SIGKILL) in host.signals
    assert swarm.teardown(grace=0.1) == []
    terminated = {pgid for kind, pgid, sig in host.signals if kind == 'group' and sig == signal.SIGTERM}
    assert terminated == {swarm.procs[l].pid for l in ('server', 'BASE', 'robot2')}
    assert host.namespaces == [] and swarm.created == []
    rec = swarm.record(0)
    assert rec['exit']['robot1'] == 1 and rec['namespaces']['robot2'] == 'aa-6-robot2'
    assert rec['kill_clock'].startswith('wall')


def test_teardown_reports_what_it_could_not_remove(tmp_path):
    o = opts(tmp_path, 'agents:=1', *ECHO)
    host = FakeHost()
    swarm = netns.Swarm(8, netns.plan(8, o['agents']), o, host)
    swarm.build()
    host.ip = lambda argv: (_ for _ in ()).throw(netns.NetnsError('busy')) if argv[1:3] == ['netns', 'del'] else ''
    assert swarm.teardown(grace=0.1) == ['aa-8-server', 'aa-8-BASE', 'aa-8-robot1']


def test_not_root_is_one_line_and_status_2(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(os, 'geteuid', lambda: 1000)
    assert netns_swarm.main(['out:=%s' % (tmp_path / 'o')] + ECHO) == 2
    assert capsys.readouterr().err == \
        'netns_swarm: needs root: network namespaces and veth pairs (run it as root, or with sudo)\n'
    assert not (tmp_path / 'o').exists()


def test_a_bad_config_value_names_it(tmp_path):
    (tmp_path / 'config').mkdir()
    text = open(os.path.join(REPO, 'config', 'netns.yaml')).read().replace('stop_grace: 5.0', 'stop_grace: -1')
    (tmp_path / 'config' / 'netns.yaml').write_text(text)
    server = open(os.path.join(REPO, 'config', 'channel_server.yaml')).read()
    (tmp_path / 'config' / 'channel_server.yaml').write_text(server)
    with pytest.raises(netns.NetnsError, match=r'^config/netns.yaml: stop_grace -1: expected a number > 0'):
        netns.config(str(tmp_path))


def test_the_server_port_is_the_channel_servers_own(tmp_path):
    with open(os.path.join(REPO, 'config', 'channel_server.yaml')) as f:
        assert netns.config(REPO)['server_port'] == yaml.safe_load(f)['port']
    (tmp_path / 'config').mkdir()
    (tmp_path / 'config' / 'netns.yaml').write_text(open(os.path.join(REPO, 'config', 'netns.yaml')).read())
    (tmp_path / 'config' / 'channel_server.yaml').write_text('port: 0\n')
    with pytest.raises(netns.NetnsError, match=r'^config/channel_server.yaml: port 0: expected a port 1..65535$'):
        netns.config(str(tmp_path))


def test_ctrl_c_while_building_stops_between_steps_and_removes_what_was_made(tmp_path):
    o = opts(tmp_path, 'agents:=2', *ECHO)
    host = FakeHost()
    swarm = netns.Swarm(9, netns.plan(9, o['agents']), o, host)
    with pytest.raises(KeyboardInterrupt):
        swarm.build(stop=lambda: len(host.namespaces) == 2)   # the signal came after BASE's namespace
    assert swarm.created == ['aa-9-server', 'aa-9-BASE']
    assert swarm.teardown(grace=0.1) == [] and host.namespaces == []


def test_help_prints_the_usage(capsys):
    assert netns_swarm.main(['--help']) == 0
    assert capsys.readouterr().out.startswith('netns_swarm: the swarm as one network namespace per agent')


def test_the_default_commands_need_the_vehicle_launch_files(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(os, 'geteuid', lambda: 0)
    monkeypatch.setattr(os.path, 'isfile', lambda path: not path.endswith('vehicle.launch'))
    before = signal.getsignal(signal.SIGINT), signal.getsignal(signal.SIGTERM)
    assert netns_swarm.main(['out:=%s' % (tmp_path / 'o')]) == 2
    assert capsys.readouterr().err == ('netns_swarm: launch/vehicle.launch is not in this package: give '
                                       'agent_command:= and server_command:= (docs/netns.md)\n')
    # main's handlers are undone (to what the test process had: a background job may ignore SIGINT)
    assert (signal.getsignal(signal.SIGINT), signal.getsignal(signal.SIGTERM)) == before


def test_the_server_clock_runs_from_the_line_that_starts_it():
    log = {'text': 'channel_server: listening on 0.0.0.0:11611, channel test1, 4 agents, clock sim at 5.0x\n'}
    clock = netns.ServerClock(lambda: log['text'], 5.0)
    assert clock.sim(10.0) is None
    log['text'] += 'channel_server: 4 of 4 bridges and 4 of 4 clock followers said hello\n'
    assert clock.sim(12.0) == 0.0 and clock.sim(16.0) == pytest.approx(20.0)
    late = netns.ServerClock(lambda: 'channel_server: 3 of 4 bridges and 4 of 4 clock followers said hello; '
                                     'starting without bridge of robot2\n', 2.0)
    assert late.sim(1.0) == 0.0 and late.sim(2.5) == pytest.approx(3.0)
    titled = netns.ServerClock(lambda: '\x1b]2;channel_server.launch\x07channel_server: 4 of 4 bridges and 4 of 4 '
                                       'clock followers said hello\n', 1.0)
    assert titled.sim(3.0) == 0.0
    assert netns.log_reader('/nonexistent/server.log')() == ''
