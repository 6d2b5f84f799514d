"""Read a recorded run (rosbag) into plain data for ``analysis.metrics``.

``read_run(path)`` returns a ``RunData`` of lists and dicts; nothing of it refers to ROS types.
Times are the bag's message times in sim seconds since the clock started: the clock node starts
sim time at 0 (``swarm_main.world.clock_schedule``), so a time here is the ROS time the nodes saw, the time
the monitor's verdict and log lines give. A bag not on sim time (start above ``WALL_CLOCK``,
i.e. wall-clock stamps) is timed from its own start instead; ``RunData.time_origin`` says which.
The recorder may start a few seconds after the clock, so the first message need not be at 0.

A bag from a run that was stopped early has no index: ``rosbag record`` leaves
``NAME.bag.active``, and a recorder killed while closing leaves a ``.bag`` whose index is cut
off. Such a file is copied to a temporary directory and the copy is reindexed with rosbag's
Python API (what ``rosbag reindex`` does); the original is never modified. A chunk that was
being written when the recorder stopped is lost, as with ``rosbag reindex``.

Topics read (agents are BASE, robot1..robotN; everything per agent is under /<agent>/):

=========================  ==============================  ==================================
topic                      type                            RunData field
=========================  ==============================  ==================================
/<robot>/odom              nav_msgs/Odometry               odom {robot: [(t, x, y, z)]}
/<robot>/battery           std_msgs/Int32                  battery {robot: [(t, v)]}
/<agent>/MyPagerank        std_msgs/Float32                pagerank {agent: [(t, v)]}
/<agent>/TrustTable        adaptive_autonomy/IdValArray    trust {agent: [(t, {other: v})]}
/<robot>/task_utility      std_msgs/Float32                task_utility {robot: [(t, v)]}
/<robot>/plan_utility      std_msgs/Float32                plan_utility {robot: [(t, v)]}
/<agent>/bid               adaptive_autonomy/Bid           bids [record]
/<agent>/conflict          adaptive_autonomy/Conflict      conflicts [record]
/<agent>/taskstatus        adaptive_autonomy/TaskStatus    taskstatus [record]
/BASE/in/taskstatus        adaptive_autonomy/TaskStatus    base_in_taskstatus [record]
/BASE/state                adaptive_autonomy/StateRelay    base_position [(t, x, y, z)]
/channel/stats             adaptive_autonomy/ChannelStats  channel_links [last per link/topic];
                                                           dropped_loss/_range/_queue None in
                                                           bags older than those fields;
                                                           channel_samples [(t, [(src, dst, topic,
                                                           offered_msgs, offered_bytes,
                                                           delivered_msgs, queue_length, bps)])]
/<agent>/mission_status    std_msgs/String                 mission_status [(t, text)]
/scenario                  std_msgs/String (YAML)          scenario (dict or None)
/scenario/faults           adaptive_autonomy/FaultEvent    faults [record], repeats removed
/<base>/mission_tree       std_msgs/String (YAML)          mission_tree (the last one, or None)
/rosout                    rosgraph_msgs/Log               monitor_log [(t, text)]: the mission
                                                           monitor's lines ("monitor: " cut)
(every topic)                                              topic_counts {topic: messages}
=========================  ==============================  ==================================

/scenario is the clock node's YAML description of the run (``swarm_main.nodes.clock``'s
``scenario_description``: channel, agents, seed, mission, runtime, overrides, the channel's
limits, and in bags recorded since it carries them mode, options, recovery, faults, codec,
auth, layout, time_limit). The analysis reads whatever keys it has; a key a bag lacks is "not
recorded", never a default (``analysis.report.what_ran``).
"""
import contextlib
import heapq
import logging
import os
import shutil
import struct
import tempfile
from dataclasses import dataclass, field

import rosbag
import yaml

from analysis.metrics import sort_agents

log = logging.getLogger('rosout')

_SERIES_TOPICS = {'MyPagerank': 'pagerank', 'battery': 'battery',
                  'task_utility': 'task_utility', 'plan_utility': 'plan_utility'}
