"""channel_server: the water between vehicles that each run their own ROS master.

usage: channel_server [channel:=test2] [agents:=3] [seed:=0] [faults:=FILE] [auth:=true]
                      [host:=H] [port:=P] [clock:=sim|wall] [speed:=S] [step:=S]
                      [start_timeout:=S] [duration:=S] [codec:=compact]

Receives every frame of the vehicles' modem bridges (swarm_main.nodes.modem_bridge) over UDP,
and ground-truth positions from each vehicle (datagrams of their own kind: physics, not the
modem); applies globalsync's channel (swarm_main.channel.core: config/channel.yaml overlaid by
config/channels/<channel>.yaml, the fault file, the true positions) and sends each surviving
frame to each receiver's bridge at its delivery time (swarm_main.channel.server). Defaults of
the other arguments: config/channel_server.yaml.

Time: with ``clock:=sim`` the server runs sim time in steps of ``step`` at ``speed`` x real time,
starting once every agent's bridge and clock follower said hello (or after ``start_timeout`` wall
s; a follower says hello once its vehicle's nodes are ready), and sends a
clock datagram every tick to every clock follower (swarm_runtime.programs.clock_follower), which
publishes /clock on its vehicle's master. With ``clock:=wall`` its time is wall time (epoch s,
speed 1), as on vehicles whose clocks are synchronised (NTP, GPS at the surface).

With ROS_MASTER_URI set, it publishes /channel/stats (and /channel/modem_stats on the modem
channel) every stats_period sim s, /clock (sim clock) and /channel/server (std_msgs/String,
YAML: frames in and out, drops by cause) on that master, so a recorder there writes channel.bag.

Exit status: 0 at ``duration`` or on Ctrl-C/SIGTERM (130 then); 2 for a bad argument or
parameter (one line naming it), ``codec:=ros`` included.
"""
import os
import select
import signal
import socket
import sys
import time

import yaml

from swarm_main.channel import auth as authmod
from swarm_main.channel.core import ChannelCore, fixed_positions
from swarm_main.channel.server import ServerCore
from swarm_main.world import fault_file
from swarm_main.world.clock_schedule import ClockSchedule
from swarm_runtime.contract import MISSING, NodeContext
from swarm_runtime.launch_args import package_dir
from swarm_runtime.params import ParamError, check
from swarm_runtime.roster import agent_names

ARGS = ('channel', 'agents', 'seed', 'faults', 'auth', 'codec', 'host', 'port', 'clock', 'speed', 'step',
        'start_timeout', 'duration')
CLOCKS = ('sim', 'wall')


def _config(name):
    with open(os.path.join(package_dir(), 'config', name)) as f:
        return yaml.safe_load(f) or {}


class ParamContext(NodeContext):
    """Parameters only: globalsync's names (``~x`` = /globalsync/x), so that the channel core
    reads exactly what globalsync reads."""
    name = 'globalsync'
    namespace = ''

    def __init__(self, params):
        self.params = dict(params)

    def _lookup(self, resolved_name):
        return self.params.get(resolved_name, MISSING)


def parse_args(argv):
    """{name: text} of ``name:=value`` tokens; ParamError naming a bad one."""
    out = {}
    for token in argv:
        name, sep, value = token.partition(':=')
        if not sep or name not in ARGS:
            raise ParamError('argument %r: unknown (valid: %s)' % (token, ', '.join(n + ':=' for n in ARGS)))
        out[name] = value
    return out


def _bool(name, text):
    if text.lower() in ('true', '1', 'yes'):
        return True
    if text.lower() in ('false', '0', 'no'):
        return False
    raise ParamError('argument %s:=%s: invalid value (expected true or false)' % (name, text))


