"""State sync's and the vehicles' messages (StateRelay, IdStampArray, PointStamped, PoseStamped) <->
plain records, both ways (see swarm_runtime.convert for the conventions)."""
from geometry_msgs.msg import Point, PointStamped, PoseStamped

from adaptive_autonomy.msg import IdStamp, IdStampArray, StateRelay
from swarm_main.state_sync import State
from swarm_runtime.convert import point, stamp
from swarm_runtime.rosbytes import RELAY_TAIL, STAMP, U32, string


def state_record(msg):
    """StateRelay.msg -> state_sync.State."""
    return State(id=msg.id, stamp=msg.stamp.to_sec(), battery=msg.battery, pos=point(msg.pos),
                 destination=point(msg.destination), task=msg.task, sender=msg.sender)


def state_msg(state):
    """state_sync.State -> StateRelay.msg."""
    return StateRelay(sender=state.sender, id=state.id, stamp=stamp(state.stamp), battery=state.battery,
                      pos=Point(*state.pos), destination=Point(*state.destination), task=state.task)


def state_bytes(state):
    """state_sync.State -> the bytes genpy serialises ``state_msg(state)`` to, written directly
    (state sync publishes one per state on every tick)."""
    t = stamp(state.stamp)
    return b''.join((string(state.sender), string(state.id),
                     RELAY_TAIL.pack(t.secs, t.nsecs, state.battery, *state.pos, *state.destination, state.task)))


def stamp_pairs(msg):
    """IdStampArray.msg -> [(id, seconds)] in message order."""
    return [(e.id, e.stamp.to_sec()) for e in msg.data]


def stamp_array(sender, seconds, stamps):
    """{id: seconds} -> IdStampArray.msg from ``sender`` stamped ``seconds``, sorted by id."""
    return IdStampArray(sender=sender, stamp=stamp(seconds),
                        data=[IdStamp(id=a, stamp=stamp(t)) for a, t in sorted(stamps.items())])


def stamp_array_bytes(sender, seconds, stamps):
    """The bytes genpy serialises ``stamp_array(sender, seconds, stamps)`` to, written directly."""
    t = stamp(seconds)
    parts = [string(sender), STAMP.pack(t.secs, t.nsecs), U32.pack(len(stamps))]
    for agent, seconds in sorted(stamps.items()):
        t = stamp(seconds)
        parts.append(string(agent))
        parts.append(STAMP.pack(t.secs, t.nsecs))
    return b''.join(parts)


def point_stamped(position, seconds, frame='odom'):
    """(x, y, z) -> geometry_msgs/PointStamped."""
    msg = PointStamped(point=Point(*position))
    msg.header.stamp = stamp(seconds)
    msg.header.frame_id = frame
    return msg


def goal_pose(p, seconds, frame='odom'):
    """A destination point -> the PoseStamped goal of the vehicle simulator (no rotation)."""
    goal = PoseStamped()
    goal.header.stamp = stamp(seconds)
    goal.header.frame_id = frame
    goal.pose.position = p
    goal.pose.orientation.w = 1.0
    return goal
