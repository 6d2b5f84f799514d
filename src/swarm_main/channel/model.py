"""The acoustic channel model behind globalsync (thesis 7.1, B.1.2). No ROS in here.

Every directed pair of agents (src, dst) is a full-duplex link with its own FIFO queue, an
intentional bottleneck as in the thesis:

* A message occupies its link for ``bits / bps`` seconds, where ``bps`` is the link's bit rate
  when the message starts transmitting. Messages queue behind each other: the next one starts
  when the link is free.
* It then arrives after the propagation delay ``distance / sound_speed`` (1500 m/s in water).
* Below ``min_dist`` the bandwidth is unlimited (thesis 8: "If two AUVs are closer than stated
  minimum distance then they have unlimited bandwidth towards each other"): a message takes no
  airtime, is never lost, and a queue drains at once; only the propagation delay remains. A
  transmission begun further away at a lower rate ends as soon as the pair is found inside
  (at the next send or advance), so nothing offered inside waits behind it.
* From ``min_dist`` to ``max_dist`` the bit rate falls linearly, ``max_bps * (max_dist - d) /
  (max_dist - min_dist)``: ``max_bps`` at ``min_dist``, 0 at ``max_dist``. The loss probability
  rises linearly from 0 at ``min_dist`` to ``max_loss`` at ``max_dist``.
* Messages start in queue order, but the arrivals need not keep it: a later message sent
  over a shorter distance (the pair closing in, or a transmission cut short inside
  ``min_dist``) can overtake one still on its way. ``fifo`` (globalsync's ``fifo_links``,
  default off = as above) keeps each link's arrivals in send order: ``arrival = max(arrival,
  previous arrival on that link)``.
* At or beyond ``max_dist`` nothing gets through: a message that starts there is dropped. Test 1
  (all limits infinite) is unlimited everywhere; Test 4 (``min_dist`` 0) has no unlimited zone.
* A link holds at most ``max_queue`` waiting messages (0 = unbounded). The thesis says only "a set
  of FIFO-queues" (7.1) and gives no bound, so what a full queue does is our choice,
  ``queue_discipline``:
  ``drop_newest`` (the default): a message offered to a full queue is dropped (drop-tail), so a
  saturated link keeps a bounded delay; ``drop_oldest``: the oldest waiting message is dropped to
  make room, as a ROS publisher queue does; ``per_topic``: one FIFO of ``max_queue`` per topic on
  each link (drop-tail within a topic), served round-robin over the topics, so one busy topic
  cannot starve the others of queue room or airtime. ``max_queue: 0`` is an unbounded FIFO
  under every discipline but ``per_topic``, where it leaves each topic's queue unbounded.
* Every drop is counted by cause: ``dropped_loss`` (the random loss draw), ``dropped_range``
  (at or beyond ``max_dist``, or no position known), ``dropped_queue`` (offered to a full
  queue), ``dropped_fault`` (the link was blocked by a fault, see ``Channel.blocked``);
  ``dropped_msgs`` is their sum.
* Loss draws come from one seeded generator per link, so the n-th message on a link meets the
  same draw in every run with the same seed, whatever the interleaving with other links.

Times are floats in seconds, passed in. Distances are evaluated when a message starts
transmitting (the model is exact for static distances; robots move a few cm per packet).
"""
import heapq
import math
import random
import zlib
from collections import deque

from swarm_runtime.params import ParamError, check

SOUND_SPEED = 1500.0  # m/s, speed of sound in sea water


class LinkModel(object):
    """Distance -> bit rate and loss probability, the thesis's linear model."""

    def __init__(self, min_dist, max_dist, max_bps, max_loss=0.0):
        self.min_dist = check('min_dist', min_dist, float, low=0.0, allow_inf=True)
        self.max_dist = check('max_dist', max_dist, float, low=0.0, allow_inf=True)
        self.max_bps = check('max_bps', max_bps, float, low=0.0, low_open=True, allow_inf=True)
        self.max_loss = check('max_loss', max_loss, float, low=0.0, high=1.0)
        if self.min_dist > self.max_dist:
            raise ParamError("parameter min_dist: invalid value %r (must be <= max_dist %r)"
                             % (min_dist, max_dist))

    def unlimited(self, distance):
        """Closer than min_dist: unlimited bandwidth, no loss (thesis 8)."""
        return distance < self.min_dist

    def in_range(self, distance):
        return distance < self.min_dist or distance < self.max_dist

    def _band_fraction(self, distance):
        """0 at min_dist, 1 at max_dist, linear between (only called inside the band)."""
        return (distance - self.min_dist) / (self.max_dist - self.min_dist)

    def bps(self, distance):
        if self.unlimited(distance):
            return math.inf
        if not self.in_range(distance):
            return 0.0
        return self.max_bps * (1.0 - self._band_fraction(distance))

    def loss(self, distance):
        if self.unlimited(distance):
            return 0.0
        if not self.in_range(distance):
            return 1.0
        return self.max_loss * self._band_fraction(distance)