def settings(args):
    """(server settings, ParamContext of the channel, roster, auth) from the arguments over
    config/channel_server.yaml; ParamError naming a bad value."""
    cfg = _config('channel_server.yaml')
    for key in ('host', 'port', 'clock', 'speed', 'step', 'start_timeout', 'duration'):
        if key in args:
            cfg[key] = yaml.safe_load(args[key])
    s = {'host': check('host', cfg.get('host'), kind=str),
         'port': check('port', cfg.get('port'), kind=int, low=0, high=65535),
         'clock': check('clock', cfg.get('clock'), kind=str, choices=CLOCKS),
         'speed': check('speed', cfg.get('speed'), low=0.0, low_open=True),
         'step': check('step', cfg.get('step'), low=0.0, low_open=True),
         'start_timeout': check('start_timeout', cfg.get('start_timeout'), low=0.0),
         'duration': check('duration', cfg.get('duration'), low=0.0)}
    codec = args.get('codec', 'compact')
    if codec != 'compact':
        raise ParamError("argument codec:=%s: invalid value (the modem bridges send compact frames; valid: "
                         "compact)" % codec)
    auth = _bool('auth', args.get('auth', 'true'))
    channel = _config('channel.yaml')
    name = args.get('channel', 'test2')
    path = name if os.sep in name else os.path.join(package_dir(), 'config', 'channels', name + '.yaml')
    if not os.path.exists(path):
        raise ParamError('argument channel:=%s: no channel file %s' % (name, path))
    with open(path) as f:
        channel.update(yaml.safe_load(f) or {})
    params = {'/globalsync/' + k: v for k, v in channel.items()}
    try:
        agents = int(args.get('agents', '3'))
        seed = int(args.get('seed', '0'))
    except ValueError as err:
        raise ParamError('argument agents:= or seed:=: %s' % err)
    params['/globalsync/seed'] = seed
    params['/robot_count'] = check('agents', agents, kind=int, low=1)
    params.update({'/' + k: v for k, v in _config('scenario.yaml').items()})
    params['/scenario/faults'] = os.path.abspath(args['faults']) if args.get('faults') else ''
    ctx = ParamContext(params)
    base, robots = agent_names(ctx.raw_param)
    s['channel'] = name
    return s, ctx, [base] + robots, auth


def build_core(ctx, roster, auth):
    """The ServerCore of a channel parameter context (the same core as globalsync's)."""
    faults = fault_file.from_params(ctx, roster)
    positions = fixed_positions(ctx, roster, roster[0])
    core = ChannelCore.from_params(ctx, roster, roster, positions, faults, 'compact',
                                   auth_overhead=authmod.OVERHEAD if auth else 0)
    return ServerCore(core, roster)


class RosSide(object):
    """/channel/stats, /clock and /channel/server on the server's own master (ROS_MASTER_URI)."""

    def __init__(self, server, period):
        import rospy
        from rosgraph_msgs.msg import Clock
        from std_msgs.msg import String
        from adaptive_autonomy.msg import ChannelStats, ModemStats
        self.rospy, self.Clock, self.String = rospy, Clock, String
        rospy.init_node('channel_server', disable_signals=True)
        self.server, self.period, self.next = server, period, period
        self.stats = rospy.Publisher('/channel/stats', ChannelStats, queue_size=10)
        self.modem = rospy.Publisher('/channel/modem_stats', ModemStats, queue_size=10) if server.core.modem else None
        self.clock = rospy.Publisher('/clock', Clock, queue_size=1)
        self.summary = rospy.Publisher('/channel/server', String, queue_size=1, latch=True)

    def tick(self, now, sim):
        from swarm_main.nodes.globalsync import channel_stats_bytes, modem_stats
        from swarm_runtime.ros_runtime import raw_message
        core = self.server.core
        if sim:
            self.clock.publish(self.Clock(clock=self.rospy.Time.from_sec(now)))
        if now + 1e-9 >= self.next:
            self.next += self.period
            data = channel_stats_bytes(core.channel, core.distance, now, sum(self.server.dropped.values()))
            self.stats.publish(raw_message(data, False))
            if self.modem is not None:
                self.modem.publish(modem_stats(core.channel, core.distance, now))
            self.summary.publish(self.String(data=yaml.safe_dump(self.server.summary(), default_flow_style=True)))


