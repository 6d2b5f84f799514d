"""clock: the scenario's simulated /clock. The only node that sleeps on wall time.

Waits until every node listed in ``/scenario/nodes`` (config/nodes.yaml, for every agent) has
reported ready (``/scenario/ready/<node>``, set by ros_runtime.main once a node has wired its
topics), then publishes /clock in steps of ``~step`` sim seconds, ``~speed / ~step`` ticks per
wall second (swarm_main.world.clock_schedule). After ``~duration`` sim seconds it exits; it is ``required``
in the launch, so the whole scenario ends with it.

Exit status at ``~duration`` (end_status): the verdict decides, as when the monitor ends the run.
0 only if the monitor's verdict MISSION VERIFIED has reached the clock (on
/<base>/mission_status, e.g. during the monitor's linger or with ~exit_on_verdict false), else 1:
a run that reaches its duration unverified has not verified its mission.

This class holds what is not wall time, so the batch runner reuses it: the checked parameters,
the scenario description (published latched at construction) and the progress line. The
wall-time loop (/clock ticks, /scenario/progress) is ros_runtime.run_clock.

Subscribes: /scenario/mission_progress (std_msgs/String, e.g. "12/24 tasks", from the mission
  monitor), shown in the progress line; /<base>/mission_status (std_msgs/String, latched: the
  monitor's verdict line), for end_status
Publishes: /scenario (std_msgs/String, latched: YAML of the run's configuration, for the bag),
  /clock (rosgraph_msgs/Clock), /scenario/progress (std_msgs/String, once per wall s:
  sim time, real-time factor, mission progress); the same line is logged every ~progress_period
Parameters (config/clock.yaml): ~speed (float, 1 = real time), ~step (float, sim s per tick; a
  warning when it is coarser than /globalsync/tick), ~duration (float, sim s, 0 = run until
  shut down), ~wait_for_registered (list of node names that need only be registered),
  ~wait_timeout (wall s), ~progress_period (wall s between logged progress lines, 0 = none);
  /scenario/nodes (dict robot/base/global -> node names)
"""
import yaml
from std_msgs.msg import String

from swarm_runtime.nodeutil import agent_set, scenario_nodes
from swarm_runtime.params import ParamError
from swarm_main.world.clock_schedule import ClockSchedule, coarse_step_warning


def scenario_description(get, robots):
    """The run's configuration as YAML text; analysis/ reads it back from the bag. ``get`` is
    a ``get_param(name, default)``; what a partial test scenario does not set is None or ''."""
    described = {
        'channel': get('/scenario/channel', ''), 'agents': len(robots), 'robots': robots,
        'seed': get('/scenario/seed', 0), 'speed': get('/scenario/speed', get('~speed', 1.0)),
        'step': get('~step', None), 'channel_tick': get('/globalsync/tick', None),
        'mission': get('/scenario/mission', ''),
        'min_dist': get('/globalsync/min_dist', None), 'max_dist': get('/globalsync/max_dist', None),
        'max_bps': get('/globalsync/max_bps', None), 'max_loss': get('/globalsync/max_loss', None),
        'max_queue': get('/globalsync/max_queue', None),
        'base_position': get('/base_position', None),
        'runtime': get('/scenario/runtime', 'live'),
        'bid_period': get('/biddingstate/bid_period', None),
        'auction_period': get('/biddingstate/auction_period', None),
        'overrides': overrides_dict(get('/scenario/overrides', '')),
        # what ran beyond the channel (analysis/report.py's what-ran table)
        'mode': get('/scenario/mode', 'faithful'), 'options': get('/scenario/improved', None),
        'recovery': get('/scenario/recovery', False), 'faults': get('/scenario/faults', ''),
        'codec': get('/globalsync/codec', None), 'auth': get('/globalsync/auth', None),
        'layout': get('/scenario/layout', None), 'time_limit': get('/scenario/time_limit', None),
    }
    # auv_speed:= only when given, so that a run at the config files' speed records what it did
    auv_speed = get('/scenario/auv_speed', None)
    if auv_speed is not None:
        described['auv_speed'] = auv_speed
    return yaml.safe_dump(described, default_flow_style=False)


def overrides_dict(text):
    """The batch runner's set:= overrides as recorded in /scenario/overrides ('KEY=VALUE,...',
    each key as matched) -> {key: value text}; {} for none."""
    if isinstance(text, dict):
        return text
    pairs = (part.partition('=') for part in str(text or '').split(',') if part.strip())
    return {key.strip(): value.strip() for key, _, value in pairs}


def progress_line(now, real_time_factor, mission=''):
    """The progress line: sim time, real-time factor (None: left out), mission progress."""
    line = 'sim %.1f s' % now
    if real_time_factor is not None:
        line += ', real-time factor %.2f' % real_time_factor
    if mission:
        line += ', ' + mission
    return line


def nodes_to_wait_for(nodes, base, robots):
    """Full names of every node of /scenario/nodes for the given agents."""
    return (['/%s/%s' % (r, n) for r in robots for n in nodes['robot']]
            + ['/%s/%s' % (base, n) for n in nodes['base']]
            + ['/' + n for n in nodes['global']])


class Clock(object):
    def __init__(self, ctx):
        self.ctx = ctx
        self.schedule = ClockSchedule(ctx.param('~speed'), ctx.param('~step'))
        self.duration = ctx.param('~duration', low=0.0)
        self.wait_timeout = ctx.param('~wait_timeout', low=0.0)
        self.progress_period = ctx.param('~progress_period', low=0.0)
        self.wait_for_registered = ctx.raw_param('~wait_for_registered')
        if not isinstance(self.wait_for_registered, list):
            raise ParamError('parameter ~wait_for_registered: invalid value %r (expected a list)'
                             % (self.wait_for_registered,))
        base, self.robots, _ = agent_set(ctx)
        self.wait_for = nodes_to_wait_for(scenario_nodes(ctx), base, self.robots)
        warning = coarse_step_warning(self.schedule.sim_step, ctx.raw_param('/globalsync/tick', None))
        if warning:
            ctx.logwarn('clock: %s', warning)
        self.description = scenario_description(ctx.raw_param, self.robots)
        self.mission = ''
        # Latched, so a recorder that starts later still stores it; at sim time 0 in batch.
        ctx.publisher('/scenario', String, queue_size=1, latch=True).publish(String(data=self.description))
        ctx.subscribe('/scenario/mission_progress', String, self.on_mission_progress, required=False)
        self.verdict = ''
        ctx.subscribe('/%s/mission_status' % base, String, self.on_verdict, required=False)

    def on_mission_progress(self, msg):
        self.mission = msg.data

    def on_verdict(self, msg):
        self.verdict = msg.data

    def end_status(self):
        """The exit status of a run that ends at ~duration: 0 if the verdict that reached the
        clock is MISSION VERIFIED, else 1 (module docstring)."""
        return 0 if self.verdict.startswith('MISSION VERIFIED') else 1

    def progress_line(self, now, real_time_factor):
        return progress_line(now, real_time_factor, self.mission)