_LINK_FIELDS = ('offered_msgs', 'offered_bytes', 'delivered_msgs', 'delivered_bytes',
                'dropped_msgs', 'dropped_bytes', 'queue_length')
_LINK_FLOATS = ('mean_latency', 'max_latency', 'distance', 'bps')
_LINK_CAUSES = ('dropped_loss', 'dropped_range', 'dropped_queue',   # added to LinkStats 2026-12
                'dropped_fault',                                    # faults
                'dropped_bad_tag', 'dropped_unknown_sender', 'dropped_replay',   # wire format
                'dropped_sender_mismatch', 'dropped_undecodable')
MONITOR_PREFIX = 'monitor: '   # task_allocation.nodes.monitor starts every log line with it
WALL_CLOCK = 1e8   # s: a bag starting later than this (3 years of sim time) is on wall-clock time


@dataclass
class RunData:
    """Everything the analysis needs from one bag, as plain Python data."""
    source: str
    name: str
    reindexed: bool = False
    start_time: float = 0.0        # bag start, absolute sim time in seconds
    time_origin: float = 0.0       # subtracted from every stamp: 0 (sim time) or the bag start
    duration: float = 0.0          # bag end - bag start
    message_count: int = 0         # all messages in the bag, read or not
    agents: list = field(default_factory=list)
    robots: list = field(default_factory=list)
    pagerank: dict = field(default_factory=dict)
    trust: dict = field(default_factory=dict)
    odom: dict = field(default_factory=dict)
    battery: dict = field(default_factory=dict)
    task_utility: dict = field(default_factory=dict)
    plan_utility: dict = field(default_factory=dict)
    bids: list = field(default_factory=list)
    conflicts: list = field(default_factory=list)
    taskstatus: list = field(default_factory=list)
    base_in_taskstatus: list = field(default_factory=list)   # what reached BASE (the monitor's input)
    base_position: list = field(default_factory=list)        # BASE's own state: [(t, x, y, z)]
    channel_links: list = field(default_factory=list)
    channel_messages: int = 0
    channel_last_time: float = None  # time of the last /channel/stats (the counters' end)
    # Every /channel/stats as (t, [(src, dst, topic, offered_msgs, offered_bytes, delivered_msgs,
    # queue_length, bps)]), for saturation over time (derived.saturation).
    channel_samples: list = field(default_factory=list)
    mission_status: list = field(default_factory=list)
    # Relayed states: {'t', 'agent', 'dir' ('out' sent by agent, 'in' received by it), 'sender',
    # 'id', 'stamp'}, for delivery by distance band (metrics.state_delivery_by_band).
    state_relays: list = field(default_factory=list)
    scenario: dict = None
    scenario_text: str = None
    # /scenario/faults: {'t', 'kind', 'subject', 'starting', 'index'}, repeats removed
    faults: list = field(default_factory=list)
    mission_tree: dict = None      # the last /<base>/mission_tree (YAML: name, root, tasks)
    # The monitor's log lines (/rosout, text after "monitor: "): what it counted and when
    monitor_log: list = field(default_factory=list)
    topic_counts: dict = field(default_factory=dict)   # {topic: messages in the bag}
    # the last /channel/modem_stats (modem channel only): {'mac', 'rate', 'links': [{src, dst, counters}]}
    modem: dict = None
    energy: dict = None            # the last /scenario/energy (energy model: the vehicle simulator's summary)
    energy_released: list = field(default_factory=list)   # /<robot>/energy_released: {'t', 'robot', 'task'}


def bag_name(path):
    """'/x/test2.bag.active' -> 'test2'."""
    base = os.path.basename(path.rstrip('/'))
    for suffix in ('.active', '.bag'):
        if base.endswith(suffix):
            base = base[:-len(suffix)]
    return base


def find_bags(folder):
    """Every *.bag and *.bag.active in ``folder`` (not recursive), sorted.

    ``x.bag.active`` is skipped when ``x.bag`` exists (the recorder finished it), and
    ``*.orig.bag`` backups left by ``rosbag reindex`` are skipped.
    """
    names = sorted(os.listdir(folder))
    out = []
    for n in names:
        p = os.path.join(folder, n)
        if not os.path.isfile(p) or n.endswith('.orig.bag'):
            continue
        if n.endswith('.bag') or (n.endswith('.bag.active') and n[:-len('.active')] not in names):
            out.append(p)
    return out


