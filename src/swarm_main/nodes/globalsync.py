"""globalsync (thesis 7.1, B.1.2): the acoustic channel between agents.

Relays every agent's out/<topic> to every other agent's in/<topic> through the FIFO link model
of swarm_main.channel.model: bit rate and loss fall with the distance between the two agents.

Subscribes: /<agent>/out/<topic> for each agent and each ~topics entry (raw: a message of the
  wrong type or that does not deserialise is dropped and counted), /<robot>/odom
Publishes:  /<agent>/in/<topic>, /channel/stats (adaptive_autonomy/ChannelStats),
  /channel/modem_stats (adaptive_autonomy/ModemStats, only with ~model modem)
Parameters (config/channel.yaml, overlaid by config/channels/<test>.yaml):
  /agents or /robot_count: the agents (swarm_runtime.roster)
  ~topics (dict topic -> message type), ~min_dist, ~max_dist, ~max_bps (float or inf),
  ~max_loss (0..1), ~seed (int), ~max_queue (messages waiting per link, 0 = unbounded),
  ~queue_discipline (drop_newest | drop_oldest | per_topic: what a full queue does),
  ~fifo_links (bool, false = the thesis's channel: each link's arrivals kept in send order;
  model linear only),
  ~model (linear: the thesis's channel above | modem: swarm_main.channel.modem, a field modem's
  rates, TDMA or ALOHA, collisions and half duplex, set by ~modem (mapping, docs/modem.md); needs
  codec compact), ~fixed_positions (dict agent -> [x, y, z] for agents without odometry), /base_position
  ([x, y, z], unless BASE is in ~fixed_positions), ~tick (float, sim s between channel
  updates), ~stats_period (float, sim s), ~stats_all_links_up_to (int, agents: with more, a
  large swarm, /channel/stats comes every stats_period * agents / this sim s and carries only
  the link/topic entries whose counters changed since the previous message; the counters stay
  cumulative, so the last entry per link/topic in a bag is still its total), ~fault_repeat (float, sim s),
  /scenario/faults (path of a fault file, swarm_main.world.faults; empty or unset = none)
Faults: a lost robot's links and blacked-out links carry nothing and a fault's extra loss drops
  messages, all counted as dropped_fault; each start and end of a fault is published on
  /scenario/faults (adaptive_autonomy/FaultEvent, latched), and every ~fault_repeat sim s all
  that happened so far again, so that a recorder that started late still has them.
Energy model: a robot named on /scenario/depleted (std_msgs/String, comma-separated, from the
  vehicle simulator) has run out of energy; nothing it sends afterwards is offered to the channel.
Wire format (swarm_main.channel.wire): ~codec (ros | compact | ltcodecs: WHOI's field codecs,
  config/codecs/ltcodecs.yaml, installed by scripts/setup.sh), ~auth (bool), ~keys (key file
  path; empty = keys derived from ~seed and written to keys.yaml next to ~output, the bag),
  ~origin_auth (bool, needs codec compact and auth: every record carries its originator's
  Ed25519 signature, swarm_main.channel.origin; bad ones dropped as bad_origin), ~freshness
  (sim s, 0 = off, needs auth: frames carry a time field, older ones dropped as stale, replays by
  a time-bounded set); their drops and signature counts go to /channel/wire (std_msgs/String,
  YAML, latched; only when one of them is on).
  (Receiver authority, the bound of a selfish claim, is the authority node's ~authority.)
  With codec ros and auth false nothing changes; otherwise the channel charges the frame's bytes and each receiver decodes and
  checks it on arrival, rejections counted by cause (bad_tag, unknown_sender, replay,
  sender_mismatch, undecodable). Intruder and selfish-agent fault kinds (swarm_main.world.adversary)
  are played here; their counts go to /channel/adversary (std_msgs/String, YAML, latched).
  Receiver-side bounds (task_allocation.bounds, off by default): ~trust_cap (0 = off, else the largest
  share of a received TrustTable one agent may get), ~bid_cap (bool: a received bid is cut to
  what the receiver can recompute), ~bid_cap_speed (m/s); their counts go to /channel/adversary.
  The bounds know the task tree, a layer above this one: the node table hands their class in
  (``receiver_bounds``), so globalsync built without it refuses the options with one line.
"""
import functools
import importlib
import operator
import os
import struct

