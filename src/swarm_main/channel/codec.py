"""The compact acoustic wire format of the six relayed types. No ROS master needed:
it works on the genpy message classes of adaptive_autonomy.msg (plain attribute access), so it
runs in globalsync, the batch runner and unit tests alike.

On a 1 kbit/s link every byte is airtime: ROS serialises agent names as strings and every number
as 4-8 bytes (State 80 B, Statestamp 91 B, Trust 44-54 B, Bid 30 B, TaskStatus 52 B). Here:

Frame (what the channel carries and charges)::

    auth off:  hdr(1) body
    auth on:   hdr(1) seq(2) body tag(4)          (swarm_main.channel.auth adds seq and tag)

``hdr`` = type code (3 bits, TYPES order) << 5 | sender index (5 bits): the transmitter's index
in the roster ``[BASE, robot1, .., robotN]`` (so at most 32 agents). Inside a body an agent name
is a 1-byte roster index. Where a message's own sender field must be the transmitter (State's
``sender``, IdStampArray's ``sender``, IdValArray's ``id``, Task's ``sender``) it is not sent at
all: the decoder fills it in from ``hdr``, so it cannot disagree with the (authenticated)
transmitter. Bid's ``sender`` (the bidder) and TaskStatus's ``sender`` (the decider or the
completing robot) are originators that relays keep, so they travel in the body.

Fields, resolution and worst-case rounding error (round to nearest; "sat." = saturates, counted
by ``Codec.saturated``):

=================  ==========================  =============================  ===================
field              encoding                    range                          worst-case error
=================  ==========================  =============================  ===================
agent name         uint8 roster index          roster (<= 32 in hdr)          exact
time stamp         uint24, 10 ms               0 .. 167772.15 s (46.6 h)      5 ms
Bid.stamp          uint16, 10 ms, the residue  decoded as the latest time     5 ms (if the bid is
                   mod 655.36 s                <= now + 5 s with that residue < 650 s old)
position (x,y,z)   int24, 1 cm                 +-83886 m                      5 mm per coordinate
battery            int8                        -128 .. 127 %                  exact
State.task         int16                       -1 (none) .. 32767             exact
task id, parent,   uint16                      0 .. 65535                     exact
  children, round
trust value        uint8, 1/255                0 .. 1 (sat. above)            1/510 = 0.00196
authority          uint16, 1/32768             0 .. 2 (sat. above)            1/65536 = 1.5e-5
bid                IEEE float16                +-65504 (sat.)                 relative 2**-11
                                                                              (4.9e-4) for |b| >=
                                                                              6.1e-5, else 3e-8
Task.weight        float32                     float32                        exact (the msg field
                                                                              is float32)
status             uint8 code                  assigned, completed, released  exact
lists              uint8 count                 0 .. 255 entries               exact
=================  ==========================  =============================  ===================

Sizes with auth on (hdr 1 + seq 2 + tag 4 = 7 B overhead): State 32 B, Statestamp 11 + 4n B
(27 B for 4 agents), Trust 8 + 2n B (14 B for 3 entries), Bid 16 B, TaskStatus 19 B, Task
29 + 2 x children B. Without auth 6 B less each.

Consensus (CBBA, only when ``allocation: cbba`` relays it): stamp 3, then per task id 2 + bid 4
(float32: time-discounted bids reach 1e-13 late in a mission, below float16's range) + winner
1 (255 = none) = **7 B per task**, per completed task 1 (its index in the task list), per agent
of the timestamps index 1 + stamp 3 = **4 B per agent**, and 3 count bytes: 7 + 7 T + D + 4 A B
without auth (24 open tasks, 4 agents: 191 B; on a modem channel it spans several frames of one
packet). The ROS serialisation: 34 + 18 T + 4 D + 8 + (12 + name length) per agent B with 6-letter
winners (24 tasks, BASE and 3 robots: 544 B).

When rounding can change a decision:
* A PageRank comparison (the authority check: the higher authority wins) can change only if the
  two authorities differ by less than 2 x 1.5e-5 (each is rounded once); a tie created by
  rounding keeps the standing decision (strictly greater wins). Trust values feed PageRank:
  with damping d and an agent's k incoming entries, its PageRank moves by at most
  d x k x 0.00196 per iteration step (0.005 for k = 3, d = 0.85), so two agents' PageRanks
  can swap order only where they are closer than about 0.01.
* A winning bid can change only if the two best bids differ by less than 2**-10 relative
  (float16 rounds each by at most 2**-11); equal rounded bids fall to the auction's tie-break
  (lower bidder name).
`make wire` (config/sweeps/wire.yaml) measures both over seeds on the exact (ros) bags of Test 2, seeds 0-2:
0 of 38 contested (task, round) winners and 0 of 17 conflict outcomes change; the order of two
agents' centralised PageRanks changes in 433 of 3369 snapshots, all but one between agents
closer than the bound 0.0067; the one beyond it comes from the only trust value above 1 of 6198
(saturated; the distributed estimate can exceed 1): max PageRank error 0.006 in seeds 0-1, 0.052 in seed 2
(with it).

Decoding untrusted bytes never raises anything but ``Rejected`` (a ValueError whose ``reason``
is a short fixed string): a short or long frame, an unknown type code, an agent index outside
the roster, an unknown status code, a count that does not fit the frame.
"""
import math
import struct

