"""A field-grade acoustic modem channel, an option beside the thesis's linear channel (model.py).
No ROS in here; times are floats in seconds, passed in. docs/modem.md describes the model.

Four parts, each its own class:

* ``RateTable`` / ``Rate``: per modem rate its frames, frame size, packet time, acquisition time
  and two ranges: where frame errors begin and where every frame is lost (linear between). The
  ranges come from a simple sonar equation (``Sonar``) and each rate's SNR cliff, or are given.
* ``Transmitter``: one per agent, the modem bridge of a vehicle. ONE transmit queue over all
  its out/ topics, served by priority (lower first) and, within a priority, newest or oldest
  first; a time to live per topic. A packet carries whole records (compact-codec frames) up
  to its capacity (frames x frame size); a record may span frames of one packet, never two
  packets. A record that does not fit waits (for a later packet, maybe at another rate) or
  expires. The rate is fixed, or ``auto``: the highest rate whose clean range covers the
  farthest agent heard in the last cycle. MAC (``Tdma``, ``Aloha``): when a packet may start.
* ``Medium``: the water. A packet reaches each other agent after distance / 1500 m/s; a node
  that transmits hears nothing (half duplex); two packets overlapping in time at a receiver are
  both lost there (collision), and only there; frames are lost by range (rate table); faults
  (lost robots, blackouts, extra loss) block or drop packets.
* ``ModemChannel``: the facade globalsync drives as it drives ``model.Channel`` (send, advance,
  next_event, stats, model.bps).

Drops are counted per link (src, dst) and topic by cause: ttl, collision, half_duplex, range,
frame_error, queue, fault (and the receiver's wire rejections, as in model.py).
"""
import heapq
import math
import random
import zlib

from swarm_main.channel.model import SOUND_SPEED, Delivery, TopicStats
from swarm_runtime.params import ParamError, check

CAUSES = ('ttl', 'collision', 'half_duplex', 'range', 'frame_error', 'queue', 'fault')
MACS = ('tdma', 'aloha')
ORDERS = ('newest', 'oldest')


def _bad(key, text):
    return ParamError('parameter %s: %s' % (key, text))


class ModemTopicStats(TopicStats):
    """TopicStats with the modem's own drop causes."""
    __slots__ = ('dropped_ttl', 'dropped_collision', 'dropped_half_duplex', 'dropped_frame_error')

    def __init__(self):
        for name in TopicStats.__slots__ + ModemTopicStats.__slots__:
            setattr(self, name, 0)
        self.latency_sum = self.latency_max = 0.0


# -- rates and ranges ---------------------------------------------------------------------------

def thorp_db_per_km(f_khz):
    """Thorp's absorption (dB/km) at f kHz (Urick, Principles of Underwater Sound, 3rd ed., 5.5)."""
    f2 = f_khz * f_khz
    return 0.11 * f2 / (1.0 + f2) + 44.0 * f2 / (4100.0 + f2) + 2.75e-4 * f2 + 0.003


class Sonar(object):
    """SNR(r) = SL - (k log10 r + alpha(f) r) - (NL + 10 log10 B), r in m (passive sonar equation,
    no directivity or processing gain): source level SL (dB re 1 uPa at 1 m), spreading k (15:
    between cylindrical 10 and spherical 20), Thorp absorption alpha at the band centre, noise
    spectrum level NL (dB re 1 uPa^2/Hz) over bandwidth B (Hz)."""

    def __init__(self, source_level, noise_level, bandwidth, frequency_khz, spreading=15.0):
        self.source_level = check('~modem/sonar/source_level', source_level)
        self.noise_level = check('~modem/sonar/noise_level', noise_level)
        self.bandwidth = check('~modem/sonar/bandwidth', bandwidth, low=0.0, low_open=True)
        self.frequency_khz = check('~modem/sonar/frequency_khz', frequency_khz, low=0.0, low_open=True)
        self.spreading = check('~modem/sonar/spreading', spreading, low=0.0, low_open=True)
        self.alpha = thorp_db_per_km(self.frequency_khz) / 1000.0   # dB/m

    def snr(self, r):
        r = max(r, 1.0)
        return (self.source_level - self.spreading * math.log10(r) - self.alpha * r
                - self.noise_level - 10.0 * math.log10(self.bandwidth))

    def range_for(self, snr):
        """The distance (m) at which SNR falls to ``snr`` (SNR falls monotonically beyond 1 m)."""
        if self.snr(1.0) <= snr:
            return 1.0
        lo, hi = 1.0, 2.0
        while self.snr(hi) > snr:
            lo, hi = hi, hi * 2.0
        for _ in range(100):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if self.snr(mid) > snr else (lo, mid)
        return 0.5 * (lo + hi)