def _is_indexed(path):
    try:
        with rosbag.Bag(path, 'r'):
            return True
    except rosbag.ROSBagUnindexedException:
        return False


def header_index_pos(path):
    """The ``index_pos`` field of a v2.0 bag's file header: where the index starts, 0 while the
    bag is being recorded. None if the file is not a readable v2.0 bag header."""
    with open(path, 'rb') as f:
        if f.readline() != b'#ROSBAG V2.0\n':
            return None
        raw = f.read(4)
        if len(raw) < 4:
            return None
        header = f.read(struct.unpack('<I', raw)[0])
    i = 0
    while i + 4 <= len(header):
        n = struct.unpack('<I', header[i:i + 4])[0]
        name, _, value = header[i + 4:i + 4 + n].partition(b'=')
        if name == b'index_pos' and len(value) == 8:
            return struct.unpack('<Q', value)[0]
        i += 4 + n
    return None


def reindex_copy(path, workdir):
    """Copy ``path`` into ``workdir`` and reindex the copy; return the copy's path.

    If the header says where the index starts but the index is damaged (recorder killed while
    closing), the copy is cut there first: every chunk lies before it, and rosbag's reindex
    would otherwise give up on the last chunk when it meets the broken index records.
    """
    copy = os.path.join(workdir, bag_name(path) + '.bag')
    shutil.copyfile(path, copy)
    index_pos = header_index_pos(copy)
    if index_pos and index_pos < os.path.getsize(copy):
        with open(copy, 'r+b') as f:
            f.truncate(index_pos)
    bag = rosbag.Bag(copy, 'a', allow_unindexed=True)
    try:
        for _ in bag.reindex():
            pass
    except (rosbag.ROSBagEncryptNotSupportedException, rosbag.ROSBagEncryptException):
        raise
    except Exception as err:  # as `rosbag reindex`: keep every chunk read before the damage
        log.warning('%s: reindex stopped early (%s); later data is lost', path, err)
    finally:
        bag.close()
    return copy


@contextlib.contextmanager
def open_bag(path):
    """Yield ``(rosbag.Bag, reindexed)``; an unindexed bag is read from a reindexed copy."""
    if not os.path.isfile(path):
        raise IOError('no such bag file: %s' % path)
    if not path.endswith('.active') and _is_indexed(path):
        with rosbag.Bag(path, 'r') as bag:
            yield bag, False
        return
    workdir = tempfile.mkdtemp(prefix='analyse_bag_')
    try:
        log.info('%s is not indexed (run stopped early?); reading a reindexed copy', path)
        copy = reindex_copy(path, workdir)
        with rosbag.Bag(copy, 'r') as bag:
            yield bag, True
    finally:
        shutil.rmtree(workdir, ignore_errors=True)


_AGENT_TOPICS = set(_SERIES_TOPICS) | {'odom', 'TrustTable', 'bid', 'conflict', 'taskstatus',
                                       'mission_status', 'energy_released'}


def _wanted(topic):
    """Only the topics the analysis uses are deserialised (not the relayed in/ and out/ ones)."""
    if topic in ('/scenario', '/channel/stats', '/channel/modem_stats', '/BASE/in/taskstatus', '/BASE/state',
                 '/scenario/faults', '/rosout', '/BASE/mission_tree', '/scenario/energy'):
        return True
    if _relayed_state(topic):
        return True
    parts = _split(topic)
    return parts is not None and parts[1] in _AGENT_TOPICS


def _relayed_state(topic):
    """(agent, 'out' or 'in') for /<agent>/out/state and /<agent>/in/state, else None."""
    parts = topic.strip('/').split('/')
    if len(parts) == 3 and parts[1] in ('out', 'in') and parts[2] == 'state':
        return parts[0], parts[1]
    return None


def _split(topic):
    parts = topic.strip('/').split('/')
    return parts if len(parts) == 2 else None


