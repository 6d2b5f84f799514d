"""The discrete-event runtime of the batch runner: one process, no master, exact event times.

``Scheduler`` is a heap of (time, seq, event): events run in time order, and events of the same
time in the order they were scheduled (seq), so a run is the same sequence of calls every time.
``Bus`` holds the topics and services of one run. ``BatchContext`` is the
``runtime.NodeContext`` that every node of the run gets.

What is exact here and only approximate in the rospy runtime:

* A timer fires at ``t0 + k * period`` (t0: its creation time), not at the first clock step
  after that (live sim time moves in 0.05 s steps).
* A publish is delivered to every subscriber of the resolved topic as an event at the same sim
  time, after the publisher's callback has returned (never re-entrantly), in publish order.
  Subscribers are taken when the event runs, so a message published in a constructor reaches the
  nodes built after it, as a latched or connected-later topic does in ROS. Messages travel
  serialised: each subscriber gets the message as the wire would give it (float32 fields
  rounded, ``header.seq`` set per publisher from 1, as rospy does), deserialised once per
  publish (swarm_runtime.batch.decoders for the relayed thesis messages) and shared (with
  ``Bus.RECEIVED_CACHE``, also with later publishes of the same bytes; a callback must not
  modify a message it received: ``Bus(check_received=True)`` fails a run that does).
* A service call is a direct call of the server's handler (request and response are sent
  through their serialisation too); no server means ServiceUnavailable at once.
* ``shutdown(code)`` of any node ends the run after the current event; then every node's
  on_shutdown hooks run (in build order).

Nothing here reads the wall clock: the recorded bag depends only on the run's arguments.
"""
import heapq
import io
import os
import sys
from collections import deque

from swarm_runtime.batch.decoders import DECODERS as _DECODERS
from swarm_runtime.contract import NodeContext, ServiceUnavailable
from swarm_runtime.rosbytes import with_seq

_BytesIO = io.BytesIO

# rosgraph_msgs/Log levels
DEBUG, INFO, WARN, ERROR, FATAL = 1, 2, 4, 8, 16
LEVEL_NAMES = {DEBUG: 'DEBUG', INFO: 'INFO', WARN: 'WARN', ERROR: 'ERROR', FATAL: 'FATAL'}


class EventStorm(RuntimeError):
    """Too many events at one sim time: some node answers its own messages for ever."""


class Scheduler(object):
    """Events in (time, seq) order: a heap of (time, seq, function, args) for later times and a
    FIFO of (function, args) for the current instant; ``run`` calls them in that order."""

    # Events at one sim time beyond this are a loop, not a scenario (a 10-robot Test 4 second
    # has a few thousand).
    MAX_EVENTS_PER_INSTANT = 1000000

    def __init__(self):
        self.heap = []
        # Events at the current time (every publish's delivery): each was scheduled after every
        # heap event of this time, so they run after those, in scheduling order, without a heap
        # push and pop each.
        self.instant = deque()
        self.seq = 0
        self.now = 0.0
        self.stopped = False
        self.events = 0

    def at(self, time, fn, *args):
        if time <= self.now:   # never back in time
            self.instant.append((fn, args))
        else:
            heapq.heappush(self.heap, (time, self.seq, fn, args))
            self.seq += 1

    def stop(self):
        self.stopped = True

    def pending(self):
        return len(self.heap) + len(self.instant)

    def run(self, until=None):
        """Run events until none is left, ``stop()`` or the next event is after ``until``."""
        heap, pop, instant, popleft = self.heap, heapq.heappop, self.instant, self.instant.popleft
        limit = self.MAX_EVENTS_PER_INSTANT
        same = 0
        while not self.stopped:
            if heap and heap[0][0] <= self.now:
                fn, args = pop(heap)[2:]
            elif instant:
                fn, args = popleft()
            elif heap:
                if until is not None and heap[0][0] > until:
                    break
                self.now, _, fn, args = pop(heap)
                same = 0
            else:
                break
            same += 1
            if same > limit + 1:
                raise EventStorm('more than %d events at sim time %.6f s' % (limit, self.now))
            self.events += 1
            fn(*args)


def decode(cls, data):
    """The message of ``data``: swarm_runtime.batch.decoders for the types it has, else genpy."""
    fast = _DECODERS.get(cls)
    return cls().deserialize(data) if fast is None else fast(data)


def serialize(msg):
    buff = _BytesIO()
    msg.serialize(buff)
    return buff.getvalue()


class Topic(object):
    __slots__ = ('name', 'subs', 'latched', 'publishers', 'types')

    def __init__(self, name):
        self.name = name
        # ((ctx, msg_class, callback, raw, required), ...): a new tuple on each subscription, so
        # a delivery iterates the subscribers of its start without a copy
        self.subs = ()
        self.latched = None     # (msg_class, data) of the last latched message delivered
        self.publishers = []    # [ctx full names]
        self.types = set()


