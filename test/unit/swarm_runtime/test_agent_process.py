"""layout:=agent (issue 10): one rospy process per agent with the node layout's parameters, node
classes and exit statuses (swarm_runtime.agent_process, launch/agent.launch,
swarm_runtime.programs.run_scenario)."""
import os

import pytest
import yaml

from swarm_runtime import agent_process
from swarm_runtime import launch_args as scenario_args
from swarm_runtime.node_table import NODES
from swarm_runtime.programs import run_scenario

REPO = scenario_args.PACKAGE_DIR
LAUNCH = os.path.join(REPO, 'launch', 'scenario.launch')


def config_nodes():
    with open(os.path.join(REPO, 'config', 'nodes.yaml')) as f:
        return yaml.safe_load(f)


def test_each_agent_runs_the_classes_the_clock_waits_for():
    nodes = config_nodes()
    assert agent_process.agent_node_names(nodes, 'BASE', 'BASE') == nodes['base']
    assert agent_process.agent_node_names(nodes, 'robot7', 'BASE') == nodes['robot']
    assert 'monitor' in nodes['base'] and 'monitor' not in nodes['robot']
    assert set(nodes['base']) | set(nodes['robot']) <= set(NODES)
    with pytest.raises(TypeError, match="^/scenario/nodes: expected lists of node names, got 'bidding'"):
        agent_process.agent_node_names({'robot': 'bidding', 'base': []}, 'robot1', 'BASE')


def test_every_subscriber_of_a_topic_gets_the_largest_queue_asked():
    q = agent_process.QueueSizes()
    assert q.ask('/robot1/states', 20) == 20
    assert q.ask('/robot1/states', 102) == 102
    assert q.ask('/robot1/states', 50) == 102       # a later, smaller request does not shrink it
    assert q.ask('/robot1/odom', None) is None      # rospy's default stays rospy's
    assert q.ask('/robot1/odom', 1) == 1
    assert q.ask('/robot1/odom', None) == 1


def test_the_first_class_to_end_the_process_gives_its_status():
    status = agent_process.ExitStatus()
    assert status.status == 0
    status.shutdown(1, '/BASE/monitor')
    status.shutdown(0, '/BASE/taskfeed')
    assert (status.status, status.by) == (1, '/BASE/monitor')
    assert agent_process.EXIT_BAD_NODE not in (0, 1, 2)   # not a verdict, not a bad parameter


def test_the_agent_shim_is_thin():
    text = open(os.path.join(REPO, 'nodes', 'agent')).read()
    assert 'main_agent()' in text and len(text.splitlines()) <= 6
    assert os.access(os.path.join(REPO, 'nodes', 'agent'), os.X_OK)
    assert 'nodes/agent' in open(os.path.join(REPO, 'CMakeLists.txt')).read()


def test_layout_is_a_checked_argument():
    spec = scenario_args.spec_from_launch(LAUNCH)
    assert spec['layout'].default == 'node'
    values, _ = scenario_args.parse(['layout:=Agent'], spec, REPO)
    assert values['layout'] == 'agent'
    with pytest.raises(scenario_args.ArgError, match='^layout:=process: unknown value; valid: node, agent$'):
        scenario_args.parse(['layout:=process'], spec, REPO)
    assert 'layout' in scenario_args.help_text(spec)


# -- the launch files, read by roslaunch itself (no master)

def launch_config(argv):
    roslaunch_config = pytest.importorskip('roslaunch.config')
    values, given = scenario_args.parse(argv)
    config = roslaunch_config.load_config_default([(LAUNCH, scenario_args.to_argv(values, given))], None,
                                                  assign_machines=False)
    params = {k: p.value for k, p in config.params.items() if k not in ('/rosdistro', '/rosversion')}
    return params, config.nodes


def test_agent_layout_has_the_node_layouts_parameters_key_for_key():
    argv = ['agents:=2', 'mode:=improved', 'channel:=test4']
    node_params, node_nodes = launch_config(argv)
    agent_params, agent_nodes = launch_config(argv + ['layout:=agent'])
    # the layout itself is recorded (/scenario/layout, for the report); every other key is equal
    assert node_params.pop('/scenario/layout') == 'node' and agent_params.pop('/scenario/layout') == 'agent'
    assert agent_params == node_params
    nodes = config_nodes()
    robots = ['robot%d' % i for i in range(1, int(argv[0].split(':=')[1]) + 1)]
    per_node = sorted((n.namespace.strip('/'), n.name) for n in node_nodes)
    assert per_node == sorted([(r, n) for r in robots for n in nodes['robot']]
                              + [('BASE', n) for n in nodes['base']]
                              + [('', n) for n in nodes['global'] + ['clock']])
    per_agent = sorted((n.namespace.strip('/'), n.name, n.type, n.required) for n in agent_nodes)
    assert per_agent == sorted([(a, 'agent', 'agent', True) for a in robots + ['BASE']]
                               + [('', n, n, True) for n in nodes['global'] + ['clock']])
    screen = {n.namespace.strip('/') for n in agent_nodes if n.name == 'agent' and n.output == 'screen'}
    assert screen == {'BASE'}   # BASE's taskfeed and monitor print to the screen in the node layout


