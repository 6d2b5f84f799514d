"""ROS diagnostics for every node, done once for all of them (no ROS in here).

Both runtimes (swarm_runtime.ros_runtime.main, swarm_runtime.batch.runner) call ``attach(ctx)``
before they build a node and ``start(ctx, node)`` after. Every ``period`` sim seconds the node
then publishes a ``diagnostic_msgs/DiagnosticArray`` on ``/diagnostics`` (the ROS convention:
``rostopic echo /diagnostics``, rqt_runtime_monitor) with one status named after the node
(``/robot1/trust``; hardware_id: the agent, ``swarm`` for the global nodes) holding

* its drops per reason: every ``swarm_runtime.nodeutil.DropCounter`` the node holds as an
  attribute, plus the ``drops`` of its optional hook (below);
* ``heard`` (sim s since the node last received a message from another agent, i.e. on one of
  its ``in/`` topics, that it did not drop) when it listens to any;
* the ``values`` of its hook (queue lengths; globalsync: every link's rate and backlog).

Levels: ERROR when a node that listens to other agents has heard from none for
``contact_timeout`` sim seconds (counted from its start when it never heard one); else WARN
when its drops grew since its previous report; else OK.

The optional hook: a node class may define ``diagnostics(self, now)`` returning a dict with
``drops`` ({reason: count so far}) and/or ``values`` ({key: number or text}).

Parameters (config/diagnostics.yaml, loaded by scenario.launch at /scenario/diagnostics):
``period`` (sim s, > 0; 0 = no diagnostics) and ``contact_timeout`` (sim s, > 0). A partial
scenario that does not load the file (some rostests) runs without diagnostics. Everything runs
on sim time and reads only node state, so a batch run stays deterministic and no node behaves
differently with diagnostics on.
"""
import math
import struct

from swarm_runtime.nodeutil import DropCounter
from swarm_runtime.rosbytes import U32, string

OK, WARN, ERROR = 0, 1, 2     # diagnostic_msgs/DiagnosticStatus levels
TOPIC = '/diagnostics'
PARAMS = '/scenario/diagnostics'


def drop_counts(node, hook=None):
    """{reason: count} over every DropCounter attribute of ``node`` and the hook's ``drops``."""
    counts = {}
    for value in vars(node).values():
        if isinstance(value, DropCounter):
            for reason, n in value.counts.items():
                counts[reason] = counts.get(reason, 0) + n
    for reason, n in ((hook or {}).get('drops') or {}).items():
        counts[reason] = counts.get(reason, 0) + n
    return counts


def level_of(drops_total, previous_total, listens, last_heard, start, now, contact_timeout):
    """(level, message) of one report (module docstring)."""
    if listens:
        silent = now - (start if last_heard is None else last_heard)
        if silent >= contact_timeout:
            return ERROR, ('heard from no agent since it started (%.1f s)' % silent if last_heard is None
                           else 'heard from no agent for %.1f s' % silent)
    if drops_total > previous_total:
        return WARN, '%d messages dropped since the last report (%d in all)' % (
            drops_total - previous_total, drops_total)
    return OK, 'ok'


def text(value):
    if isinstance(value, float):
        return 'inf' if math.isinf(value) else '%.6g' % value
    return str(value)


class NodeHealth(object):
    """The diagnostics state of one node: when it last heard another agent, its drop total at
    the previous report. ``report`` is ROS-free (plain dict out)."""

    def __init__(self, name, hardware_id, contact_timeout, start):
        self.name, self.hardware_id = name, hardware_id
        self.contact_timeout = contact_timeout
        self.start = start
        self.listens = False
        self.last_heard = None
        self.previous_total = 0
        self.node = None

    def heard(self, now):
        self.last_heard = now

    def report(self, node, now):
        """{'level', 'name', 'message', 'hardware_id', 'values': [(key, text)]}."""
        hook = node.diagnostics(now) if hasattr(node, 'diagnostics') else {}
        counts = drop_counts(node, hook)
        total = sum(counts.values())
        level, message = level_of(total, self.previous_total, self.listens, self.last_heard, self.start,
                                  now, self.contact_timeout)
        self.previous_total = total
        values = [('dropped', text(total))]
        values += [('dropped: %s' % reason, text(n)) for reason, n in sorted(counts.items())]
        if self.listens:
            values.append(('heard', 'never' if self.last_heard is None else text(now - self.last_heard)))
        values += [(str(k), text(v)) for k, v in sorted(((hook or {}).get('values') or {}).items())]
        return {'level': level, 'name': self.name, 'message': message, 'hardware_id': self.hardware_id,
                'values': values}


_HEADER_ONE_STATUS = struct.Struct('<3I4xIb')   # seq 0, stamp, frame_id '', 1 status, its level


def report_bytes(report, secs, nsecs):
    """A report as the serialised diagnostic_msgs/DiagnosticArray of one DiagnosticStatus,
    header.seq 0 (the publisher sets it): what genpy makes of the message, written directly
    (every node publishes one each period)."""
    parts = [_HEADER_ONE_STATUS.pack(0, secs, nsecs, 1, report['level']), string(report['name']),
             string(report['message']), string(report['hardware_id']), U32.pack(len(report['values']))]
    for key, value in report['values']:
        parts.append(string(key))
        parts.append(string(value))
    return b''.join(parts)


def from_other_agents(topic):
    """True for a resolved topic that carries other agents' messages (``/<agent>/in/<t>``)."""
    return '/in/' in topic


def attach(ctx):
    """Before the node is built: note every message that reaches it from another agent (wraps
    the context's subscribe and subscribe_raw). Returns the NodeHealth (also ``ctx.health``)."""
    health = NodeHealth(ctx.full_name, ctx.namespace.strip('/') or 'swarm', None, ctx.now())
    ctx.health = health

    def wrap(subscribe, raw):
        def wrapped(topic, msg_class, callback, *args, **kwargs):
            if not from_other_agents(ctx.resolve(topic)):
                return subscribe(topic, msg_class, callback, *args, **kwargs)
            health.listens = True

            def noted(msg, *rest):
                # A message the node drops (malformed, unknown sender) is no contact. Its
                # DropCounters (made with this context) count every drop on ctx.drop_events.
                before = getattr(ctx, 'drop_events', 0)
                result = callback(msg, *rest)
                if (not raw or msg is not None) and getattr(ctx, 'drop_events', 0) == before:
                    health.heard(ctx.now())
                return result
            return subscribe(topic, msg_class, noted, *args, **kwargs)
        return wrapped
    ctx.subscribe = wrap(ctx.subscribe, False)
    ctx.subscribe_raw = wrap(ctx.subscribe_raw, True)
    return health


def start(ctx, node):
    """After the node is built: publish its status every period (module docstring). Returns
    False when the scenario has no diagnostics (no /scenario/diagnostics, or period 0)."""
    health = getattr(ctx, 'health', None) or attach(ctx)
    health.node = node
    if not ctx.has_param(PARAMS + '/period'):
        return False
    period = ctx.param(PARAMS + '/period', low=0.0)
    health.contact_timeout = ctx.param(PARAMS + '/contact_timeout', low=0.0, low_open=True)
    if period == 0.0:
        return False
    from diagnostic_msgs.msg import DiagnosticArray
    from swarm_runtime.convert import stamp
    pub = ctx.publisher(TOPIC, DiagnosticArray, queue_size=10)

    def on_timer(now):
        t = stamp(now)
        pub.publish_serialized(report_bytes(health.report(node, now), t.secs, t.nsecs))
    ctx.timer(period, on_timer)
    return True