class Delivery(object):
    """A message that reached its destination."""
    __slots__ = ('src', 'dst', 'topic', 'payload', 'nbytes', 'sent', 'arrival')

    def __init__(self, src, dst, topic, payload, nbytes, sent, arrival):
        self.src, self.dst, self.topic, self.payload = src, dst, topic, payload
        self.nbytes, self.sent, self.arrival = nbytes, sent, arrival

    def __repr__(self):
        return 'Delivery(%s->%s %s %dB sent=%.6f arrival=%.6f)' % (
            self.src, self.dst, self.topic, self.nbytes, self.sent, self.arrival)


class TopicStats(object):
    """Counters for one (link, topic); latency is arrival - send time of delivered messages."""
    __slots__ = ('offered_msgs', 'offered_bytes', 'delivered_msgs', 'delivered_bytes',
                 'dropped_msgs', 'dropped_bytes', 'dropped_loss', 'dropped_range', 'dropped_queue',
                 'dropped_fault',
                 # wire format (swarm_main.channel.wire): frames a receiver rejects on arrival
                 'dropped_bad_tag', 'dropped_unknown_sender', 'dropped_replay',
                 'dropped_sender_mismatch', 'dropped_undecodable',
                 'dropped_bad_origin', 'dropped_stale',   # origin authentication, fresh frames only
                 'queued', 'latency_sum', 'latency_max')

    def __init__(self):
        for name in self.__slots__:
            setattr(self, name, 0)
        self.latency_sum = 0.0
        self.latency_max = 0.0

    def drop(self, nbytes, cause):
        """Count one dropped message; cause is 'loss', 'range', 'queue' or 'fault', or a
        receiver's rejection (Channel.accept): 'bad_tag', 'unknown_sender', 'replay',
        'sender_mismatch', 'undecodable'."""
        self.dropped_msgs += 1
        self.dropped_bytes += nbytes
        name = 'dropped_' + cause
        setattr(self, name, getattr(self, name) + 1)

    def deliver(self, nbytes, latency):
        """Count one delivered message of ``nbytes`` that took ``latency`` sim s."""
        self.delivered_msgs += 1
        self.delivered_bytes += nbytes
        self.latency_sum += latency
        self.latency_max = max(self.latency_max, latency)

    @property
    def mean_latency(self):
        return self.latency_sum / self.delivered_msgs if self.delivered_msgs else 0.0


DISCIPLINES = ('drop_newest', 'drop_oldest', 'per_topic')


class _Fifo(object):
    """One FIFO of (sent, topic, payload, nbytes); ``offer`` returns the entry it dropped, if any."""
    __slots__ = ('items', 'bound', 'drop_oldest')

    def __init__(self, bound, drop_oldest=False):
        self.items, self.bound, self.drop_oldest = deque(), bound, drop_oldest

    def __len__(self):
        return len(self.items)

    def offer(self, entry):
        if self.bound and len(self.items) >= self.bound:
            if not self.drop_oldest:
                return entry
            dropped = self.items.popleft()
            self.items.append(entry)
            return dropped
        self.items.append(entry)
        return None

    def head(self):
        return self.items[0]

    def pop(self):
        return self.items.popleft()


