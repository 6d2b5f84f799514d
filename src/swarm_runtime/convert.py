"""Message helpers shared by every package's conversions (``<package>.convert``): float sim seconds
to ``genpy.Time`` and a geometry_msgs/Point to a tuple.

Each package converts its own messages to the core's plain records and back in its own
``convert`` module (pagerank_trust, swarm_main, task_allocation). Message -> record functions read
attributes only (``stamp`` needs only a ``to_sec()``), so unit tests may pass simple stand-ins; they
do not validate: a record still goes through its core's check. A field of the wrong shape raises
ValueError, TypeError or AttributeError; nodes drop such a message and count it. Times are float
sim seconds in the core and ``genpy.Time`` in a message.
"""
import genpy


def stamp(seconds):
    """float sim seconds -> genpy.Time (genpy.Time.from_sec's value, without its generic
    constructor when the value needs no normalising: a message or two per publish)."""
    secs = int(seconds)
    nsecs = int((seconds - secs) * 1000000000)
    if secs >= 0 and 0 <= nsecs < 1000000000 and type(secs) is int:
        t = _new_time(genpy.Time)
        t.secs, t.nsecs = secs, nsecs
        return t
    return genpy.Time.from_sec(seconds)


_new_time = object.__new__


def point(msg):
    """geometry_msgs/Point -> (x, y, z)."""
    return (msg.x, msg.y, msg.z)