class Loop(object):
    """The server's socket and clock around a ServerCore."""

    def __init__(self, s, server, out=sys.stdout):
        self.s, self.server, self.out = s, server, out
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind((s['host'], s['port']))
        self.address = self.sock.getsockname()
        self.stop = False
        self.ros = None

    def log(self, text):
        self.out.write('channel_server: %s\n' % text)
        self.out.flush()

    def pump(self, now, timeout):
        """Handle every datagram that arrives within ``timeout`` wall s (at sim time ``now``)."""
        deadline = time.monotonic() + max(timeout, 0.0)
        while True:
            left = deadline - time.monotonic()
            ready, _, _ = select.select([self.sock], [], [], max(left, 0.0))
            if not ready:
                return
            try:
                data, addr = self.sock.recvfrom(65535)
            except OSError:
                continue
            self.send(self.server.datagram(data, addr, now))
            if left <= 0:
                return

    def send(self, out):
        for addr, data in out:
            try:
                self.sock.sendto(data, addr)
            except OSError:
                self.server._drop('send_error')

    def wait_for_agents(self):
        """Until every agent's bridge (and, on the sim clock, its clock follower) said hello, or
        start_timeout wall s."""
        roster, sim = self.server.roster, self.s['clock'] == 'sim'

        def missing():
            return ([a for a in roster if a not in self.server.bridges],
                    [a for a in roster if a not in self.server.followers] if sim else [])
        deadline = time.monotonic() + self.s['start_timeout']
        while not self.stop and any(missing()) and time.monotonic() < deadline:
            self.pump(0.0, 0.1)
        bridges, followers = missing()
        line = '%d of %d bridges' % (len(roster) - len(bridges), len(roster))
        if sim:
            line += ' and %d of %d clock followers' % (len(roster) - len(followers), len(roster))
        line += ' said hello'
        if bridges or followers:
            line += '; starting without %s' % ', '.join(
                ['bridge of ' + a for a in bridges] + ['clock of ' + a for a in followers])
        self.log(line)

    def run(self):
        s = self.s
        self.log('listening on %s:%d, channel %s, %d agents, clock %s%s' % (
            self.address[0], self.address[1], s['channel'], len(self.server.roster), s['clock'],
            ' at %.1fx' % s['speed'] if s['clock'] == 'sim' else ''))
        self.wait_for_agents()
        if s['clock'] == 'wall':
            return self._run_wall()
        schedule = ClockSchedule(s['speed'], s['step'])
        wall_start = time.monotonic()
        now = 0.0
        while not self.stop:
            self.pump(now, schedule.next_wall_due(wall_start) - time.monotonic())
            now = schedule.tick()
            self.send(self.server.tick(now))
            if self.ros is not None:
                self.ros.tick(now, True)
            if s['duration'] and now >= s['duration']:
                break
        return now

    def _run_wall(self):
        start = time.time()
        while not self.stop:
            self.pump(time.time(), self.s['step'])
            now = time.time()
            self.send(self.server.tick(now))
            if self.ros is not None:
                self.ros.tick(now, False)
            if self.s['duration'] and now - start >= self.s['duration']:
                break
        return time.time() - start


def main(argv=None):
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv[:1] in (['-h'], ['--help']):
        sys.stdout.write(__doc__)
        return 0
    argv = [a for a in argv if not a.startswith('__')]   # roslaunch adds __name:= and __log:=
    try:
        s, ctx, roster, auth = settings(parse_args(argv))
        server = build_core(ctx, roster, auth)
        stats_period = ctx.param('~stats_period', low=0.0, low_open=True)
    except (ParamError, ValueError, OSError) as err:
        sys.stderr.write('channel_server: %s\n' % err)
        return 2
    try:
        loop = Loop(s, server)
    except OSError as err:
        sys.stderr.write('channel_server: cannot listen on %s:%d: %s\n' % (s['host'], s['port'], err))
        return 2
    interrupted = []

    def on_signal(signum, _frame):
        interrupted.append(signum)
        loop.stop = True
    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)
    if os.environ.get('ROS_MASTER_URI'):
        loop.ros = RosSide(server, stats_period)
    now = loop.run()
    summary = server.summary()
    loop.log('stopped after %.1f s %s; frames in %d, out %d; dropped %s' % (
        now, 'sim' if s['clock'] == 'sim' else 'wall',
        summary['frames_in'], summary['frames_out'], summary['dropped'] or 'none'))
    loop.sock.close()
    return 130 if interrupted else 0