class Rate(object):
    __slots__ = ('number', 'frames', 'frame_bytes', 'packet_time', 'acquisition', 'range_begin', 'range_lost')

    def __init__(self, number, frames, frame_bytes, packet_time, acquisition, range_begin, range_lost):
        self.number, self.frames, self.frame_bytes = number, frames, frame_bytes
        self.packet_time, self.acquisition = packet_time, acquisition
        self.range_begin, self.range_lost = range_begin, range_lost

    @property
    def capacity(self):
        return self.frames * self.frame_bytes

    @property
    def duration(self):
        """Airtime of one packet: acquisition (probe, pause) and the packet."""
        return self.acquisition + self.packet_time

    @property
    def bps(self):
        return self.capacity * 8.0 / self.packet_time

    def frame_loss(self, d):
        """Probability that one frame is lost at distance d: 0 up to range_begin, 1 from range_lost."""
        if d < self.range_begin:
            return 0.0
        if d >= self.range_lost:
            return 1.0
        return (d - self.range_begin) / (self.range_lost - self.range_begin)


class RateTable(object):
    def __init__(self, rates):
        self.rates = {r.number: r for r in rates}
        # most robust first: the one that reaches farthest without frame errors
        self.by_range = sorted(rates, key=lambda r: (-r.range_begin, r.number))

    def __getitem__(self, number):
        return self.rates[number]

    def __contains__(self, number):
        return number in self.rates

    def best_for(self, distance):
        """The highest-rate (most bits per second) rate whose clean range covers ``distance``, or
        the most robust rate if none does."""
        fits = [r for r in self.rates.values() if r.range_begin > distance]
        if not fits:
            return self.by_range[0]
        return max(fits, key=lambda r: (r.bps, -r.number))

    @classmethod
    def from_config(cls, rates, sonar):
        if not isinstance(rates, list) or not rates:
            raise _bad('~modem/rates', 'invalid value %r (expected a non-empty list of rates)' % (rates,))
        out, seen = [], set()
        for i, e in enumerate(rates):
            key = '~modem/rates[%d]' % i
            if not isinstance(e, dict):
                raise _bad(key, 'invalid value %r (expected a mapping)' % (e,))
            number = check(key + '/rate', e.get('rate'), kind=int, low=0)
            if number in seen:
                raise _bad(key + '/rate', 'rate %d given twice' % number)
            seen.add(number)
            frames = check(key + '/frames', e.get('frames'), kind=int, low=1)
            frame_bytes = check(key + '/frame_bytes', e.get('frame_bytes'), kind=int, low=1)
            packet_time = check(key + '/packet_time', e.get('packet_time'), low=0.0, low_open=True)
            acquisition = check(key + '/acquisition', e.get('acquisition', 0.0), low=0.0)
            if 'range_begin' in e or 'range_lost' in e:
                begin = check(key + '/range_begin', e.get('range_begin'), low=0.0, allow_inf=True)
                lost = check(key + '/range_lost', e.get('range_lost'), low=0.0, allow_inf=True)
            else:
                if sonar is None:
                    raise _bad(key, 'needs range_begin and range_lost, or snr_begin and snr_lost with modem/sonar')
                snr_begin = check(key + '/snr_begin', e.get('snr_begin'))
                snr_lost = check(key + '/snr_lost', e.get('snr_lost'))
                if snr_lost > snr_begin:
                    raise _bad(key + '/snr_lost', 'invalid value %r (must be <= snr_begin %r)' % (snr_lost, snr_begin))
                begin, lost = sonar.range_for(snr_begin), sonar.range_for(snr_lost)
            if lost < begin:
                raise _bad(key + '/range_lost', 'invalid value %r (must be >= range_begin %r)' % (lost, begin))
            out.append(Rate(number, frames, frame_bytes, packet_time, acquisition, begin, lost))
        return cls(out)


