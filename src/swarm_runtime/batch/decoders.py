"""Faster decoders of the batch runner's most frequent deliveries: the thesis's relayed messages
(state, state stamps, trust and PageRank tables).

genpy's generated ``deserialize`` first builds a message full of default objects (a genpy.Time
and two Points, one IdStamp with its Time or one IdVal per entry of an array) and then
overwrites them: half to two thirds of the time for these three types.
These functions build each object once, with ``object.__new__`` and the same field values, in
the same order, with the same string decoding and the same ``canon()`` of the top-level stamp:
the message equals genpy's (test_batch_decoders checks them against genpy on random messages).
A truncated buffer raises genpy.DeserializationError, as genpy does.

``DECODERS``: message class -> decode(bytes) -> message. Only the batch runtime uses them; in the
rospy runtime, rospy deserialises.
"""
import codecs
import struct

import genpy
from geometry_msgs.msg import Point

from adaptive_autonomy.msg import IdStamp, IdStampArray, IdVal, IdValArray, StateRelay
from swarm_runtime.rosbytes import RELAY_TAIL, STAMP, U32

_new = object.__new__
_Time = genpy.Time
_U32 = U32.unpack_from
_STAMP = STAMP.unpack_from
_RELAY_TAIL = RELAY_TAIL.unpack_from
_FLOAT32 = struct.Struct('<f').unpack_from
_ROSMSG = codecs.lookup_error('rosmsg')   # genpy's handler: names the type of a bad string


def _string(data, end):
    (n,) = _U32(data, end)
    start = end + 4
    end = start + n
    return data[start:end].decode('utf-8', 'rosmsg'), end


def _time(data, end):
    t = _new(_Time)
    t.secs, t.nsecs = _STAMP(data, end)
    return t


def _float32(data, end):
    return _FLOAT32(data, end)[0]


def _entries(data, end, cls, field, read, size):
    """The array at ``end`` of entries ``cls`` (IdStamp, IdVal): an id, then ``field`` read by
    ``read`` from ``size`` bytes. Returns (entries, the end of the array)."""
    (count,) = _U32(data, end)
    end += 4
    items = []
    for _ in range(count):
        item = _new(cls)
        item.id, end = _string(data, end)
        setattr(item, field, read(data, end))
        end += size
        items.append(item)
    return items, end


def _decoder(cls):
    """A decoder of ``cls`` from a function of the bytes: genpy's string-error handler names
    the type, a truncated buffer is a DeserializationError, as in genpy's own."""
    def wrap(read):
        def decode(data):
            _ROSMSG.msg_type = cls._type
            try:
                return read(data)
            except struct.error as e:
                raise genpy.DeserializationError(e)
        decode.__name__ = read.__name__
        return decode
    return wrap


@_decoder(IdStampArray)
def idstamp_array(data):
    msg = _new(IdStampArray)
    msg.sender, end = _string(data, 0)
    stamp = _time(data, end)
    msg.data, end = _entries(data, end + 8, IdStamp, 'stamp', _time, 8)
    stamp.canon()
    msg.stamp = stamp
    return msg


@_decoder(IdValArray)
def idval_array(data):
    msg = _new(IdValArray)
    msg.id, end = _string(data, 0)
    msg.data, end = _entries(data, end, IdVal, 'value', _float32, 4)
    return msg


@_decoder(StateRelay)
def state_relay(data):
    msg = _new(StateRelay)
    msg.sender, end = _string(data, 0)
    msg.id, end = _string(data, end)
    stamp, pos, destination = _new(_Time), _new(Point), _new(Point)
    (stamp.secs, stamp.nsecs, msg.battery, pos.x, pos.y, pos.z, destination.x, destination.y,
     destination.z, msg.task) = _RELAY_TAIL(data, end)
    stamp.canon()
    msg.stamp, msg.pos, msg.destination = stamp, pos, destination
    return msg


DECODERS = {IdStampArray: idstamp_array, IdValArray: idval_array, StateRelay: state_relay}