import yaml
from nav_msgs.msg import Odometry
from std_msgs.msg import String

from adaptive_autonomy.msg import ChannelStats, FaultEvent, ModemLinkStats, ModemStats
from swarm_main.world import adversary as adv
from swarm_main.channel import auth as authmod
from swarm_main.channel import origin as originmod
from swarm_main.world import fault_file
from swarm_main.channel.core import ChannelCore, fixed_positions
from swarm_main.channel import modem as modemmod
from swarm_runtime.convert import point, stamp
from swarm_runtime.rosbytes import string
from swarm_runtime.nodeutil import agent_set, scenario_nodes
from swarm_runtime.params import ParamError
from swarm_main.channel.codec import Rejected
from swarm_main.channel.wire import CODECS, Wire

# The node that publishes out/<topic> in each agent: the channel waits at start-up for the
# subscriptions whose publisher the scenario runs. The node table's ``publishes`` (a layer
# above: swarm_runtime.node_table.publisher_of(), which test_node_table checks this against).
PUBLISHER_OF = {'state': 'statemessagemanagement', 'statestamp': 'statemessagemanagement',
                'TrustTable': 'trusttimespagerank', 'bid': 'auction', 'taskstatus': 'authority',
                'task': 'taskfeed', 'consensus': 'cbba'}
WIRE_CAUSES = ('bad_origin', 'stale', 'replay')   # on /channel/wire (LinkStats keeps its thesis-era fields)


def message_class(type_name):
    """'package/Type' -> the genpy message class, or None."""
    try:
        package, name = type_name.split('/')
        return getattr(importlib.import_module(package + '.msg'), name)
    except (ValueError, AttributeError, ImportError):
        return None


# adaptive_autonomy/ChannelStats as genpy serialises it, written directly: once a second it
# carries every (link, topic) entry, and building LinkStats objects to serialise them cost a
# twentieth of a 3-AUV run.
_STAMP_COUNT = struct.Struct('<3I')
_LINK_NUMBERS = struct.Struct('<15QI4f')
_UINT64 = struct.Struct('<Q')


_LINK_NAMES = {}   # (src, dst, topic) -> its three strings as a LinkStats entry starts
_KEY = operator.itemgetter(0)


def _link_names(key):
    out = _LINK_NAMES.get(key)
    if out is None:
        out = _LINK_NAMES[key] = b''.join(string(k) for k in key)
    return out