# -- medium access ------------------------------------------------------------------------------

class Tdma(object):
    """Slots of ``slot`` s in ``order``, one cycle = slot x len(order). A node starts a packet
    only inside its own slot and only if the packet ends before the slot's guard."""
    kind = 'tdma'

    def __init__(self, slot, guard, order):
        self.slot, self.guard, self.order = slot, guard, list(order)
        self.cycle = slot * len(self.order)
        self.index = {a: i for i, a in enumerate(self.order)}
        self.members = set(self.order)

    def slot_of(self, agent, t):
        """(start, end) of the agent's slot that contains t or comes next after t."""
        k = self.index[agent]
        base = math.floor(t / self.cycle) * self.cycle + k * self.slot
        if t >= base + self.slot:
            base += self.cycle
        return base, base + self.slot

    def first_start(self, agent, t, duration):
        start, end = self.slot_of(agent, t)
        t = max(t, start)
        if t + duration <= end - self.guard:
            return t
        return self.slot_of(agent, end)[0]

    def after_failure(self, agent, t):
        """Where to look again when nothing could be packed at t: the next slot."""
        return self.slot_of(agent, self.slot_of(agent, t)[1])[0]


class Aloha(object):
    """Random access: a node may start a packet at the instants of its own Poisson process of
    mean interval ``mean_interval`` (seeded per agent), whatever the others do."""
    kind = 'aloha'

    def __init__(self, mean_interval, seed, agents):
        self.mean_interval = mean_interval
        self.cycle = mean_interval * len(agents)   # the window of "heard in the last cycle"
        self.rngs = {a: random.Random(zlib.crc32(('%d/aloha/%s' % (seed, a)).encode())) for a in agents}
        self.next = {a: self.rngs[a].expovariate(1.0 / mean_interval) for a in agents}
        self.members = set(agents)

    def first_start(self, agent, t, duration):
        while self.next[agent] < t:
            self.next[agent] += self.rngs[agent].expovariate(1.0 / self.mean_interval)
        return self.next[agent]

    def after_failure(self, agent, t):
        self.first_start(agent, t, 0.0)
        self.next[agent] += self.rngs[agent].expovariate(1.0 / self.mean_interval)
        return self.next[agent]


# -- transmitter --------------------------------------------------------------------------------

class Policy(object):
    __slots__ = ('priority', 'ttl', 'newest_first')

    def __init__(self, priority, ttl, newest_first):
        self.priority, self.ttl, self.newest_first = priority, ttl, newest_first


class Record(object):
    """One compact-codec frame (a message) waiting in a transmit queue."""
    __slots__ = ('topic', 'payload', 'nbytes', 'cost', 'sent', 'expires', 'dst', 'key', 'seq')

    def __init__(self, topic, payload, nbytes, cost, sent, expires, dst, key, seq):
        self.topic, self.payload, self.nbytes, self.cost = topic, payload, nbytes, cost
        self.sent, self.expires, self.dst, self.key, self.seq = sent, expires, dst, key, seq


class Packet(object):
    """Records packed into the frames of one rate; ``spans[i]`` = (first, last) frame of record i."""
    __slots__ = ('src', 'start', 'end', 'rate', 'records', 'spans', 'used', 'capacity', 'frames_used', 'seq')

    def __init__(self, src, start, rate, records, spans, used, capacity, overhead):
        self.src, self.start, self.rate = src, start, rate
        self.end = start + rate.duration
        self.records, self.spans, self.used, self.capacity = records, spans, used, capacity
        self.frames_used = max(1, int(math.ceil((used + overhead) / float(rate.frame_bytes))))
        self.seq = 0