def read_run(path):
    """Read the bag at ``path`` (``.bag`` or ``.bag.active``) into a ``RunData``."""
    run = RunData(source=os.path.abspath(path), name=bag_name(path))
    with open_bag(path) as (bag, reindexed):
        run.reindexed = reindexed
        if bag.get_message_count() == 0:
            return run
        info = bag.get_type_and_topic_info().topics
        topics = [tp for tp in info if _wanted(tp)]
        messages = ((topic, msg, stamp.to_sec()) for topic, msg, stamp in bag.read_messages(topics=topics))
        return fill_run(run, bag.get_start_time(), bag.get_end_time(), bag.get_message_count(),
                        {tp: int(i.message_count) for tp, i in info.items()}, messages)


SWARM_RECORD = 'swarm.yaml'


def is_swarm_folder(path):
    """A namespaced swarm's out:= folder (scripts/netns_swarm): it holds swarm.yaml."""
    return os.path.isdir(path) and os.path.isfile(os.path.join(path, SWARM_RECORD))


def read_swarm(folder):
    """One ``RunData`` from a namespaced swarm's folder: the topics of every vehicle's bag
    (``<agent>.bag``, each vehicle's own) and of the server's ``channel.bag``, merged in memory
    by record time (sim time on every master), as one single-master bag would hold them."""
    with open(os.path.join(folder, SWARM_RECORD)) as f:
        record = yaml.safe_load(f) or {}
    labels = list(record.get('agents') or []) + ['channel']
    paths = [os.path.join(folder, label + '.bag') for label in labels]
    paths = [p for p in paths if os.path.isfile(p) or os.path.isfile(p + '.active')]
    paths = [p if os.path.isfile(p) else p + '.active' for p in paths]
    if not paths:
        raise IOError('swarm folder %s: no <agent>.bag or channel.bag' % folder)
    run = RunData(source=os.path.abspath(folder), name=os.path.basename(os.path.normpath(folder)))
    with contextlib.ExitStack() as stack:
        bags = [stack.enter_context(open_bag(p)) for p in paths]
        run.reindexed = any(reindexed for _, reindexed in bags)
        bags = [bag for bag, _ in bags if bag.get_message_count() > 0]
        if not bags:
            return run
        counts, streams = {}, []
        for bag in bags:
            info = bag.get_type_and_topic_info().topics
            for tp, i in info.items():
                counts[tp] = counts.get(tp, 0) + int(i.message_count)
            topics = [tp for tp in info if _wanted(tp)]
            streams.append((topic, msg, stamp.to_sec()) for topic, msg, stamp in bag.read_messages(topics=topics))
        start = min(b.get_start_time() for b in bags)
        described = swarm_description(record)
        if described is not None:   # no vehicle has the single-master clock that publishes it
            streams.insert(0, iter([('/scenario', described, start)]))
        messages = heapq.merge(*streams, key=lambda m: m[2])
        return fill_run(run, start, max(b.get_end_time() for b in bags),
                        sum(b.get_message_count() for b in bags), counts, messages)


def swarm_description(record):
    """The /scenario message a single-master run's clock would have published, rebuilt from a
    swarm.yaml's arguments and the config files they name (runtime ``netns``); None if its
    arguments do not parse."""
    from std_msgs.msg import String
    from swarm_main.nodes.clock import scenario_description
    from swarm_runtime import launch_args
    try:
        values, given = launch_args.parse(list(record.get('args') or []))
    except launch_args.ArgError:
        return None
    config = os.path.join(launch_args.PACKAGE_DIR, 'config')

    def load(*names):
        out = {}
        for name in names:
            with open(os.path.join(config, name)) as f:
                out.update(yaml.safe_load(f) or {})
        return out
    channel = values['channel']
    channel_file = channel if channel.endswith('.yaml') else os.path.join('channels', channel + '.yaml')
    params = {'/globalsync/' + k: v for k, v in load('channel.yaml', channel_file).items()}
    params.update({'/biddingstate/' + k: v for k, v in load('mission.yaml').items()})
    params.update({'/' + k: v for k, v in load('scenario.yaml').items()})
    params.update({'/globalsync/codec': 'compact', '/globalsync/auth': True, '/scenario/runtime': 'netns',
                   '~step': values['step'], '/scenario/layout': values['layout'] if 'layout' in given else 'agent'})
    for key in ('channel', 'seed', 'speed', 'mission', 'mode', 'recovery', 'faults'):
        params['/scenario/' + key] = values[key]
    # as launch/vehicle.launch sets it: BASE's monitor ends the run at duration without a time limit
    params['/scenario/time_limit'] = values['time_limit'] or values['duration']
    if 'auv_speed' in given:
        params['/scenario/auv_speed'] = values['auv_speed']
    base = params.get('/base_name', 'BASE')
    robots = [a for a in record.get('agents') or [] if a != base]
    return String(data=scenario_description(lambda name, default=None: params.get(name, default), robots))