import genpy
from geometry_msgs.msg import Point

from adaptive_autonomy.msg import Bid, Consensus, IdStamp, IdStampArray, IdVal, IdValArray, StateRelay, Task, TaskStatus
from swarm_runtime import checks

# Type codes (3 bits of hdr), by relayed topic name (config/channel.yaml's topics).
TYPES = ('state', 'statestamp', 'TrustTable', 'bid', 'taskstatus', 'task', 'consensus')
MAX_AGENTS = 32          # 5 bits of hdr
TIME_RES = 0.01          # s per unit of a stamp
POS_RES = 0.01           # m per unit of a coordinate
TRUST_SCALE = 255.0      # units per 1.0 of trust
AUTH_SCALE = 32768.0     # units per 1.0 of authority
BID_WRAP = 65536         # Bid.stamp residue modulus, in TIME_RES units (655.36 s)
BID_FUTURE = 5.0         # s: a bid stamp up to this far after `now` is still taken as recent
STATUS_CODES = ('assigned', 'completed', 'released')

# Reasons (Rejected.reason)
SHORT = 'frame too short'
LONG = 'trailing bytes'
BAD_TYPE = 'unknown type code'
BAD_INDEX = 'agent index outside the roster'
BAD_STATUS = 'unknown status code'
BAD_TOPIC = 'topic not relayed'
NOT_ENCODABLE = 'value not encodable'
BAD_ENTRY = 'entry index outside the list'
NO_WINNER = 255          # Consensus winner index: none
UNKNOWN_NAME = 'agent name not in the roster'


class Rejected(checks.Rejected):
    """A message that cannot be encoded or a frame that does not decode; ``reason`` says why.

    The shared checks.Rejected with an optional ``detail``: str(err) is ``reason: detail``.
    """

    def __init__(self, reason, detail=''):
        checks.Rejected.__init__(self, reason)
        if detail:
            self.args = (reason + ': ' + detail,)


