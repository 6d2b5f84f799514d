"""The batch run's bag: every publish, at its sim time, as rosbag's Python API would write it.

A live run's bag comes from ``rosbag record -a``; this one has the same topics and types
(``/rosout`` and ``/rosout_agg`` included; not ``/clock``: there are no clock ticks). Record
time = the sim time of the publish. Each message is written from the bytes it was sent as, so
the bag holds exactly what the subscribers got. Nothing of the wall clock goes in, so the same
run writes the same bag.

``BagWriter`` writes the file ``rosbag.Bag(path, 'w').write(topic, raw, t, raw=True,
connection_header=...)`` writes, byte for byte (uncompressed v2.0: 768 KiB chunks, a connection
per topic, per-chunk indexes, the index at the end; test_recorder checks it against rosbag), but
builds each chunk in memory and writes it whole, with none of rosbag's per-message index
bookkeeping: record times never go back here, so the indexes are appends.

``Recorder(path, keep=False)``: ``path`` None writes no bag; ``keep`` holds every message
(topic, sim time, class, bytes) in ``records`` for an analysis from memory
(``analysis.bagreader.run_from_records``); a function of the topic for ``keep`` holds the bytes
only of the topics it accepts (the others' records have None: counted and timed, not read).
"""
import struct

_PACK_L = struct.Struct('<L').pack
_PACK_LL = struct.Struct('<LL').pack
_PACK_Q = struct.Struct('<Q').pack
_VERSION = b'#ROSBAG V2.0\n'
_FILE_HEADER_LENGTH = 4096
CHUNK_THRESHOLD = 768 * 1024      # rosbag.Bag's default


def _header(fields):
    """rosbag's _write_header: [len, name=value]..., the whole sized."""
    out = b''
    for k, v in fields:
        k = k.encode() if not isinstance(k, bytes) else k
        v = v.encode() if not isinstance(v, bytes) else v
        out += _PACK_L(len(k) + 1 + len(v)) + k + b'=' + v
    return _PACK_L(len(out)) + out


def _sized(data):
    return _PACK_L(len(data)) + data


def record_time(now):
    """(secs, nsecs) of the record time of a publish at sim ``now``: genpy.Time.from_sec's
    arithmetic. Time 0 is no valid record time for rosbag play (C++: below ros::TIME_MIN,
    "contains invalid time"), which would skip the latched /scenario and mission tree of sim 0."""
    if now > 0.0:
        secs = int(now)
        return secs, int((now - secs) * 1000000000)
    return 0, 1


class _Connection(object):
    __slots__ = ('id', 'topic', 'header', 'record_prefix', 'packed_id')

    def __init__(self, conn_id, topic, header):
        self.id, self.topic, self.header = conn_id, topic, header
        self.packed_id = _PACK_L(conn_id)
        # a message data record's header up to the time: op, conn, time (rosbag's field order)
        self.record_prefix = (_PACK_L(38) + _PACK_L(4) + b'op=\x02' + _PACK_L(9) + b'conn=' + self.packed_id
                              + _PACK_L(13) + b'time=')

    def record(self):
        """The connection record: {op, topic, conn} then the connection header."""
        return (_header([('op', b'\x07'), ('topic', self.topic), ('conn', self.packed_id)])
                + _header(list(self.header.items())))