class Transmitter(object):
    """One agent's modem bridge: its transmit queue, rate choice and MAC.

    ``policies``: {queue class: Policy}; a record's class is its topic, or ``state_relayed`` for a
    relayed state (a state message about another agent). ``overhead``: bytes charged once per
    packet (authentication, see docs/modem.md) and not per record."""

    def __init__(self, agent, policies, table, rate, mac, queue_bound, overhead=0):
        self.agent, self.policies, self.table, self.rate = agent, policies, table, rate
        self.mac, self.queue_bound, self.overhead = mac, queue_bound, overhead
        self.queue = []
        self.free_at = -math.inf     # end of this node's packet on the air
        self.cursor = -math.inf      # no packet starts before this (after a failed packing)
        self.heard = {}              # agent -> (time, distance) of its last packet heard
        self.seq = 0
        self.packets = 0

    def policy(self, key):
        p = self.policies.get(key)
        if p is None:
            p = self.policies.get(key.split('_')[0]) if key.endswith('_relayed') else None
        if p is None:
            p = self.policies['default']
        return p

    def offer(self, topic, payload, nbytes, now, dst=None, key=None):
        """Queue a record; returns (the record, the records dropped to make room: cause queue),
        the new one itself if it is the one that would be served last, or if it fits no packet."""
        key = key or topic
        p = self.policy(key)
        cost = nbytes - self.overhead
        self.seq += 1
        rec = Record(topic, payload, nbytes, cost, now, now + p.ttl, dst, key, self.seq)
        if cost > self.max_capacity():
            return rec, [rec]
        self.queue.append(rec)
        self.cursor = min(self.cursor, now)   # a new record may go in the slot a failed try left
        dropped = []
        if self.queue_bound and len(self.queue) > self.queue_bound:
            # the queue stays in offer order (its head is the oldest): take out the last served
            last = max(range(len(self.queue)), key=lambda i: self._order(self.queue[i]))
            dropped.append(self.queue.pop(last))
        return rec, dropped

    def max_capacity(self):
        rates = [self.table[self.rate]] if self.rate != 'auto' else list(self.table.rates.values())
        return max(r.capacity for r in rates) - self.overhead

    def _order(self, rec):
        p = self.policy(rec.key)
        return (p.priority, -rec.sent if p.newest_first else rec.sent, -rec.seq if p.newest_first else rec.seq)

    def expire(self, t):
        """Remove and return the records whose time to live ended before t."""
        gone = [r for r in self.queue if r.expires < t]
        if gone:
            self.queue = [r for r in self.queue if r.expires >= t]
        return gone

    def choose_rate(self, t):
        if self.rate != 'auto':
            return self.table[self.rate]
        window = self.mac.cycle
        heard = [d for (th, d) in self.heard.values() if t - th <= window]
        return self.table.best_for(max(heard)) if heard else self.table.by_range[0]

    def next_start(self):
        """When this node's next packet may start (it may still find nothing to send), or None."""
        if not self.queue:
            return None
        t = max(self.free_at, self.cursor, self.queue[0].sent)   # offer order: the oldest first
        return self.mac.first_start(self.agent, t, self.choose_rate(t).duration)

    def build(self, t):
        """The packet that starts at t, or None (then the next try is the MAC's next chance)."""
        rate = self.choose_rate(t)
        capacity = rate.capacity - self.overhead
        used, chosen, spans = 0, [], []
        waiting = sorted((r for r in self.queue if r.sent <= t), key=self._order)
        for rec in waiting:
            if used + rec.cost <= capacity:
                # frames are counted over the whole packet, the per-packet overhead first
                first = (self.overhead + used) // rate.frame_bytes
                used += rec.cost
                last = (self.overhead + used - 1) // rate.frame_bytes
                chosen.append(rec)
                spans.append((first, max(first, last)))
        if not chosen:
            self.cursor = self.mac.after_failure(self.agent, t)
            return None
        ids = set(id(r) for r in chosen)
        self.queue = [r for r in self.queue if id(r) not in ids]
        packet = Packet(self.agent, t, rate, chosen, spans, used, capacity, self.overhead)
        self.free_at = packet.end
        self.cursor = packet.end
        self.packets += 1
        return packet


