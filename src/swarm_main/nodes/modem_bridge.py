"""modem_bridge: one agent's acoustic modem, when every vehicle runs its own ROS master.

Not started by the thesis's layouts (one master, globalsync relays out/ to in/); a vehicle's
launch starts it (docs/vehicles.md). Encodes every message the agent sends on out/<topic> as an
authenticated compact frame (swarm_main.channel.wire: the bytes ``codec:=compact auth:=true``
charges in globalsync) and hands it to a transport (swarm_main.channel.transport: UDP to the
channel server, or a real modem driver). Every frame the transport delivers is checked (tag,
replay window, roster: swarm_main.channel.auth) and decoded, then published on in/<topic>;
a rejected frame is counted by cause and dropped. A robot's true position (its odom) goes to the
transport as ground truth, for the server's channel model (physics, not the modem).

Subscribes: out/<topic> for each ~topics entry (raw: a message of the wrong type is counted as
  malformed), odom (nav_msgs/Odometry, robots only), /scenario/depleted (std_msgs/String: a robot
  named there is out of energy and sends nothing)
Publishes:  in/<topic> (the ~topics types), ~stats (std_msgs/String, YAML every ~stats_period sim
  s: frames sent and received per topic, drops by cause: malformed, unencodable, too_big (longer
  than the transport's frame size), ttl, queue (modem channel), undecodable, bad_tag,
  unknown_sender, replay, sender_mismatch, and the transport's own drops of datagrams that did
  not parse)
Modem channel (~model modem, ~modem: a channel file such as config/channels/micromodem.yaml):
  the bridge runs the agent's transmitter (swarm_main.channel.modem.Transmitter: one queue,
  priorities and times to live per topic, packing, rate choice, the TDMA slot or ALOHA) and
  hands whole packets to the transport (``send_packet``, the simulated modem); drops ttl and
  queue are its own. Over a real modem's transport (``carries_packets`` false) the modem
  does this itself and the bridge sends frames. The server tells it which packets its modem heard (the rate choice).
Parameters (config/channel.yaml overlaid by config/bridge.yaml): ~model, ~modem, ~topics, ~codec (compact only:
  ros is refused with one line), ~auth (bool), ~keys (key file; empty = derived from ~seed, as
  globalsync does), ~seed (int), ~server (HOST:PORT of the channel server), ~connect_timeout (wall
  s: no answer from the server in that time = one line naming it, status 2), ~tick (sim s
  between handling received frames), ~stats_period (sim s); /agents or /robot_count, agent_name,
  /base_position (BASE's ground truth)
Time: sim time; the vehicle's /clock follows the server's broadcast clock
  (swarm_runtime.programs.clock_follower) or is wall time.
"""
import collections
import functools

import yaml
from nav_msgs.msg import Odometry
from std_msgs.msg import String

from swarm_main.channel import auth as authmod
from swarm_main.channel import modem as modemmod
from swarm_main.channel.core import MODELS
from swarm_main.channel import transport as tp
from swarm_main.channel.codec import Codec, Rejected
from swarm_main.channel.wire import UNDECODABLE, Wire
from swarm_main.nodes.globalsync import PUBLISHER_OF, message_class
from swarm_runtime.convert import point
from swarm_runtime.nodeutil import agent_set, scenario_nodes
from swarm_runtime.params import ParamError


def parse_server(text):
    """'HOST:PORT' -> (host, port); ParamError naming ~server."""
    host, _, port = str(text).rpartition(':')
    try:
        port = int(port)
    except ValueError:
        port = -1
    if not host or not 0 < port < 65536:
        raise ParamError('parameter ~server: invalid value %r (expected HOST:PORT)' % (text,))
    return host, port