class Publisher(object):
    """``publish(msg)``: record it, and deliver it to the topic's subscribers at this sim time."""

    def __init__(self, bus, ctx, topic, msg_class, latch):
        self.bus, self.ctx, self.topic, self.msg_class, self.latch = bus, ctx, topic, msg_class, latch
        self.seq = 0
        self.header = msg_class._has_header
        self.callerid = ctx.full_name

    def publish(self, msg):
        if self.header:
            self.seq += 1
            header = msg.header
            header.seq = self.seq     # as rospy does for every message with a header
            if header.frame_id is None:
                header.frame_id = '0'
        buff = _BytesIO()
        msg.serialize(buff)
        self._send(type(msg), buff.getvalue())

    def publish_serialized(self, data):
        """The message of ``data`` (this publisher's class): recorded and delivered as those
        bytes, as publish would after serialising it; a header's seq (its first 4 bytes) is
        set as publish sets it."""
        if self.header:
            self.seq += 1
            data = with_seq(data, self.seq)
        self._send(self.msg_class, data)

    def _send(self, cls, data):
        bus = self.bus
        if bus.recorder is not None:
            bus.recorder.write(self.topic.name, cls, data, bus.scheduler.now, self.callerid, self.latch)
        # at this sim time, after every event already scheduled for it (Scheduler.at)
        bus.scheduler.instant.append((bus.deliver, (self.topic, cls, data, self.latch)))


class MutatedMessage(RuntimeError):
    """A node modified a message it received (``Bus(check_received=True)``)."""


class Bus(object):
    """Topics, services and the recorder of one run.

    Received messages are shared: one deserialised message per publish for all its subscribers,
    and with ``RECEIVED_CACHE`` > 0 one for every publish of the same type and bytes while it is
    in ``received`` (a relay sends on the bytes it got). ``check_received``: after each callback
    and at each reuse, the message must still serialise to the bytes it came from, else
    MutatedMessage names the node (for tests: a node must not modify what it received)."""

    # Messages kept for reuse (0: none), cleared when either bound is reached. Off: it saved ~4 %
    # CPU on Test 2 with 3 AUVs but cost 15-20 % with 100 (the kept messages outlive the young
    # GC generations, and the channel's queues make the old one large).
    RECEIVED_CACHE = 0
    RECEIVED_CACHE_BYTES = 256 * 1024     # of serialised messages (the objects are ~10x more)

    def __init__(self, scheduler, recorder=None, check_received=False):
        self.scheduler = scheduler
        self.recorder = recorder
        self.check_received = check_received
        self.received = {}       # (class, bytes) -> the deserialised message
        self.received_bytes = 0
        self.topics = {}
        self.services = {}       # resolved name -> (ctx, srv_class, handler)
        self.current = None      # the context whose code runs now (named when it raises)
        self.type_warned = set()

    def topic(self, name):
        t = self.topics.get(name)
        if t is None:
            t = self.topics[name] = Topic(name)
        return t

    def deliver(self, topic, cls, data, latch):
        if latch:
            topic.latched = (cls, data)
        msg = None
        for ctx, sub_class, callback, raw, _ in topic.subs:
            if ctx.ended:
                continue
            if sub_class is not cls and sub_class._type != cls._type:
                if raw:
                    self.current = ctx
                    callback(None, 'type %s, expected %s' % (cls._type, sub_class._type), None)
                elif (topic.name, ctx.full_name) not in self.type_warned:
                    # rospy refuses the connection: the subscriber never hears this publisher
                    self.type_warned.add((topic.name, ctx.full_name))
                    ctx.logerr('%s: %s is published as %s, subscribed as %s: not delivered',
                               ctx.full_name, topic.name, cls._type, sub_class._type)
                continue
            if msg is None and self.RECEIVED_CACHE:
                msg = self.received.get((cls, data))
                if msg is None:
                    if len(self.received) >= self.RECEIVED_CACHE or self.received_bytes >= self.RECEIVED_CACHE_BYTES:
                        self.received.clear()
                        self.received_bytes = 0
                    msg = self.received[(cls, data)] = decode(cls, data)
                    self.received_bytes += len(data)
                elif self.check_received:
                    self.check_unchanged(msg, data, topic, None)
            elif msg is None:
                msg = decode(cls, data)
            self.current = ctx
            if raw:
                callback(msg, len(data), data)
            else:
                callback(msg)
            if self.check_received:
                self.check_unchanged(msg, data, topic, ctx)

    def check_unchanged(self, msg, data, topic, ctx):
        if serialize(msg) != data:
            raise MutatedMessage('%s modified a message it received on %s (received messages are shared: '
                                 'copy before changing)' % (ctx.full_name if ctx else 'a node', topic.name))

    def call(self, ctx, name, srv_class, args):
        server = self.services.get(name)
        if server is None:
            raise ServiceUnavailable('no server for %s' % name)
        server_ctx, server_class, handler = server
        request = server_class._request_class(*args)
        request = server_class._request_class().deserialize(serialize(request))
        self.current = server_ctx
        try:
            response = handler(request)
        finally:
            self.current = ctx
        return srv_class._response_class().deserialize(serialize(response))


