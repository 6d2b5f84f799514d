"""Trust's and PageRank's message (IdValArray) <-> {id: value}, both ways (see swarm_runtime.convert)."""
from adaptive_autonomy.msg import IdVal, IdValArray


def idval_pairs(msg):
    """IdValArray.msg -> [(id, value)] in message order (duplicates kept, for validation)."""
    return [(e.id, e.value) for e in msg.data]


def idval_array(owner, values):
    """{id: value} -> IdValArray.msg of ``owner``, sorted by id."""
    return IdValArray(id=owner, data=[IdVal(id=a, value=v) for a, v in sorted(values.items())])