# -- medium -------------------------------------------------------------------------------------

class Reception(object):
    __slots__ = ('packet', 'dst', 'start', 'end', 'distance', 'seq')

    def __init__(self, packet, dst, start, end, distance, seq):
        self.packet, self.dst, self.start, self.end, self.distance, self.seq = packet, dst, start, end, distance, seq


class Medium(object):
    """Packets in the water. ``transmit(packet)`` at its start; ``resolve(until)`` returns, in
    order of their end, (reception, cause, lost frames) for every reception that ended by
    ``until``: cause '' = heard (lost frames: the set of frame indexes lost to errors), else the
    cause of the whole packet's loss at that receiver. A reception is decided when it ends: every
    packet that could overlap it has started by then."""

    def __init__(self, agents, distance, seed=0, sound_speed=SOUND_SPEED, blocked=None, extra_loss=None):
        self.agents = list(agents)
        self.distance, self.sound_speed = distance, sound_speed
        self.blocked, self.extra_loss = blocked, extra_loss
        self.rngs = {(s, d): random.Random(zlib.crc32(('%d/modem/%s/%s' % (seed, s, d)).encode()))
                     for s in self.agents for d in self.agents if s != d}
        self.pending = []        # heap of (end, seq, Reception)
        self.heard_at = {a: [] for a in self.agents}   # receptions in range at a (collisions)
        self.sending = {a: [] for a in self.agents}    # (start, end) of a's own packets (half duplex)
        self.seq = 0
        self.horizon = 0.0       # longest reception so far: older intervals cannot overlap

    def transmit(self, packet):
        src = packet.src
        self.sending[src].append((packet.start, packet.end))
        for dst in self.agents:
            if dst == src:
                continue
            d = self.distance(src, dst)
            delay = d / self.sound_speed if math.isfinite(d) else 0.0
            self.seq += 1
            r = Reception(packet, dst, packet.start + delay, packet.end + delay, d, self.seq)
            self.horizon = max(self.horizon, r.end - r.start + delay)
            heapq.heappush(self.pending, (r.end, r.seq, r))
            # a packet beyond its all-frames-lost range is below the noise: no interference
            if math.isfinite(d) and d < packet.rate.range_lost:
                self.heard_at[dst].append(r)

    def next_end(self):
        return self.pending[0][0] if self.pending else None

    def resolve(self, until):
        out = []
        while self.pending and self.pending[0][0] <= until:
            _, _, r = heapq.heappop(self.pending)
            out.append(self._decide(r))
        return out

    def _prune(self, t):
        old = t - self.horizon - 1.0
        for a in self.agents:
            if self.heard_at[a] and self.heard_at[a][0].end < old:
                self.heard_at[a] = [x for x in self.heard_at[a] if x.end >= old]
            if self.sending[a] and self.sending[a][0][1] < old:
                self.sending[a] = [x for x in self.sending[a] if x[1] >= old]

    def _decide(self, r):
        p, dst, src = r.packet, r.dst, r.packet.src
        rng = self.rngs[(src, dst)]
        # every reception draws as many numbers (one per frame, one for a fault's loss), so a
        # link's draws stay aligned whatever the outcome
        draws = [rng.random() for _ in range(p.frames_used)]
        fault_draw = rng.random()
        self._prune(r.end)
        if self.blocked is not None and (self.blocked(src, dst, p.start) or self.blocked(src, dst, r.end)):
            return r, 'fault', None
        if not math.isfinite(r.distance) or r.distance >= p.rate.range_lost:
            return r, 'range', None
        if any(s < r.end and r.start < e for s, e in self.sending[dst]):
            return r, 'half_duplex', None
        # one source's packets arrive in order; a moving source's next packet may overlap its
        # last by microseconds (the delay changed), which is no collision
        if any(o.packet.src != src and o.start < r.end and r.start < o.end for o in self.heard_at[dst]):
            return r, 'collision', None
        if self.extra_loss is not None and fault_draw < self.extra_loss(src, dst, p.start):
            return r, 'fault', None
        q = p.rate.frame_loss(r.distance)
        lost = set(i for i, x in enumerate(draws) if x < q)
        return r, '', lost