class _TopicQueues(object):
    """A FIFO of ``bound`` per topic (drop-tail), served round-robin in the order topics first came."""
    __slots__ = ('queues', 'order', 'turn', 'bound', 'size')

    def __init__(self, bound):
        self.queues, self.order, self.turn, self.bound, self.size = {}, [], 0, bound, 0

    def __len__(self):
        return self.size

    def offer(self, entry):
        q = self.queues.get(entry[1])
        if q is None:
            q = self.queues[entry[1]] = deque()
            self.order.append(entry[1])
        if self.bound and len(q) >= self.bound:
            return entry
        q.append(entry)
        self.size += 1
        return None

    def _next(self):
        n = len(self.order)
        for k in range(n):
            i = (self.turn + k) % n
            if self.queues[self.order[i]]:
                return i
        raise IndexError('empty queue')

    def head(self):
        return self.queues[self.order[self._next()]][0]

    def pop(self):
        i = self._next()
        self.turn = (i + 1) % len(self.order)
        self.size -= 1
        return self.queues[self.order[i]].popleft()


def make_queue(discipline, bound):
    """A link's queue under ``discipline`` (DISCIPLINES) holding at most ``bound`` (0 = unbounded)."""
    if discipline == 'per_topic':
        return _TopicQueues(bound)
    return _Fifo(bound, drop_oldest=discipline == 'drop_oldest')


class _Link(object):
    __slots__ = ('src', 'dst', 'index', 'queue', 'busy_until', 'rng', 'current', 'wake', 'topics',
                 'last_arrival', 'prev_arrival')

    def __init__(self, src, dst, index, rng, queue):
        self.src, self.dst, self.index = src, dst, index   # index: position in Channel.links
        self.queue = queue     # (sent, topic, payload, nbytes) entries, see make_queue
        self.busy_until = -math.inf
        self.rng = rng
        self.current = None    # (heap seq, Delivery) of the message on the air, if it will arrive
        self.wake = None       # when the queue's head can start (its entry in Channel._wake)
        self.topics = {}       # topic -> TopicStats (the same objects as in Channel.stats)
        # fifo: arrival of the newest message put on the air, and of the one before it
        self.last_arrival = self.prev_arrival = -math.inf