def _ticks(q):
    """A stamp of q TIME_RES units as an exact genpy.Time (no float rounding on the way)."""
    return genpy.Time(q // 100, (q % 100) * 10000000)


def _sec(stamp):
    return stamp.to_sec()


class _Writer(object):
    def __init__(self, codec):
        self.codec = codec
        self.parts = []

    def raw(self, fmt, *values):
        self.parts.append(struct.pack('<' + fmt, *values))

    def u8(self, v, what='value'):
        if not 0 <= v <= 255:
            raise Rejected(NOT_ENCODABLE, '%s %r' % (what, v))
        self.raw('B', v)

    def i8(self, v, what='value'):
        if not -128 <= v <= 127:
            raise Rejected(NOT_ENCODABLE, '%s %r' % (what, v))
        self.raw('b', v)

    def u16(self, v, what='value'):
        if not isinstance(v, int) or not 0 <= v <= 65535:
            raise Rejected(NOT_ENCODABLE, '%s %r' % (what, v))
        self.raw('H', v)

    def i16(self, v, what='value'):
        if not isinstance(v, int) or not -32768 <= v <= 32767:
            raise Rejected(NOT_ENCODABLE, '%s %r' % (what, v))
        self.raw('h', v)

    def u24(self, v, what='value'):
        if not 0 <= v < 1 << 24:
            raise Rejected(NOT_ENCODABLE, '%s %r' % (what, v))
        self.parts.append(struct.pack('<I', v)[:3])

    def i24(self, v, what='value'):
        if not -(1 << 23) <= v < 1 << 23:
            raise Rejected(NOT_ENCODABLE, '%s %r' % (what, v))
        self.parts.append(struct.pack('<i', v)[:3])

    def name(self, agent):
        self.u8(self.codec.index(agent), 'agent')

    def stamp(self, t):
        self.u24(_quant(t, 1.0 / TIME_RES, 'stamp'), 'stamp')

    def coord(self, x):
        self.i24(_quant(x, 1.0 / POS_RES, 'coordinate'), 'coordinate')

    def point(self, p):
        for c in (p.x, p.y, p.z):
            self.coord(c)

    def half(self, v, what):
        v = _finite(v, what)
        if abs(v) > 65504.0:
            self.codec.saturated += 1
            v = math.copysign(65504.0, v)
        self.raw('e', v)

    def fixed(self, v, scale, top, what):
        """Unsigned fixed point, saturating above ``top`` units; negative is not encodable."""
        q = _quant(v, scale, what)
        if q < 0:
            raise Rejected(NOT_ENCODABLE, '%s %r < 0' % (what, v))
        if q > top:
            self.codec.saturated += 1
            q = top
        return q

    def bytes(self):
        return b''.join(self.parts)


def _finite(v, what):
    """float(v) for a finite number (checks.is_finite); Rejected(NOT_ENCODABLE) otherwise."""
    if not checks.is_number(v):
        raise Rejected(NOT_ENCODABLE, what)
    if not checks.is_finite(v):
        raise Rejected(NOT_ENCODABLE, '%s %r' % (what, v))
    return float(v)


def _quant(v, scale, what):
    return int(round(_finite(v, what) * scale))


class _Reader(object):
    def __init__(self, codec, data, pos):
        self.codec, self.data, self.pos = codec, data, pos

    def take(self, n):
        if self.pos + n > len(self.data):
            raise Rejected(SHORT)
        chunk = self.data[self.pos:self.pos + n]
        self.pos += n
        return chunk

    def raw(self, fmt, n):
        return struct.unpack('<' + fmt, self.take(n))[0]

    def u8(self):
        return self.raw('B', 1)

    def i8(self):
        return self.raw('b', 1)

    def u16(self):
        return self.raw('H', 2)

    def i16(self):
        return self.raw('h', 2)

    def u24(self):
        return struct.unpack('<I', self.take(3) + b'\0')[0]

    def i24(self):
        v = self.u24()
        return v - (1 << 24) if v & 0x800000 else v

    def name(self):
        return self.codec.name(self.u8())

    def stamp(self):
        return _ticks(self.u24())

    def point(self):
        return Point(self.i24() * POS_RES, self.i24() * POS_RES, self.i24() * POS_RES)

    def half(self):
        return self.raw('e', 2)

    def end(self):
        if self.pos != len(self.data):
            raise Rejected(LONG)


class Codec(object):
    """Encoder/decoder for one roster (the agents' names; index = position in the list)."""

    def __init__(self, roster):
        roster = list(roster)
        if not 1 <= len(roster) <= MAX_AGENTS or len(set(roster)) != len(roster):
            raise ValueError('roster must be 1..%d distinct names, got %r' % (MAX_AGENTS, roster))
        self.roster = roster
        self._index = {a: i for i, a in enumerate(roster)}
        self.saturated = 0   # values clamped to the top of their range (trust, authority, bid)

    def index(self, agent):
        try:
            return self._index[agent]
        except (KeyError, TypeError):
            raise Rejected(UNKNOWN_NAME, repr(agent))

    def name(self, index):
        if not 0 <= index < len(self.roster):
            raise Rejected(BAD_INDEX, str(index))
        return self.roster[index]

    # -- frame header ---------------------------------------------------------------------------

    def header(self, topic, sender):
        if topic not in TYPES:
            raise Rejected(BAD_TOPIC, repr(topic))
        return bytes([TYPES.index(topic) << 5 | self.index(sender)])

    @staticmethod
    def parse_header(byte):
        """hdr byte -> (topic, sender index); Rejected for an unused type code."""
        code, sender = byte >> 5, byte & 0x1F
        if code >= len(TYPES):
            raise Rejected(BAD_TYPE, str(code))
        return TYPES[code], sender

    # -- whole frames without authentication (auth wraps the body itself) ------------------------

    def encode(self, topic, msg, transmitter):
        """hdr + body of ``msg`` on ``topic`` sent by ``transmitter``; Rejected if not encodable."""
        return self.header(topic, transmitter) + self.encode_body(topic, msg)

    def decode(self, frame, now):
        """(topic, transmitter, msg) of a frame without auth; Rejected with a reason."""
        if not frame:
            raise Rejected(SHORT)
        topic, index = self.parse_header(frame[0])
        sender = self.name(index)
        return topic, sender, self.decode_body(topic, frame, 1, sender, now)

    # -- bodies ------------------------------------------------------------------------------------

    def encode_body(self, topic, msg):
        w = _Writer(self)
        getattr(self, '_enc_' + topic)(w, msg)
        return w.bytes()

    def decode_body(self, topic, data, pos, sender, now):
        """The message of a body starting at data[pos] (to the end), from ``sender`` at ``now``."""
        if topic not in TYPES:
            raise Rejected(BAD_TOPIC, repr(topic))
        r = _Reader(self, data, pos)
        msg = getattr(self, '_dec_' + topic)(r, sender, now)
        r.end()
        return msg

    def _enc_state(self, w, m):
        w.name(m.id)
        w.stamp(_sec(m.stamp))
        w.i8(int(m.battery), 'battery')
        w.point(m.pos)
        w.point(m.destination)
        w.i16(int(m.task), 'task')

    def _dec_state(self, r, sender, _now):
        return StateRelay(sender=sender, id=r.name(), stamp=r.stamp(), battery=r.i8(), pos=r.point(),
                          destination=r.point(), task=r.i16())

    def _enc_statestamp(self, w, m):
        w.stamp(_sec(m.stamp))
        w.u8(len(m.data), 'count')
        for e in m.data:
            w.name(e.id)
            w.stamp(_sec(e.stamp))

    def _dec_statestamp(self, r, sender, _now):
        t = r.stamp()
        return IdStampArray(sender=sender, stamp=t,
                            data=[IdStamp(id=r.name(), stamp=r.stamp()) for _ in range(r.u8())])

    def _enc_TrustTable(self, w, m):
        w.u8(len(m.data), 'count')
        for e in m.data:
            w.name(e.id)
            w.u8(w.fixed(e.value, TRUST_SCALE, 255, 'trust'))

    def _dec_TrustTable(self, r, sender, _now):
        return IdValArray(id=sender, data=[IdVal(id=r.name(), value=r.u8() / TRUST_SCALE)
                                           for _ in range(r.u8())])

    def _enc_bid(self, w, m):
        w.name(m.sender)
        w.u16(int(m.id), 'task id')
        w.raw('H', _quant(_sec(m.stamp), 1.0 / TIME_RES, 'stamp') % BID_WRAP)
        w.u16(int(m.auction), 'auction round')
        w.half(m.bid, 'bid')

    def _dec_bid(self, r, _sender, now):
        bidder, task, residue, rnd, value = r.name(), r.u16(), r.u16(), r.u16(), r.half()
        # The latest time <= now + BID_FUTURE with this residue (bids relayed are recent).
        top = int(math.floor((now + BID_FUTURE) / TIME_RES))
        q = top - ((top - residue) % BID_WRAP)
        return Bid(sender=bidder, id=task, stamp=_ticks(max(q, 0)), auction=rnd, bid=value)

    def _enc_taskstatus(self, w, m):
        w.name(m.sender)
        w.u16(int(m.id), 'task id')
        w.stamp(_sec(m.stamp))
        if m.status not in STATUS_CODES:
            raise Rejected(NOT_ENCODABLE, 'status %r' % (m.status,))
        w.u8(STATUS_CODES.index(m.status))
        w.name(m.owner)
        w.raw('H', w.fixed(m.authority, AUTH_SCALE, 65535, 'authority'))
        w.half(m.bid, 'bid')

    def _dec_taskstatus(self, r, _sender, _now):
        origin, task, t, code = r.name(), r.u16(), r.stamp(), r.u8()
        if code >= len(STATUS_CODES):
            raise Rejected(BAD_STATUS, str(code))
        return TaskStatus(sender=origin, id=task, stamp=t, status=STATUS_CODES[code], owner=r.name(),
                          authority=r.u16() / AUTH_SCALE, bid=r.half())

    def _enc_task(self, w, m):
        w.u16(int(m.id), 'task id')
        w.stamp(_sec(m.stamp))
        w.u16(int(m.parent), 'parent')
        w.u8(1 if m.metatask else 0)
        w.raw('f', _finite(m.weight, 'weight'))
        w.point(m.position)
        w.u8(len(m.children), 'count')
        for c in m.children:
            w.u16(int(c), 'child')

    def _dec_task(self, r, sender, _now):
        tid, t, parent, flags = r.u16(), r.stamp(), r.u16(), r.u8()
        if flags > 1:
            raise Rejected(NOT_ENCODABLE, 'flags %d' % flags)
        weight, pos = r.raw('f', 4), r.point()
        children = [r.u16() for _ in range(r.u8())]
        return Task(sender=sender, id=tid, stamp=t, parent=parent, children=children, metatask=bool(flags),
                    weight=weight, position=pos)

    def _enc_consensus(self, w, m):
        w.stamp(_sec(m.stamp))
        if not len(m.tasks) == len(m.bids) == len(m.winners) or len(m.agents) != len(m.times):
            raise Rejected(NOT_ENCODABLE, 'list lengths')
        w.u8(len(m.tasks), 'count')
        for task, bid, winner in zip(m.tasks, m.bids, m.winners):
            w.u16(int(task), 'task id')
            w.raw('f', _finite(bid, 'bid'))
            w.u8(NO_WINNER if winner == '' else self.index(winner), 'winner')
        position = {int(t): n for n, t in enumerate(m.tasks)}
        w.u8(len(m.done), 'count')
        for task in m.done:
            if int(task) not in position:
                raise Rejected(NOT_ENCODABLE, 'completed task %r not listed' % (task,))
            w.u8(position[int(task)], 'entry')
        w.u8(len(m.agents), 'count')
        for agent, t in zip(m.agents, m.times):
            w.name(agent)
            w.stamp(_sec(t))

    def _dec_consensus(self, r, sender, _now):
        t = r.stamp()
        tasks, bids, winners = [], [], []
        for _ in range(r.u8()):
            tasks.append(r.u16())
            bids.append(r.raw('f', 4))
            index = r.u8()
            winners.append('' if index == NO_WINNER else self.name(index))
        done = []
        for _ in range(r.u8()):
            index = r.u8()
            if index >= len(tasks):
                raise Rejected(BAD_ENTRY, str(index))
            done.append(tasks[index])
        agents, times = [], []
        for _ in range(r.u8()):
            agents.append(r.name())
            times.append(r.stamp())
        return Consensus(sender=sender, stamp=t, tasks=tasks, bids=bids, winners=winners, done=done,
                         agents=agents, times=times)


# The field that names the transmitter, per type, for a ROS-serialised body (auth checks that
# it matches the authenticated transmitter); None: the field is an originator a relay keeps.
TRANSMITTER_FIELD = {'state': 'sender', 'statestamp': 'sender', 'TrustTable': 'id', 'task': 'sender',
                     'bid': None, 'taskstatus': None, 'consensus': 'sender'}


def ros_bytes(msg):
    """The ROS serialisation of a genpy message (what the faithful channel charges)."""
    from io import BytesIO
    buf = BytesIO()
    msg.serialize(buf)
    return buf.getvalue()


def ros_decode(cls, data):
    """A genpy message of ``cls`` from its serialisation; Rejected if it does not deserialise."""
    try:
        msg = cls()
        msg.deserialize(data)
    except Exception as err:   # genpy raises struct.error, DeserializationError, UnicodeDecodeError ...
        raise Rejected('does not deserialise', type(err).__name__)
    if len(ros_bytes(msg)) != len(data):
        raise Rejected(LONG)
    return msg
