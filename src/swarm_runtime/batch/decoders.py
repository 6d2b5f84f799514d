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


def idstamp_array(data):
    _ROSMSG.msg_type = IdStampArray._type
    try:
        msg = _new(IdStampArray)
        msg.sender, end = _string(data, 0)
        stamp = _time(data, end)
        (count,) = _U32(data, end + 8)
        end += 12
        items = []
        for _ in range(count):
            item = _new(IdStamp)
            item.id, end = _string(data, end)
            item.stamp = _time(data, end)
            end += 8
            items.append(item)
        stamp.canon()
        msg.stamp, msg.data = stamp, items
        return msg
    except struct.error as e:
        raise genpy.DeserializationError(e)


def idval_array(data):
    _ROSMSG.msg_type = IdValArray._type
    try:
        msg = _new(IdValArray)
        msg.id, end = _string(data, 0)
        (count,) = _U32(data, end)
        end += 4
        items = []
        for _ in range(count):
            item = _new(IdVal)
            item.id, end = _string(data, end)
            (item.value,) = _FLOAT32(data, end)
            end += 4
            items.append(item)
        msg.data = items
        return msg
    except struct.error as e:
        raise genpy.DeserializationError(e)


def state_relay(data):
    _ROSMSG.msg_type = StateRelay._type
    try:
        msg = _new(StateRelay)
        msg.sender, end = _string(data, 0)
        msg.id, end = _string(data, end)
        stamp, pos, destination = _new(_Time), _new(Point), _new(Point)
        (stamp.secs, stamp.nsecs, msg.battery, pos.x, pos.y, pos.z, destination.x, destination.y,
         destination.z, msg.task) = _RELAY_TAIL(data, end)
        stamp.canon()
        msg.stamp, msg.pos, msg.destination = stamp, pos, destination
        return msg
    except struct.error as e:
        raise genpy.DeserializationError(e)


DECODERS = {IdStampArray: idstamp_array, IdValArray: idval_array, StateRelay: state_relay}