# -- the facade ---------------------------------------------------------------------------------

class LinkCounters(object):
    __slots__ = ('packets', 'packets_heard', 'frames', 'frames_lost', 'bytes_used', 'bytes_capacity')

    def __init__(self):
        for name in self.__slots__:
            setattr(self, name, 0)


class RateModel(object):
    """``bps(distance)`` for /channel/stats and diagnostics: the bit rate a packet over that
    distance gets (auto: the rate chosen for it), 0 where all frames are lost."""

    def __init__(self, table, rate):
        self.table, self.rate = table, rate
        self.min_dist = 0.0   # no unlimited zone

    def bps(self, distance):
        if not math.isfinite(distance):
            return 0.0
        r = self.table[self.rate] if self.rate != 'auto' else self.table.best_for(distance)
        return r.bps if distance < r.range_lost else 0.0


class ModemConfig(object):
    """The ``modem`` mapping of a channel file, checked; every error names its key."""

    def __init__(self, cfg, roster, seed=0):
        if not isinstance(cfg, dict):
            raise _bad('~modem', 'invalid value %r (expected a mapping)' % (cfg,))
        sonar = cfg.get('sonar')
        if sonar is not None:
            if not isinstance(sonar, dict):
                raise _bad('~modem/sonar', 'invalid value %r (expected a mapping)' % (sonar,))
            sonar = Sonar(sonar.get('source_level'), sonar.get('noise_level'), sonar.get('bandwidth'),
                          sonar.get('frequency_khz'), sonar.get('spreading', 15.0))
        self.sonar = sonar
        self.table = RateTable.from_config(cfg.get('rates'), sonar)
        rate = cfg.get('rate', 'auto')
        if rate != 'auto':
            if isinstance(rate, bool) or not isinstance(rate, int) or rate not in self.table:
                raise _bad('~modem/rate', 'unknown rate %r (the rate table has %s, or auto)'
                           % (rate, ', '.join(str(n) for n in sorted(self.table.rates))))
        self.rate = rate
        used = list(self.table.rates.values()) if rate == 'auto' else [self.table[rate]]
        longest = max(r.duration for r in used)
        self.queue = check('~modem/queue', cfg.get('queue'), kind=int, low=0)
        mac = check('~modem/mac', cfg.get('mac'), kind=str, choices=MACS)
        if mac == 'tdma':
            t = cfg.get('tdma')
            if not isinstance(t, dict):
                raise _bad('~modem/tdma', 'invalid value %r (expected a mapping: slot, guard, order)' % (t,))
            slot = check('~modem/tdma/slot', t.get('slot'), low=0.0, low_open=True)
            guard = check('~modem/tdma/guard', t.get('guard'), low=0.0)
            if slot <= longest + guard:
                raise _bad('~modem/tdma/slot', 'invalid value %r (must be > packet %.3f s + guard %r s)'
                           % (slot, longest, guard))
            order = t.get('order') or list(roster)
            if not isinstance(order, list):
                raise _bad('~modem/tdma/order', 'invalid value %r (expected a list of agents)' % (order,))
            repeated = sorted(set(a for a in order if order.count(a) > 1))
            missing = [a for a in roster if a not in order]
            unknown = [a for a in order if a not in roster]
            if repeated or missing or unknown:
                raise _bad('~modem/tdma/order', 'invalid value %r (%s)' % (order, '; '.join(
                    text for text in ('repeats ' + ', '.join(repeated) if repeated else '',
                                      'misses ' + ', '.join(missing) if missing else '',
                                      'not in the roster: ' + ', '.join(unknown) if unknown else '') if text)))
            self.mac = Tdma(slot, guard, order)
        else:
            a = cfg.get('aloha')
            if not isinstance(a, dict):
                raise _bad('~modem/aloha', 'invalid value %r (expected a mapping: mean_interval)' % (a,))
            mean = check('~modem/aloha/mean_interval', a.get('mean_interval'), low=0.0, low_open=True)
            self.mac = Aloha(mean, seed, list(roster))
        topics = cfg.get('topics')
        if not isinstance(topics, dict) or 'default' not in topics:
            raise _bad('~modem/topics', 'invalid value %r (expected a mapping topic -> priority, ttl, '
                       'order, with a default entry)' % (topics,))
        self.policies = {}
        for name, e in sorted(topics.items()):
            key = '~modem/topics/%s' % name
            if not isinstance(e, dict):
                raise _bad(key, 'invalid value %r (expected a mapping: priority, ttl, order)' % (e,))
            ttl = check(key + '/ttl', e.get('ttl'), allow_inf=True)
            if ttl < 0:
                raise _bad(key + '/ttl', 'invalid value %r (a time to live must be >= 0)' % (e.get('ttl'),))
            self.policies[name] = Policy(check(key + '/priority', e.get('priority'), kind=int),
                                         ttl, check(key + '/order', e.get('order', 'oldest'), kind=str,
                                                    choices=ORDERS) == 'newest')