def channel_stats_bytes(channel, distance, now, malformed, stats_sent=None):
    """The serialised ChannelStats message of ``channel`` (model.Channel or modem.ModemChannel)
    at ``now``; ``stats_sent``: None = every entry, else {key: counters last published}
    (changed entries only, updated here). Shared with the channel server."""
    parts = [None]
    bps = channel.model.bps
    entries = channel.stats.items()
    if stats_sent is not None:
        changed = []
        for key, s in entries:
            # Every event moves one of these (offer, start, drop, delivery).
            mark = (s.offered_msgs, s.delivered_msgs, s.dropped_msgs, s.queued)
            if stats_sent.get(key) != mark:
                stats_sent[key] = mark
                changed.append((key, s))
        entries = changed
    for key, s in sorted(entries, key=_KEY):
        dist = distance(key[0], key[1])
        parts.append(_link_names(key))
        parts.append(_LINK_NUMBERS.pack(
            s.offered_msgs, s.offered_bytes, s.delivered_msgs, s.delivered_bytes, s.dropped_msgs, s.dropped_bytes,
            s.dropped_loss, s.dropped_range, s.dropped_queue, s.dropped_fault, s.dropped_bad_tag,
            s.dropped_unknown_sender, s.dropped_replay, s.dropped_sender_mismatch, s.dropped_undecodable,
            s.queued, s.mean_latency, s.latency_max, dist, bps(dist)))
    t = stamp(now)
    parts[0] = _STAMP_COUNT.pack(t.secs, t.nsecs, (len(parts) - 1) // 2)
    parts.append(_UINT64.pack(malformed))
    return b''.join(parts)


def modem_stats(channel, distance, now):
    """The ModemStats message of a modem.ModemChannel at ``now`` (shared with the channel server)."""
    cfg = channel.config
    out = ModemStats(stamp=stamp(now), mac=cfg.mac.kind, rate=str(cfg.rate))
    drops = {}
    for (src, dst, _topic), s in channel.stats.items():
        d = drops.setdefault((src, dst), dict.fromkeys(modemmod.CAUSES, 0))
        for cause in modemmod.CAUSES:
            d[cause] += getattr(s, 'dropped_' + cause)
    for (src, dst), c in sorted(channel.links.items()):
        ln = ModemLinkStats(src=src, dst=dst)
        ln.packets, ln.packets_heard, ln.frames, ln.frames_lost = c.packets, c.packets_heard, c.frames, c.frames_lost
        ln.bytes_used, ln.bytes_capacity = c.bytes_used, c.bytes_capacity
        for cause, n in drops.get((src, dst), dict.fromkeys(modemmod.CAUSES, 0)).items():
            setattr(ln, 'dropped_' + cause, n)
        ln.distance = distance(src, dst)
        out.links.append(ln)
    return out


class GlobalSync(object):
    def __init__(self, ctx, receiver_bounds=None):
        self.ctx = ctx
        base, robots, _ = agent_set(ctx)
        agents = [base] + robots
        positions = fixed_positions(ctx, agents, base)
        fixed = set(positions)   # agents without odometry
        self.topics = ctx.raw_param('~topics')
        if not isinstance(self.topics, dict):
            raise ParamError('parameter ~topics: invalid value %r (expected a mapping)' % (self.topics,))
        self.classes = {}
        for topic, type_name in sorted(self.topics.items()):
            cls = message_class(type_name)
            if cls is None:
                raise ParamError("parameter ~topics: unknown message type %r for %s" % (type_name, topic))
            self.classes[topic] = cls
        self.faults = fault_file.from_params(ctx, agents)
        self.wire = self.make_wire(ctx, agents)
        self.adv = adv.Adversaries(self.faults, self.wire, agents)
        positions.update(self.adv.positions())
        self.bounds = self.receiver_bounds(ctx, receiver_bounds)
        self.selfish = frozenset(f.agent for f in self.adv.selfish)
        checked = self.wire.framed or self.adv or self.bounds
        accept = self.accept if checked else None
        # Nothing reads or changes a message between its out/ and its in/ topics: the channel
        # carries the sender's bytes and forwards them as they are (the bytes a re-serialised
        # copy would have), and holds bytes, not message objects, in its queues.
        self.forward_bytes = not checked
        # the channel model, faults and positions: the core the channel server shares
        self.core = ChannelCore.from_params(
            ctx, agents, self.adv.channel_agents(), positions, self.faults, self.wire.kind,
            auth_overhead=authmod.OVERHEAD if self.wire.auth else 0, accept=accept,
            log=lambda fmt, *args: ctx.loginfo('globalsync: ' + fmt, *args))
        self.channel, self.modem, self.positions = self.core.channel, self.core.modem, self.core.positions
        self.distance = self.core.distance
        if self.modem:
            self.modem_pub = ctx.publisher('/channel/modem_stats', ModemStats, queue_size=10)
        self.fault_events = self.faults.events()
        self.fault_sent = 0   # fault_events[:fault_sent] are published
        self.fault_pub = ctx.publisher('/scenario/faults', FaultEvent, queue_size=20, latch=True)
        if self.faults:
            ctx.timer(ctx.param('~fault_repeat', low=0.0, low_open=True), self.on_fault_repeat)
        else:
            ctx.param('~fault_repeat', low=0.0, low_open=True)
        self.malformed = 0
        self.pubs = {(a, t): ctx.publisher('/%s/in/%s' % (a, t), cls, queue_size=100)
                     for a in agents for t, cls in self.classes.items()}
        self.stats_pub = ctx.publisher('/channel/stats', ChannelStats, queue_size=10)
        nodes = scenario_nodes(ctx)
        for a in agents:
            kind = nodes['base'] if a == base else nodes['robot']
            for t, cls in self.classes.items():
                ctx.subscribe_raw('/%s/out/%s' % (a, t), cls, functools.partial(self.on_out, a, t),
                                  queue_size=100, required=PUBLISHER_OF.get(t) in kind)
        for r in robots:
            if r not in fixed:
                ctx.subscribe('/%s/odom' % r, Odometry, functools.partial(self.on_odom, r), queue_size=1,
                              required='vehicle_simulator' in nodes['global'])
        self.depleted = frozenset()   # robots out of energy: their modem is dead
        ctx.subscribe('/scenario/depleted', String, self.on_depleted, queue_size=1, required=False)
        self.adv_pub = (ctx.publisher('/channel/adversary', String, queue_size=1, latch=True)
                        if self.adv or self.bounds else None)
        self.wire_pub = (ctx.publisher('/channel/wire', String, queue_size=1, latch=True)
                         if self.wire.origin is not None or self.wire.freshness > 0 else None)
        ctx.timer(ctx.param('~tick', low=0.0, low_open=True), self.on_tick)
        stats_period = ctx.param('~stats_period', low=0.0, low_open=True)
        all_links = ctx.param('~stats_all_links_up_to', kind=int, low=1)
        n = len(self.channel.agents)
        # Many agents: a message of all ~N^2 x topics entries per period costs more than the rest of
        # a 100-agent swarm; in a large one, changed entries only and less often.
        self.stats_sent = {} if n > all_links else None   # key -> counters last published
        ctx.timer(stats_period * n / all_links if n > all_links else stats_period, self.on_stats)

    @staticmethod
    def receiver_bounds(ctx, bounds_class):
        """The receivers' bounds of ~trust_cap, ~bid_cap and ~bid_cap_speed (task_allocation.bounds)."""
        trust_cap = ctx.param('~trust_cap', low=0.0, high=1.0)
        bid_cap = ctx.param('~bid_cap', kind=bool)
        speed = ctx.param('~bid_cap_speed', low=0.0)
        if bounds_class is None:
            if trust_cap > 0.0 or bid_cap:
                raise ParamError('parameter ~trust_cap/~bid_cap: receivers\' bounds need their class '
                                 '(build globalsync through swarm_runtime.node_table)')
            return None
        return bounds_class(trust_cap, bid_cap, speed)

    def make_wire(self, ctx, agents):
        codec = ctx.param('~codec', kind=str)
        if codec not in CODECS:
            raise ParamError('parameter ~codec: invalid value %r (valid: %s)' % (codec, ', '.join(CODECS)))
        use_auth = ctx.param('~auth', kind=bool)
        use_origin = ctx.param('~origin_auth', kind=bool)
        freshness = ctx.param('~freshness', low=0.0, high=authmod.MAX_FRESHNESS)
        if use_origin and (codec != 'compact' or not use_auth):
            raise ParamError('parameter ~origin_auth: true needs codec compact and auth true (got codec %s, auth %s)'
                             % (codec, str(use_auth).lower()))
        if freshness > 0 and not use_auth:
            raise ParamError('parameter ~freshness: %g needs auth true (the time field is in the authenticated frame)'
                             % freshness)
        key_file = ctx.param('~keys', kind=str)
        output = ctx.param('~output', kind=str)
        keys, seeds = None, None
        if use_auth and key_file:
            try:
                keys = authmod.load_keys(key_file, agents)
                if use_origin:
                    with open(key_file) as f:
                        seeds = originmod.load_seeds(yaml.safe_load(f), key_file, agents)
            except (OSError, ValueError) as err:
                raise ParamError('parameter ~keys: %s' % err)
            ctx.loginfo('globalsync: frame keys from %s', key_file)
        elif use_auth:
            seed = ctx.param('~seed', kind=int)
            keys = authmod.derive_keys(seed, agents)
            seeds = originmod.derive_seeds(seed, agents) if use_origin else None
            if output:
                path = os.path.join(os.path.dirname(os.path.abspath(output)), 'keys.yaml')
                authmod.write_keys(path, keys, originmod.key_file_sections(seeds) if seeds else None)
                ctx.loginfo('globalsync: no key file (keys:=); frame keys derived from seed %d, written to %s',
                            seed, path)
            else:
                ctx.loginfo('globalsync: no key file (keys:=); frame keys derived from seed %d (no bag, so '
                            'not written: swarm_main.channel.auth.derive_keys(%d, roster) gives them)', seed, seed)
        if codec != 'ros' or use_auth:
            ctx.loginfo('globalsync: wire format codec %s, auth %s, origin_auth %s, freshness %g s', codec,
                        'on' if use_auth else 'off', 'on' if use_origin else 'off', freshness)
        origin = originmod.Origin(agents, seeds) if use_origin else None
        if codec == 'ltcodecs':
            from swarm_main.channel import ltcodec
            others = sorted(set(self.classes) - set(ltcodec.TOPICS))
            if others:
                raise ParamError('parameter ~codec: ltcodecs has no configuration for %s' % ', '.join(others))
        try:
            return Wire(agents, self.classes, codec, use_auth, keys, origin, freshness)
        except (ImportError, ValueError, OSError) as err:
            raise ParamError('parameter ~codec: %s' % err)

    def wire_summary(self):
        """/channel/wire: the drops of origin authentication and fresh frames only, per topic and
        per kind of transmitter (roster or intruder), and the signature counts."""
        out = {}
        for (src, _dst, topic), s in sorted(self.channel.stats.items()):
            who = 'intruder' if src == adv.INTRUDER else 'roster'
            for cause in WIRE_CAUSES:
                n = getattr(s, 'dropped_' + cause)
                if n:
                    d = out.setdefault('dropped_' + cause, {}).setdefault(who, {})
                    d[topic] = d.get(topic, 0) + n
        if self.wire.origin is not None:
            out['origin'] = dict(self.wire.origin.counts)
        return out

    def accept(self, d):
        """The receiver's side of a delivery (Channel.accept): '' and d.payload = the message it
        accepts, or the drop cause."""
        if d.dst == adv.INTRUDER:
            self.adv.capture(d.topic, d.payload, d.arrival)
            return ''
        try:
            msg = self.wire.receive(d.dst, d.topic, d.payload, d.arrival)
        except Rejected as err:
            return err.reason
        if self.bounds:
            self.bounds.observe(d.dst, d.topic, msg)
            msg = self.bounds.apply(d.dst, d.topic, msg, self.selfish)
        if self.adv:
            self.adv.observe(d.dst, d.topic, msg)
            self.adv.note_accepted(d.topic, d.payload)
        d.payload = msg
        return ''

    def on_odom(self, robot, msg):
        self.positions[robot] = point(msg.pose.pose.position)

    def on_depleted(self, msg):
        self.depleted = frozenset(a for a in msg.data.split(',') if a)

    def on_out(self, src, topic, msg, nbytes, data):
        if src in self.depleted:
            return
        if msg is None:   # untrusted input: count, warn, never crash
            self.malformed += 1
            self.ctx.logwarn_throttle(5.0, 'globalsync: dropped malformed message on /%s/out/%s (%s); %d so far'
                                      % (src, topic, nbytes, self.malformed))
            return
        now = self.ctx.now()
        if self.bounds and topic == 'task':
            self.bounds.observe(src, topic, msg)   # the agent that sends a task knows it
        if self.adv:
            msg = self.adv.outgoing(src, topic, msg, now)
            for agent, t, m in self.adv.take_to_self():   # a forger's own agent believes its forgery
                self.pubs[(agent, t)].publish(m)
            if msg is None:
                return
        if self.forward_bytes:
            self.core.offer(src, topic, data, nbytes, now, key=topic)
            return
        try:
            payload, nbytes = self.wire.send(topic, msg, src, nbytes, now)
            if self.adv:
                self.adv.framed(msg, payload)
        except Rejected as err:
            self.malformed += 1
            self.ctx.logwarn_throttle(5.0, 'globalsync: dropped unencodable message on /%s/out/%s (%s); %d so far'
                                      % (src, topic, err, self.malformed))
            return
        # a relayed state goes after the agent's own (the modem's queue classes)
        key = 'state_relayed' if self.modem and topic == 'state' and msg.id != src else topic
        self.core.offer(src, topic, payload, nbytes, now, key=key)

    def fault_msg(self, e):
        return FaultEvent(stamp=stamp(e.time), kind=e.kind, subject=e.subject, starting=e.starting, index=e.index)

    def on_fault_repeat(self, _now):
        for e in self.fault_events[:self.fault_sent]:
            self.fault_pub.publish(self.fault_msg(e))

    def on_tick(self, now):
        while self.fault_sent < len(self.fault_events) and self.fault_events[self.fault_sent].time <= now:
            e = self.fault_events[self.fault_sent]
            self.fault_sent += 1
            self.ctx.loginfo('globalsync: sim %.1f s: fault %d %s %s %s', now, e.index, e.kind, e.subject,
                             'starts' if e.starting else 'ends')
            self.fault_pub.publish(self.fault_msg(e))
        if self.adv:
            for topic, payload, nbytes in self.adv.due(now):
                self.channel.send(adv.INTRUDER, topic, payload, nbytes, now)
        forward = self.forward_bytes
        for d in self.channel.advance(now):
            if forward:
                self.pubs[(d.dst, d.topic)].publish_serialized(d.payload)
            elif d.dst != adv.INTRUDER:
                self.pubs[(d.dst, d.topic)].publish(d.payload)

    def on_stats(self, now):
        self.stats_pub.publish_serialized(channel_stats_bytes(self.channel, self.distance, now, self.malformed,
                                                              self.stats_sent))
        if self.modem:
            self.modem_pub.publish(self.modem_stats(now))
        if self.wire_pub is not None:
            self.wire_pub.publish(String(data=yaml.safe_dump(self.wire_summary(), default_flow_style=True)))
        if self.adv_pub is not None:
            summary = dict(self.adv.summary(), **self.bounds.summary()) if self.bounds else self.adv.summary()
            self.adv_pub.publish(String(data=yaml.safe_dump(summary, default_flow_style=True)))

    def modem_stats(self, now):
        return modem_stats(self.channel, self.distance, now)

    def diagnostics(self, _now):
        """For swarm_runtime.diagnostics: bad messages and full-queue drops (loss and range drops
        are the channel model, not a fault of the node), every link's rate and backlog; in a
        swarm above ~stats_all_links_up_to agents (N^2 links) the links' count, how many have a
        backlog, the total and the largest (with its link) instead."""
        backlog, queue_drops = {}, 0
        for (src, dst, _topic), s in self.channel.stats.items():
            backlog[(src, dst)] = backlog.get((src, dst), 0) + s.queued
            queue_drops += s.dropped_queue
        values = {}
        if self.stats_sent is None:
            for (src, dst), queued in sorted(backlog.items()):
                values['%s->%s bps' % (src, dst)] = float(self.channel.model.bps(self.distance(src, dst)))
                values['%s->%s backlog' % (src, dst)] = queued
        else:
            worst = max(sorted(backlog.items()), key=lambda kv: kv[1], default=(None, 0))
            values['links'] = len(backlog)
            values['links with a backlog'] = sum(1 for q in backlog.values() if q)
            values['backlog'] = sum(backlog.values())
            values['largest backlog'] = worst[1]
            values['largest backlog link'] = '%s->%s' % worst[0] if worst[1] else '-'
        return {'drops': {'malformed': self.malformed, 'queue full': queue_drops}, 'values': values}