# -- run_scenario's exit status (swarm_runtime.programs.run_scenario; no ROS needed)

@pytest.mark.parametrize('first, status, closing', [
    (('BASE/agent-12', 0), 0, 'status 0, MISSION VERIFIED'),
    (('BASE/agent-12', 1), 1, 'status 1, MISSION NOT VERIFIED'),
    (('BASE/agent-12', 2), 2, 'status 2, node /BASE/agent stopped on a bad parameter'),
    (('BASE/agent-12', 3), 3, 'status 3, node /BASE/agent died (exit code 3)'),
    (('robot2/agent-7', 1), 3, 'status 3, node /robot2/agent died (exit code 1)'),
    (('robot2/agent-7', 0), 3, 'status 3, node /robot2/agent died (exit code 0)'),
    (('robot2/agent-7', 2), 2, 'status 2, node /robot2/agent stopped on a bad parameter'),
])
def test_the_monitors_status_reaches_run_scenario_through_bases_process(first, status, closing):
    outcome = run_scenario.Outcome()
    outcome.process_died(*first)
    outcome.process_died('clock-2', 0)
    assert outcome.status() == status
    assert run_scenario.closing_line(outcome, status, '', 'l').startswith('run_scenario: ' + closing)


# -- the agent process's one timer thread fires as rospy's Timer threads would

def rospy_fire_ticks(t0, period, ticks, oneshot=False):
    """Reference: the ticks at which a rospy.Timer(reset=True) created at t0 fires, following
    rospy/timer.py's Rate.sleep line by line (all in integer ns; ticks: /clock times)."""
    last, started, fired = t0, t0, []
    while True:
        due = last + period                       # Rate._remaining: last + sleep_dur - now
        if due <= started:
            at = started                          # sleeping a negative time returns at once
        else:
            later = [t for t in ticks if t >= due]
            if not later:
                return fired
            at = later[0]
        last += period
        if started - last > 2 * period:           # far behind: Rate resets to the sleep's start
            last = started
        fired.append(at)
        started = at
        if oneshot:
            return fired


def queue_fire_ticks(timers, ticks):
    q = agent_process.TimerQueue()
    fired = {i: [] for i in range(len(timers))}
    pending = sorted(((t0, i) for i, (t0, _, _) in enumerate(timers)))
    for tick in ticks:
        while pending and pending[0][0] <= tick:   # created by a callback at the tick before
            t0, i = pending.pop(0)
            q.add(t0, timers[i][1], (lambda i=i: i), oneshot=timers[i][2])
        while True:
            timer = q.next_due(tick)
            if timer is None:
                break
            fired[timer[agent_process.TimerQueue.CALLBACK]()].append(tick)
    return fired


@pytest.mark.parametrize('step', [50000000, 30000000, 70000000])
def test_timer_queue_fires_at_the_ticks_rospy_would(step):
    ms = 1000000
    ticks = [1] + [k * step for k in range(1, 400)]
    timers = [(0, 50 * ms, False), (1, 200 * ms, False), (0, 333 * ms, False), (0, 1000 * ms, False),
              (0, 20 * ms, False), (0, 37 * ms, False), (ticks[7], 500 * ms, True),
              (ticks[30], 2500 * ms, False), (ticks[31], 10 * ms, True)]
    got = queue_fire_ticks(timers, ticks)
    for i, (t0, period, oneshot) in enumerate(timers):
        assert got[i] == rospy_fire_ticks(t0, period, [t for t in ticks if t > t0], oneshot), timers[i]
    assert len(got[0]) > 100 and len(got[6]) == 1


def test_timer_queue_rebases_when_sim_time_moves_back_and_cancels():
    q = agent_process.TimerQueue()
    a = q.add(0, 100, lambda: 'a')
    b = q.add(0, 100, lambda: 'b')
    assert q.next_due(99) is None
    assert [q.next_due(100)[3](), q.next_due(100)[3](), q.next_due(100)] == ['a', 'b', None]
    assert q.next_due(10) is None            # the clock restarted: due again 100 after it
    assert q.next_due(109) is None and q.next_due(110)[3]() == 'a'
    q.cancel(b)
    assert q.next_due(110) is None and q.next_due(1000)[3]() == 'a'
    assert a in q.timers and b not in q.timers