def run_from_records(records, source, name='run'):
    """A ``RunData`` from a batch recorder's in-memory ``records`` [(topic, connection id, secs,
    nsecs, class, bytes)] (swarm_runtime.batch.recorder), the same as ``read_run`` gives for
    the bag those records make: the messages in the order rosbag reads them (by time, then by
    connection), each deserialised from the bytes it was sent as."""
    run = RunData(source=source, name=name)
    if not records:
        return run
    counts = {}
    for rec in records:
        counts[rec[0]] = counts.get(rec[0], 0) + 1
    wanted = {tp for tp in counts if _wanted(tp)}
    chosen = sorted((r for r in records if r[0] in wanted), key=lambda r: (r[2], r[3], r[1]))
    first, last = min(records, key=lambda r: (r[2], r[3])), max(records, key=lambda r: (r[2], r[3]))
    messages = ((topic, cls().deserialize(data), _to_sec(secs, nsecs))
                for topic, _, secs, nsecs, cls, data in chosen)
    return fill_run(run, _to_sec(first[2], first[3]), _to_sec(last[2], last[3]), len(records), counts, messages)


def _link_record(ln):
    """channel_links' entry of one LinkStats."""
    rec = {'src': ln.src, 'dst': ln.dst, 'topic': ln.topic}
    rec.update({f: int(getattr(ln, f)) for f in _LINK_FIELDS})
    rec.update({f: float(getattr(ln, f)) for f in _LINK_FLOATS})
    rec.update({f: (int(getattr(ln, f)) if hasattr(ln, f) else None) for f in _LINK_CAUSES})
    return rec


def _to_sec(secs, nsecs):
    return float(secs) + float(nsecs) / 1e9   # genpy.Time.to_sec