class Timer(object):
    __slots__ = ('ctx', 'period', 'callback', 'oneshot', 'start', 'count', 'cancelled')

    def __init__(self, ctx, period, callback, oneshot):
        self.ctx, self.period, self.callback, self.oneshot = ctx, period, callback, oneshot
        self.start = ctx.bus.scheduler.now
        self.count = 0
        self.cancelled = False

    def schedule(self):
        # Exact multiples of the period from the creation time: no drift from summing periods.
        self.ctx.bus.scheduler.at(self.start + (self.count + 1) * self.period, self.fire)

    def fire(self):
        if self.cancelled or self.ctx.ended:
            return
        self.count += 1
        if not self.oneshot:
            self.schedule()
        bus = self.ctx.bus
        bus.current = self.ctx
        self.callback(bus.scheduler.now)

    def shutdown(self):
        self.cancelled = True


class BatchContext(NodeContext):
    """One node's view of the run. ``params``: a swarm_runtime.batch.paramtree.ParamTree;
    ``runner``: gets ``on_node_shutdown(ctx, code, reason)`` and ``log(ctx, level, text)``."""

    def __init__(self, name, namespace, bus, params, runner):
        self.name, self.namespace = name, namespace.strip('/')
        self.bus, self.params, self.runner = bus, params, runner
        self.read_private = set()
        self.shutdown_hooks = []
        self.publications = []   # resolved topic names this node publishes (for /rosout)
        self.subscriptions = []  # (resolved topic, msg_class, required)
        self.ended = False

    # -- parameters -----------------------------------------------------------------------
    def _lookup(self, resolved_name):
        return self.params.get(resolved_name)

    # -- topics and services --------------------------------------------------------------
    def publisher(self, topic, msg_class, latch=False, queue_size=10):
        t = self.bus.topic(self.resolve(topic))
        t.publishers.append(self.full_name)
        t.types.add(msg_class._type)
        if t.name not in self.publications:
            self.publications.append(t.name)
        return Publisher(self.bus, self, t, msg_class, latch)

    def _subscribe(self, topic, msg_class, callback, raw, required):
        t = self.bus.topic(self.resolve(topic))
        t.subs += ((self, msg_class, callback, raw, required),)
        self.subscriptions.append((t.name, msg_class, required))
        if t.latched is not None:
            # A latched message already delivered reaches a late subscriber as a new event.
            cls, data = t.latched
            sub = Topic(t.name)
            sub.subs = ((self, msg_class, callback, raw, required),)
            self.bus.scheduler.at(self.bus.scheduler.now, self.bus.deliver, sub, cls, data, False)

    def subscribe(self, topic, msg_class, callback, queue_size=10, required=True):
        self._subscribe(topic, msg_class, callback, False, required)

    def subscribe_raw(self, topic, msg_class, callback, queue_size=100, required=True):
        self._subscribe(topic, msg_class, callback, True, required)

    def service(self, name, srv_class, handler):
        self.bus.services[self.resolve(name)] = (self, srv_class, handler)

    def service_proxy(self, name, srv_class, timeout):
        resolved = self.resolve(name)
        bus = self.bus

        def call(*args):
            return bus.call(self, resolved, srv_class, args)
        return call

    # -- time -----------------------------------------------------------------------------
    def now(self):
        return self.bus.scheduler.now

    def timer(self, period, callback, oneshot=False):
        period = float(period)
        if not period > 0.0:
            raise ValueError('%s: timer period must be > 0, got %r' % (self.full_name, period))
        timer = Timer(self, period, callback, oneshot)
        timer.schedule()
        return timer

    # -- logging and life cycle -----------------------------------------------------------
    def _log(self, level, fmt, args):
        text = fmt % args if args else fmt
        self.runner.log(self, level, text, _caller())

    def loginfo(self, fmt, *args):
        self._log(INFO, fmt, args)

    def logwarn(self, fmt, *args):
        self._log(WARN, fmt, args)

    def logerr(self, fmt, *args):
        self._log(ERROR, fmt, args)

    def on_shutdown(self, callback):
        self.shutdown_hooks.append(callback)

    def shutdown(self, code=0, reason=''):
        self.runner.on_node_shutdown(self, code, reason)

    def run_shutdown_hooks(self):
        hooks, self.shutdown_hooks = self.shutdown_hooks, []
        self.bus.current = self
        for hook in hooks:
            hook()
        self.ended = True


_HERE = (os.path.abspath(__file__).rstrip('c'),)


def _caller():
    """(file, function, line) of the node code that logged, for rosgraph_msgs/Log."""
    frame = sys._getframe(2)
    while frame is not None:
        path = frame.f_code.co_filename
        if not (path.endswith('runtime.py') or path in _HERE or path.endswith('nodeutil.py')):
            return os.path.basename(path), frame.f_code.co_name, frame.f_lineno
        frame = frame.f_back
    return '', '', 0
