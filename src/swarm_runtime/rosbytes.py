"""Pieces of the ROS 1 serialisation, for the nodes that write their most frequent messages'
bytes directly instead of building genpy objects (no ROS in here; little-endian, as genpy).

Each writer that uses them is tested to give genpy's bytes for the same message; the bytes go
out with ``publisher.publish_serialized`` (swarm_runtime.contract).
"""
import struct

U32 = struct.Struct('<I')
STAMP = struct.Struct('<2I')           # a time: secs, nsecs
RELAY_TAIL = struct.Struct('<2Ib6di')  # StateRelay after its two strings: stamp, battery, pos, destination, task


def string(value):
    """A ROS string: its UTF-8 length, then the bytes."""
    data = value.encode('utf-8')
    return U32.pack(len(data)) + data


def with_seq(data, seq):
    """The bytes of a message with a header, its header.seq (the first 4 bytes) set to ``seq``,
    as a publisher sets it on every message it sends."""
    return U32.pack(seq) + data[4:]