def fill_run(run, start, end, message_count, topic_counts, messages):
    """Fill ``run`` from the wanted ``messages`` [(topic, message, record time s)] in read order;
    ``start``/``end``: the first and last record time of all messages."""
    links = {}
    run.start_time = start
    run.duration = end - start
    t0 = run.time_origin = start if start > WALL_CLOCK else 0.0
    run.message_count = message_count
    run.topic_counts = topic_counts
    agents = set()
    for topic, msg, stamp in messages:
        t = stamp - t0
        if topic == '/rosout':   # only the monitor's lines: what BASE counted, before its verdict
            if msg.msg.startswith(MONITOR_PREFIX):
                run.monitor_log.append((t, msg.msg[len(MONITOR_PREFIX):]))
            continue
        if topic == '/BASE/mission_tree':
            try:
                tree = yaml.safe_load(msg.data)
            except yaml.YAMLError as err:
                log.warning('/BASE/mission_tree is not valid YAML (%s)', err)
                tree = None
            run.mission_tree = tree if isinstance(tree, dict) else None
            continue
        if topic == '/scenario':
            run.scenario_text = msg.data
            try:
                run.scenario = yaml.safe_load(msg.data)
            except yaml.YAMLError as err:
                log.warning('/scenario is not valid YAML (%s)', err)
                run.scenario = None
            if not isinstance(run.scenario, dict):
                run.scenario = None
            continue
        if topic == '/scenario/energy':
            try:
                summary = yaml.safe_load(msg.data)
            except yaml.YAMLError:
                summary = None
            if isinstance(summary, dict):
                run.energy = summary
            continue
        if topic == '/scenario/faults':   # globalsync repeats them for late recorders
            rec = {'t': msg.stamp.to_sec() - t0, 'kind': msg.kind, 'subject': msg.subject,
                   'starting': bool(msg.starting), 'index': int(msg.index)}
            if rec not in run.faults:
                run.faults.append(rec)
            continue
        if topic == '/channel/modem_stats':   # cumulative: the last one counts
            run.modem = {'mac': msg.mac, 'rate': msg.rate,
                         'links': [{f: (getattr(ln, f) if f in ('src', 'dst') else float(getattr(ln, f)))
                                    for f in ln.__slots__} for ln in msg.links]}
            continue
        if topic == '/channel/stats':
            run.channel_messages += 1
            run.channel_last_time = t
            run.channel_samples.append((t, [(ln.src, ln.dst, ln.topic, int(ln.offered_msgs), int(ln.offered_bytes),
                                             int(ln.delivered_msgs), int(ln.queue_length), float(ln.bps))
                                            for ln in msg.links]))
            for ln in msg.links:
                links[(ln.src, ln.dst, ln.topic)] = ln  # cumulative: the last one counts
            continue
        relayed = _relayed_state(topic)
        if relayed is not None:
            run.state_relays.append({'t': t, 'agent': relayed[0], 'dir': relayed[1],
                                     'sender': msg.sender, 'id': msg.id, 'stamp': msg.stamp.to_sec()})
            continue
        if topic == '/BASE/in/taskstatus':
            run.base_in_taskstatus.append({'t': t, 'agent': 'BASE', 'sender': msg.sender,
                                           'task': int(msg.id), 'status': msg.status,
                                           'owner': msg.owner})
            continue
        if topic == '/BASE/state':
            if msg.id == 'BASE':   # BASE's own state, not one it relays
                run.base_position.append((t, msg.pos.x, msg.pos.y, msg.pos.z))
            continue
        parts = _split(topic)
        if parts is None:
            continue
        agent, name = parts
        if name in _SERIES_TOPICS:
            getattr(run, _SERIES_TOPICS[name]).setdefault(agent, []).append((t, float(msg.data)))
        elif name == 'odom':
            p = msg.pose.pose.position
            run.odom.setdefault(agent, []).append((t, p.x, p.y, p.z))
        elif name == 'TrustTable':
            run.trust.setdefault(agent, []).append(
                (t, {iv.id: float(iv.value) for iv in msg.data}))
        elif name == 'bid':
            run.bids.append({'t': t, 'agent': agent, 'sender': msg.sender or agent,
                             'task': int(msg.id), 'auction': int(msg.auction),
                             'bid': float(msg.bid)})
        elif name == 'conflict':
            rec = {'t': t, 'agent': msg.agent or agent, 'task': int(msg.task)}
            for side in ('winner', 'loser'):
                rec[side + '_owner'] = getattr(msg, side + '_owner')
                rec[side + '_decider'] = getattr(msg, side + '_decider')
                rec[side + '_authority'] = float(getattr(msg, side + '_authority'))
                rec[side + '_bid'] = float(getattr(msg, side + '_bid'))
                stamp = getattr(msg, side + '_stamp', None)   # absent in bags before 2026-12
                rec[side + '_stamp'] = stamp.to_sec() if stamp is not None else None
            run.conflicts.append(rec)
        elif name == 'taskstatus':
            run.taskstatus.append({'t': t, 'agent': agent, 'sender': msg.sender,
                                   'task': int(msg.id), 'status': msg.status,
                                   'stamp': msg.stamp.to_sec(),
                                   'owner': msg.owner, 'authority': float(msg.authority),
                                   'bid': float(msg.bid)})
        elif name == 'mission_status':
            run.mission_status.append((t, msg.data))
        elif name == 'energy_released':
            run.energy_released.append({'t': t, 'robot': agent, 'task': int(msg.data)})
        else:
            continue
        agents.add(agent)
    run.channel_links = [_link_record(links[k]) for k in sorted(links)]
    run.agents = sort_agents(agents)
    # Robots are the agents with a vehicle; BASE is never one, even if it publishes a position.
    run.robots = sort_agents((set(run.odom) | set(run.task_utility) | set(run.battery)) - {'BASE'})
    return run