class BagWriter(object):
    """An uncompressed v2.0 bag, byte-identical to what rosbag.Bag writes for raw, time-ordered
    messages with one connection per topic."""

    def __init__(self, path, chunk_threshold=None):
        self.file = open(path, 'wb')
        self.threshold = CHUNK_THRESHOLD if chunk_threshold is None else chunk_threshold
        self.connections = []          # by id
        # each closed chunk's info record (op 6), as bytes: a long run has thousands of chunks of
        # a connection count each, too many to keep as dicts
        self.chunk_infos = []
        self.chunk = None              # bytearray of the open chunk's records
        self.chunk_start = self.chunk_end = None
        self.chunk_index = {}          # conn id -> bytearray of (time, offset) entries
        self.chunk_counts = {}
        self.file.write(_VERSION)
        self.header_pos = self.file.tell()
        self._file_header(0, 0, 0)

    def _file_header(self, index_pos, conn_count, chunk_count):
        header = _header([('op', b'\x03'), ('index_pos', _PACK_Q(index_pos)),
                          ('conn_count', _PACK_L(conn_count)), ('chunk_count', _PACK_L(chunk_count))])
        pad = _FILE_HEADER_LENGTH - (len(header) - 4)
        self.file.write(header + _sized(b' ' * pad if pad > 0 else b''))

    def connection(self, topic, header):
        conn = _Connection(len(self.connections), topic, header)
        self.connections.append(conn)
        return conn

    def write(self, conn, secs, nsecs, data, new_connection=False, time=None):
        """``time``: _PACK_LL(secs, nsecs) when the caller has it already."""
        chunk = self.chunk
        if time is None:
            time = _PACK_LL(secs, nsecs)
        if chunk is None:
            chunk = self.chunk = bytearray()
            self.chunk_start = self.chunk_end = (secs, nsecs)
        elif (secs, nsecs) > self.chunk_end:
            self.chunk_end = (secs, nsecs)
        if new_connection:
            chunk += conn.record()
        cid = conn.id
        index = self.chunk_index.get(cid)
        if index is None:
            index = self.chunk_index[cid] = bytearray()
            self.chunk_counts[cid] = 1
        else:
            self.chunk_counts[cid] += 1
        index += time
        index += _PACK_L(len(chunk))
        chunk += conn.record_prefix
        chunk += time
        chunk += _PACK_L(len(data))
        chunk += data
        if len(chunk) > self.threshold:
            self._close_chunk()

    def _close_chunk(self):
        f, chunk = self.file, self.chunk
        pos = f.tell()
        f.write(_header([('op', b'\x05'), ('compression', b'none'), ('size', _PACK_L(len(chunk)))])
                + _PACK_L(len(chunk)))
        f.write(chunk)
        for cid, entries in self.chunk_index.items():
            f.write(_header([('op', b'\x04'), ('conn', _PACK_L(cid)), ('ver', _PACK_L(1)),
                             ('count', _PACK_L(self.chunk_counts[cid]))]) + _sized(bytes(entries)))
        counts = self.chunk_counts
        self.chunk_infos.append(
            _header([('op', b'\x06'), ('ver', _PACK_L(1)), ('chunk_pos', _PACK_Q(pos)),
                     ('start_time', _PACK_LL(*self.chunk_start)), ('end_time', _PACK_LL(*self.chunk_end)),
                     ('count', _PACK_L(len(counts)))])
            + _sized(b''.join(_PACK_LL(cid, n) for cid, n in counts.items())))
        self.chunk, self.chunk_index, self.chunk_counts = None, {}, {}

    def close(self):
        if self.file is None:
            return
        if self.chunk is not None:
            self._close_chunk()
        f = self.file
        index_pos = f.tell()
        for conn in self.connections:
            f.write(conn.record())
        for info in self.chunk_infos:
            f.write(info)
        f.seek(self.header_pos)
        self._file_header(index_pos, len(self.connections), len(self.chunk_infos))
        f.close()
        self.file = None


class Recorder(object):
    """Every publish of a run: into the bag at ``path`` (None: no bag), and with ``keep`` into
    ``records`` [(topic, conn id, secs, nsecs, class, bytes)] in publish order (``keep`` a
    function: bytes None for a topic it refuses)."""

    def __init__(self, path=None, keep=False):
        self.path = path
        self.bag = BagWriter(path) if path else None
        self.keep = bool(keep)
        self.keep_bytes = keep if callable(keep) else None
        self.records = [] if keep else None
        self.connections = {}     # topic -> (_Connection, class, bytes kept)
        self.topic_order = []     # topics by connection id
        self.count = 0
        self._last_now = None
        self._last_time = None     # (secs, nsecs, packed) of _last_now

    def write(self, topic, cls, data, now, callerid, latch):
        entry = self.connections.get(topic)
        new = entry is None
        if new:
            # rosbag keeps one connection per topic; the first publisher names it
            header = {'topic': topic, 'type': cls._type, 'md5sum': cls._md5sum,
                      'message_definition': cls._full_text, 'callerid': callerid,
                      'latching': '1' if latch else '0'}
            conn = (self.bag.connection(topic, header) if self.bag is not None
                    else _Connection(len(self.topic_order), topic, header))
            entry = self.connections[topic] = (conn, cls, self.keep_bytes is None or bool(self.keep_bytes(topic)))
            self.topic_order.append(topic)
        if now != self._last_now:
            secs, nsecs = record_time(now)
            self._last_now, self._last_time = now, (secs, nsecs, _PACK_LL(secs, nsecs))
        secs, nsecs, packed = self._last_time
        if self.bag is not None:
            self.bag.write(entry[0], secs, nsecs, data, new, packed)
        if self.keep:
            self.records.append((topic, entry[0].id, secs, nsecs, cls, data if entry[2] else None))
        self.count += 1

    def close(self):
        if self.bag is not None:
            self.bag.close()
            self.bag = None