class ModemBridge(object):
    def __init__(self, ctx, transport=None):
        """``transport``: a swarm_main.channel.transport.Transport (tests); None = UDP to ~server."""
        self.ctx = ctx
        self.agent = ctx.raw_param('agent_name')
        base, robots, _ = agent_set(ctx)
        self.roster = [base] + robots
        if self.agent not in self.roster:
            raise ParamError('parameter agent_name: %r is not in the roster' % (self.agent,))
        self.index = self.roster.index(self.agent)
        topics = ctx.raw_param('~topics')
        if not isinstance(topics, dict):
            raise ParamError('parameter ~topics: invalid value %r (expected a mapping)' % (topics,))
        self.classes = {}
        for topic, type_name in sorted(topics.items()):
            cls = message_class(type_name)
            if cls is None:
                raise ParamError("parameter ~topics: unknown message type %r for %s" % (type_name, topic))
            self.classes[topic] = cls
        codec = ctx.param('~codec', kind=str)
        if codec != 'compact':
            raise ParamError("parameter ~codec: invalid value %r (the modem bridge sends compact frames; "
                             "valid: compact)" % (codec,))
        use_auth = ctx.param('~auth', kind=bool)
        key_file = ctx.param('~keys', kind=str)
        seed = ctx.param('~seed', kind=int)
        keys = None
        if use_auth:
            try:
                keys = authmod.load_keys(key_file, self.roster) if key_file else authmod.derive_keys(seed, self.roster)
            except (OSError, ValueError) as err:
                raise ParamError('parameter ~keys: %s' % err)
        self.wire = Wire(self.roster, self.classes, 'compact', use_auth, keys)
        self.codec = Codec(self.roster)
        self.tx = None   # the modem's transmitter, on the modem channel
        modem_cfg = None
        if ctx.param('~model', kind=str, choices=MODELS) == 'modem':
            modem_cfg = modemmod.ModemConfig(ctx.raw_param('~modem'), self.roster, seed)
        self.packets = 0
        self.heard = collections.deque()   # (agent index, end, distance) from the transport's thread
        server = parse_server(ctx.param('~server', kind=str))
        timeout = ctx.param('~connect_timeout', low=0.0, low_open=True)
        tick = ctx.param('~tick', low=0.0, low_open=True)
        stats_period = ctx.param('~stats_period', low=0.0, low_open=True)
        self.base_position = tuple(float(v) for v in ctx.raw_param('/base_position')) if self.agent == base else None
        self.sent = dict.fromkeys(self.classes, 0)
        self.received = dict.fromkeys(self.classes, 0)
        self.dropped = {}
        self.inbox = collections.deque()   # frames from the transport's thread, handled in on_tick
        self.depleted = False
        if transport is None:
            try:
                transport = tp.UdpTransport(server[0], server[1], self.index).connect(timeout)
            except (tp.TransportError, OSError) as err:
                raise ParamError('parameter ~server: %s' % err)
        self.transport = transport
        if modem_cfg is not None and transport.carries_packets:
            c = modem_cfg
            self.tx = modemmod.Transmitter(self.agent, c.policies, c.table, c.rate, c.mac, c.queue,
                                           authmod.OVERHEAD if use_auth else 0)   # authentication per packet
        transport.set_receiver(self.inbox.append)
        transport.set_heard_receiver(lambda i, t, d: self.heard.append((i, t, d)))
        ctx.on_shutdown(transport.close)
        self.pubs = {t: ctx.publisher('in/%s' % t, cls, queue_size=100) for t, cls in self.classes.items()}
        self.stats_pub = ctx.publisher('~stats', String, queue_size=1, latch=True)
        nodes = scenario_nodes(ctx)
        kind = nodes['base'] if self.agent == base else nodes['robot']
        for t, cls in self.classes.items():
            ctx.subscribe_raw('out/%s' % t, cls, functools.partial(self.on_out, t), queue_size=100,
                              required=PUBLISHER_OF.get(t) in kind)
        if self.agent != base:
            ctx.subscribe('odom', Odometry, self.on_odom, queue_size=1, required=False)
        ctx.subscribe('/scenario/depleted', String, self.on_depleted, queue_size=1, required=False)
        ctx.timer(tick, self.on_tick)
        ctx.timer(stats_period, self.on_stats)
        ctx.loginfo('%s: modem bridge of %s (roster index %d), auth %s, server %s:%d', ctx.full_name, self.agent,
                    self.index, 'on' if use_auth else 'off', server[0], server[1])

    def _drop(self, cause):
        self.dropped[cause] = self.dropped.get(cause, 0) + 1

    def on_depleted(self, msg):
        self.depleted = self.agent in msg.data.split(',')

    def on_odom(self, msg):
        self.transport.send_ground_truth(point(msg.pose.pose.position))

    def on_out(self, topic, msg, nbytes, _data):
        if self.depleted:
            return
        if msg is None:
            self._drop('malformed')
            self.ctx.logwarn_throttle(5.0, '%s: dropped malformed message on out/%s (%s)'
                                      % (self.ctx.full_name, topic, nbytes))
            return
        try:
            frame, _ = self.wire.send(topic, msg, self.agent, nbytes)
        except Rejected as err:
            self._drop('unencodable')
            self.ctx.logwarn_throttle(5.0, '%s: dropped unencodable message on out/%s (%s)'
                                      % (self.ctx.full_name, topic, err))
            return
        size = self.transport.frame_size
        if size is not None and len(frame) > size:
            self._drop('too_big')
            return
        self.sent[topic] += 1
        # a relayed state goes after the agent's own in a modem's queue (globalsync's rule)
        relayed = topic == 'state' and msg.id != self.agent
        if self.tx is None:
            self.transport.send(frame, relayed=relayed)
            return
        now = self.ctx.now()
        self.play(now, strict=True)   # a packet starting now waits for the tick: it may take this frame
        _, dropped = self.tx.offer(topic, frame, len(frame), now, key='state_relayed' if relayed else topic)
        for _ in dropped:
            self._drop('queue')

    def play(self, now, strict=False):
        """The modem's transmitter up to ``now`` (packet starts before ``now`` if ``strict``):
        records past their time to live are dropped (ttl), each packet goes to the transport at
        its start time (modem.ModemChannel's order for one agent)."""
        while self.heard:
            i, t, d = self.heard.popleft()
            if 0 <= i < len(self.roster):
                self.tx.heard[self.roster[i]] = (t, d)
        tx = self.tx
        while True:
            t = tx.next_start()
            if t is None or (t >= now if strict else t > now):
                return
            for _ in tx.expire(t):
                self._drop('ttl')
            if not tx.queue:
                continue
            packet = tx.build(t)
            if packet is not None:
                self.packets += 1
                self.transport.send_packet(t, packet.rate.number, [(r.sent, r.payload) for r in packet.records])

    def receive(self, frame, now):
        """The message of one delivered frame, published on in/<topic>; a rejection counted."""
        try:
            topic, _ = self.codec.parse_header(frame[0]) if frame else (None, None)
        except Rejected:
            topic = None
        if topic not in self.classes:
            self._drop(UNDECODABLE)
            return None
        try:
            msg = self.wire.receive(self.agent, topic, frame, now)
        except Rejected as err:
            self._drop(err.reason)
            return None
        self.received[topic] += 1
        self.pubs[topic].publish(msg)
        return msg

    def on_tick(self, now):
        if self.tx is not None:
            self.play(now)
        while self.inbox:
            self.receive(self.inbox.popleft(), now)

    def summary(self):
        return {'agent': self.agent, 'sent': dict(self.sent), 'received': dict(self.received), 'packets': self.packets,
                'dropped': dict(self.dropped), 'transport_dropped': dict(self.transport.dropped)}

    def on_stats(self, _now):
        if self.base_position is not None:
            self.transport.send_ground_truth(self.base_position)
        self.stats_pub.publish(String(data=yaml.safe_dump(self.summary(), default_flow_style=True)))

    def diagnostics(self, _now):
        """For swarm_runtime.diagnostics: frames dropped by cause, frames sent and received."""
        drops = dict(self.dropped)
        drops.update(('transport ' + k, v) for k, v in self.transport.dropped.items())
        return {'drops': drops, 'values': {'frames sent': sum(self.sent.values()),
                                           'frames received': sum(self.received.values())}}