class Channel(object):
    """FIFO links between agents. Call send() when a message is offered and advance(now) often;
    advance returns the deliveries due by `now`, in arrival order.

    Event-driven: advance() touches only the links that have something to do, not
    all N^2 of them: those whose queue's head can start by `now` (a heap of wake-up times), and,
    when the model has an unlimited zone (min_dist > 0), those with a transmission on the air,
    which a pair coming inside min_dist cuts short. Due links are served in the order of
    ``links`` (the order a scan of every link had), so the deliveries, drops, times and random
    draws are exactly those of the scan: the heap sequence numbers that break ties between equal
    arrival times are taken in the same order.
    """

    def __init__(self, agents, model, distance, seed=0, sound_speed=SOUND_SPEED, max_queue=0,
                 blocked=None, extra_loss=None, accept=None, queue_discipline='drop_newest', fifo=False):
        """agents: names; model: LinkModel; distance(a, b) -> metres, called at transmit start;
        max_queue: waiting messages per link, 0 = unbounded; queue_discipline: what a full queue
        does (DISCIPLINES, module docstring); blocked(src, dst, t) -> bool, a
        fault (blackout, lost vehicle): a message offered, starting or arriving while its link
        is blocked is dropped with cause 'fault'. None = nothing is ever blocked.
        extra_loss(src, dst, t) -> probability, a fault's extra loss at transmit start, drawn
        with the message's own loss draw (so the draws stay aligned): counted 'fault'.
        fifo: no message arrives before one sent earlier on its link (arrival = max(arrival, the
        previous arrival on that link)); False = the thesis's channel, where a message sent as
        the pair closes in can overtake one still propagating."""
        self.fifo = check('fifo', fifo, bool)
        self.blocked = blocked
        self.extra_loss = extra_loss
        # accept(delivery) -> '' or a drop cause: the receiver's check of a frame on arrival
        # (authentication and decoding); it may replace delivery.payload.
        self.accept = accept
        self.max_queue = check('max_queue', max_queue, int, low=0)
        self.queue_discipline = check('queue_discipline', queue_discipline, str, choices=DISCIPLINES)
        # each link's queue is a _Fifo, so an empty one can be skipped (per_topic's turn moves on pop)
        self._fifo_queues = self.queue_discipline != 'per_topic'
        if len(set(agents)) != len(agents):
            raise ParamError("parameter agents: invalid value %r (duplicate names)" % (agents,))
        self.agents = list(agents)
        self._agent_set = set(self.agents)
        self.model = model
        self.distance = distance
        self.sound_speed = sound_speed
        self.links = {}
        self._targets = {}       # src -> its links, in the order of agents (a broadcast's order)
        for src in self.agents:
            for dst in self.agents:
                if src != dst:
                    # crc32, not hash(): str hashes change between processes.
                    link_seed = zlib.crc32(('%d/%s/%s' % (seed, src, dst)).encode())
                    link = _Link(src, dst, len(self.links), random.Random(link_seed),
                                 make_queue(self.queue_discipline, self.max_queue))
                    self.links[(src, dst)] = link
                    self._targets.setdefault(src, []).append(link)
        self._link_list = list(self.links.values())
        self.stats = {}          # (src, dst, topic) -> TopicStats
        self._in_flight = []     # heap of (arrival, seq, Delivery)
        self._cancelled = set()  # heap seqs superseded by an earlier arrival (see _cut_short)
        self._seq = 0
        self._wake = []          # heap of (time, link index): a queue's head can start then
        # Only a model with an unlimited zone (min_dist > 0) can cut a transmission short; then
        # the links on the air are watched at every advance, as the scan did.
        self._cuts = model.min_dist > 0.0
        self._busy = set()       # link indexes with a transmission on the air (only if _cuts)

    def _stats(self, link, topic):
        s = link.topics.get(topic)
        if s is None:
            s = link.topics[topic] = self.stats[(link.src, link.dst, topic)] = TopicStats()
        return s

    def send(self, src, topic, payload, nbytes, now, dst=None):
        """Offer a message from `src` to every other agent (or only to `dst`)."""
        if src not in self._agent_set:
            raise KeyError(src)
        targets = self._targets.get(src, ()) if dst is None else [self.links[(src, dst)]]
        blocked = self.blocked
        fifo = self._fifo_queues
        for link in targets:
            # Start what can start first, so the queue bound sees the queue as it is now
            # (inside min_dist it is empty: the link drains at once).
            idle = link.busy_until <= now and not link.queue
            if not idle:
                self._service(link, now)
            s = self._stats(link, topic)
            s.offered_msgs += 1
            s.offered_bytes += nbytes
            if blocked is not None and blocked(src, link.dst, now):
                s.drop(nbytes, 'fault')
                continue
            if idle and fifo:
                # An idle link with an empty FIFO starts the message now: what queueing it and
                # serving the queue does, without the queue (the same draw, drops and times).
                self._transmit(link, s, self.distance(src, link.dst), now, now, topic, payload, nbytes)
                self._book(link, now)
                continue
            entry = (now, topic, payload, nbytes)
            dropped = link.queue.offer(entry)
            if dropped is entry:
                s.drop(nbytes, 'queue')
                continue
            if dropped is not None:   # an older message made room for this one
                old = self._stats(link, dropped[1])
                old.drop(dropped[3], 'queue')
                old.queued -= 1
            s.queued += 1
            self._service(link, now)

    def _due_links(self, now):
        """Indexes of the links a scan of every link would find something to do on at `now`."""
        wake, links = self._wake, self._link_list
        due = set()
        while wake and wake[0][0] <= now:
            t, i = heapq.heappop(wake)
            link = links[i]
            if link.wake == t:       # else a stale entry: the head's time changed since
                link.wake = None
                due.add(i)
        if self._busy:
            busy, self._busy = self._busy, set()
            due.update(i for i in busy if links[i].busy_until > now)
        return sorted(due)

    def _service(self, link, now):
        """Start every queued message of one link that can start by `now`."""
        if not link.queue and link.busy_until <= now:
            return
        src, dst = link.src, link.dst
        dist = None     # measured when needed: a cut needs a transmission on the air
        if self._cuts and link.busy_until > now:
            dist = self.distance(src, dst)
            if math.isfinite(dist) and self.model.unlimited(dist):
                self._cut_short(link, dist, now)
        while link.queue:
            sent, topic, payload, nbytes = link.queue.head()
            start = max(sent, link.busy_until)
            if start > now:
                break
            if dist is None:
                dist = self.distance(src, dst)
            link.queue.pop()
            s = self._stats(link, topic)
            s.queued -= 1
            self._transmit(link, s, dist, start, sent, topic, payload, nbytes)
        self._book(link, now)

    def _book(self, link, now):
        """Book the link's next event: its head's start, and its airtime if it can be cut short."""
        if link.queue:
            t = max(link.queue.head()[0], link.busy_until)
            if t != link.wake:
                link.wake = t
                heapq.heappush(self._wake, (t, link.index))
        else:
            link.wake = None
        if self._cuts and link.busy_until > now:
            self._busy.add(link.index)

    def _transmit(self, link, s, dist, start, sent, topic, payload, nbytes):
        """Put one message on the air at ``start`` (or drop it: fault, range, loss)."""
        src, dst = link.src, link.dst
        # Unknown position (no odometry yet) counts as out of range.
        bps = self.model.bps(dist) if math.isfinite(dist) else 0.0
        # The draw is taken for every message, so the sequence per link stays aligned.
        draw = link.rng.random()
        if self.blocked is not None and self.blocked(src, dst, start):
            s.drop(nbytes, 'fault')
            return
        if bps <= 0.0:
            s.drop(nbytes, 'range')
            return
        tx = 0.0 if math.isinf(bps) else nbytes * 8.0 / bps
        link.busy_until = start + tx
        loss = self.model.loss(dist)
        if draw < loss:
            link.current = None
            s.drop(nbytes, 'loss')
            return
        if self.extra_loss is not None and draw < loss + (1.0 - loss) * self.extra_loss(src, dst, start):
            link.current = None
            s.drop(nbytes, 'fault')
            return
        arrival = start + tx + dist / self.sound_speed
        if self.fifo:
            arrival = max(arrival, link.last_arrival)
            link.prev_arrival, link.last_arrival = link.last_arrival, arrival
        self._seq += 1
        delivery = Delivery(src, dst, topic, payload, nbytes, sent, arrival)
        heapq.heappush(self._in_flight, (arrival, self._seq, delivery))
        link.current = (self._seq, delivery)

    def _cut_short(self, link, dist, now):
        """The link is inside min_dist now: unlimited from here on, so a transmission begun at a
        lower rate further away ends now, and the message on the air arrives after the
        propagation delay only (if that is earlier than planned)."""
        if link.busy_until <= now:
            return
        link.busy_until = now
        if link.current is None:
            return
        seq, delivery = link.current
        arrival = now + dist / self.sound_speed
        if self.fifo:   # the message on the air is the link's newest: only its predecessor bounds it
            arrival = max(arrival, link.prev_arrival)
        if arrival < delivery.arrival:
            if self.fifo:
                link.last_arrival = arrival
            self._cancelled.add(seq)
            delivery.arrival = arrival
            self._seq += 1
            heapq.heappush(self._in_flight, (arrival, self._seq, delivery))
            link.current = (self._seq, delivery)

    def advance(self, now):
        """Start what can start by `now` and return every delivery with arrival <= now."""
        links = self._link_list
        for i in self._due_links(now):
            self._service(links[i], now)
        out = []
        while self._in_flight and self._in_flight[0][0] <= now:
            _, seq, d = heapq.heappop(self._in_flight)
            if seq in self._cancelled:
                self._cancelled.discard(seq)
                continue
            link = self.links[(d.src, d.dst)]
            if self.blocked is not None and self.blocked(d.src, d.dst, d.arrival):
                self._stats(link, d.topic).drop(d.nbytes, 'fault')
                continue
            s = self._stats(link, d.topic)
            cause = self.accept(d) if self.accept is not None else ''
            if cause:
                s.drop(d.nbytes, cause)
                continue
            s.deliver(d.nbytes, d.arrival - d.sent)
            out.append(d)
        return out

    def next_event(self):
        """Earliest future time at which something happens, or None (for efficient timers)."""
        while self._in_flight and self._in_flight[0][1] in self._cancelled:
            self._cancelled.discard(heapq.heappop(self._in_flight)[1])
        wake, links = self._wake, self._link_list
        while wake and links[wake[0][1]].wake != wake[0][0]:
            heapq.heappop(wake)
        times = [a for a, _, _ in self._in_flight[:1]] + [t for t, _ in wake[:1]]
        return min(times) if times else None

    def queue_length(self, src, dst):
        return len(self.links[(src, dst)].queue)