class ModemChannel(object):
    """The modem channel behind globalsync: ``send`` a message when it is offered, ``advance(now)``
    often (returns the deliveries due by now, in arrival order), ``next_event()``, ``stats``
    ({(src, dst, topic): ModemTopicStats}), ``links`` ({(src, dst): LinkCounters}), ``model.bps``.

    ``config``: a ModemConfig; ``agents``: the channel's agents (the roster, and the intruder of
    an adversary scenario, which gets random access at the slot length); ``overhead``: bytes per
    packet instead of per record (authentication: 6, docs/modem.md)."""

    def __init__(self, agents, config, distance, seed=0, sound_speed=SOUND_SPEED, blocked=None,
                 extra_loss=None, accept=None, overhead=0):
        self.agents = list(agents)
        self.config = config
        self.accept = accept
        self.model = RateModel(config.table, config.rate)
        self.medium = Medium(self.agents, distance, seed, sound_speed, blocked, extra_loss)
        self.blocked = blocked
        # an intruder (swarm_main.world.adversary) keeps no slot: random access, mean one slot
        # (under ALOHA the agents' mean interval)
        outsiders = [a for a in self.agents if a not in config.mac.members]
        mean = config.mac.slot if config.mac.kind == 'tdma' else config.mac.mean_interval
        extra = Aloha(mean, seed, outsiders) if outsiders else None
        self.tx = {}
        for a in self.agents:
            mac = extra if a in outsiders else config.mac
            self.tx[a] = Transmitter(a, config.policies, config.table, config.rate, mac, config.queue, overhead)
        self.overhead = overhead
        self.stats = {}
        self.links = {(s, d): LinkCounters() for s in self.agents for d in self.agents if s != d}
        self.packets = []      # every Packet sent, if keep_packets (tests)
        self.keep_packets = False
        self.now = -math.inf
        self._ready = []       # deliveries due while a send played the channel forward

    def _stats(self, src, dst, topic):
        s = self.stats.get((src, dst, topic))
        if s is None:
            s = self.stats[(src, dst, topic)] = ModemTopicStats()
        return s

    def _targets(self, rec, src):
        return [rec.dst] if rec.dst is not None else [a for a in self.agents if a != src]

    def _drop(self, src, rec, cause, queued=True, dsts=None):
        for dst in (dsts if dsts is not None else self._targets(rec, src)):
            s = self._stats(src, dst, rec.topic)
            s.drop(rec.nbytes, cause)
            if queued:
                s.queued -= 1

    def send(self, src, topic, payload, nbytes, now, dst=None, key=None):
        """Offer a message from ``src`` to every other agent (or only to ``dst``); ``key``: its
        queue class (default the topic; globalsync gives ``state_relayed`` for a relayed state)."""
        if src not in self.tx:
            raise KeyError(src)
        # packets that start before now; one starting now waits for advance(now), so that every
        # message offered at this instant can go in it
        self._ready.extend(self._run(now, strict=True))
        for d in ([dst] if dst is not None else [a for a in self.agents if a != src]):
            s = self._stats(src, d, topic)
            s.offered_msgs += 1
            s.offered_bytes += nbytes
        rec, dropped = self.tx[src].offer(topic, payload, nbytes, now, dst=dst, key=key)
        if rec not in dropped:
            for d in self._targets(rec, src):
                self._stats(src, d, topic).queued += 1
        for r in dropped:
            self._drop(src, r, 'queue', queued=r is not rec)

    def _next_tx(self):
        best = None
        for a in self.agents:
            t = self.tx[a].next_start()
            if t is not None and (best is None or t < best[0]):
                best = (t, a)
        return best

    def _run(self, now, strict=False):
        """Play every packet start and reception end up to ``now`` (packet starts before ``now``
        if ``strict``), in time order."""
        out = []
        while True:
            t_rx = self.medium.next_end()
            nxt = self._next_tx()
            if nxt is not None and (nxt[0] < now if strict else nxt[0] <= now) and (t_rx is None or nxt[0] < t_rx):
                t, a = nxt
                tx = self.tx[a]
                for rec in tx.expire(t):
                    self._drop(a, rec, 'ttl')
                if not tx.queue:
                    continue
                packet = tx.build(t)
                if packet is None:
                    continue
                for rec in packet.records:
                    for d in self._targets(rec, a):
                        self._stats(a, d, rec.topic).queued -= 1
                if self.keep_packets:
                    self.packets.append(packet)
                self.medium.transmit(packet)
            elif t_rx is not None and t_rx <= now:
                for r, cause, lost in self.medium.resolve(t_rx):
                    out.extend(self._receive(r, cause, lost))
            else:
                break
        self.now = max(self.now, now)
        return out

    def _receive(self, r, cause, lost):
        p, src, dst = r.packet, r.packet.src, r.dst
        link = self.links[(src, dst)]
        link.packets += 1
        link.frames += p.frames_used
        link.bytes_used += p.used + self.overhead
        link.bytes_capacity += p.rate.capacity
        mine = [(rec, span) for rec, span in zip(p.records, p.spans) if rec.dst in (None, dst)]
        if cause:
            link.frames_lost += p.frames_used
            for rec, _ in mine:
                self._drop(src, rec, cause, queued=False, dsts=[dst])
            return []
        link.packets_heard += 1
        link.frames_lost += len(lost)
        self.tx[dst].heard[src] = (r.end, r.distance)
        out = []
        # with the authentication per packet, one lost frame fails the packet's tag
        whole = bool(lost) and self.overhead > 0
        for rec, (first, last) in mine:
            if whole or any(i in lost for i in range(first, last + 1)):
                self._drop(src, rec, 'frame_error', queued=False, dsts=[dst])
                continue
            s = self._stats(src, dst, rec.topic)
            d = Delivery(src, dst, rec.topic, rec.payload, rec.nbytes, rec.sent, r.end)
            c = self.accept(d) if self.accept is not None else ''
            if c:
                s.drop(rec.nbytes, c)
                continue
            s.deliver(rec.nbytes, d.arrival - d.sent)
            out.append(d)
        return out

    def advance(self, now):
        """Play everything up to ``now``; the deliveries with arrival <= now, in arrival order."""
        out, self._ready = self._ready + self._run(now), []
        return out

    def next_event(self):
        """Earliest future time at which something happens, or None."""
        times = [t for t in (self.medium.next_end(), (self._next_tx() or (None,))[0]) if t is not None]
        return min(times) if times else None

    def queue_length(self, src, dst=None):
        return len(self.tx[src].queue)
