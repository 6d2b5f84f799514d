"""Trust's and PageRank's message (IdValArray) <-> {id: value}, both ways (see swarm_runtime.convert)."""
import struct

from adaptive_autonomy.msg import IdVal, IdValArray
from swarm_runtime.rosbytes import U32, string

_FLOAT32 = struct.Struct('<f')


def idval_pairs(msg):
    """IdValArray.msg -> [(id, value)] in message order (duplicates kept, for validation)."""
    return [(e.id, e.value) for e in msg.data]


def idval_array(owner, values):
    """{id: value} -> IdValArray.msg of ``owner``, sorted by id."""
    return IdValArray(id=owner, data=[IdVal(id=a, value=v) for a, v in sorted(values.items())])


def idval_array_bytes(owner, values):
    """The bytes genpy serialises ``idval_array(owner, values)`` to, written directly (every
    agent publishes three such tables of N entries a period)."""
    parts = [string(owner), U32.pack(len(values))]
    for agent, value in sorted(values.items()):
        parts.append(string(agent))
        parts.append(_FLOAT32.pack(value))
    return b''.join(parts)
