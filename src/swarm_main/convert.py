"""ROS messages <-> the core's plain records, both ways: the one conversion module.

Message -> record functions read attributes only (``stamp`` needs only a ``to_sec()``), so unit
tests may pass simple stand-ins. They do not validate: a record still goes through the core's
check (tasking.check_task_message via Tasking.on_task, status.check_status, auction.check_bid,
state_sync.validate_state, pagerank_trust.validation). A field of the wrong shape raises
ValueError, TypeError or AttributeError; nodes drop such a message and count it.

Record -> message functions build the genpy classes of adaptive_autonomy.msg; times are float
sim seconds in the core and ``genpy.Time`` in a message.
"""
import genpy
from geometry_msgs.msg import Point, PointStamped, PoseStamped

from adaptive_autonomy.msg import (Bid as BidMsg, Conflict, IdStamp, IdStampArray, IdVal, IdValArray,
                                   StateRelay, Task, TaskStatus)
from swarm_main.state_sync import State
from task_allocation.auction import Bid
from task_allocation.mission import message_parent
from task_allocation.status import StatusRecord


def stamp(seconds):
    """float sim seconds -> genpy.Time."""
    return genpy.Time.from_sec(seconds)


def point(msg):
    """geometry_msgs/Point -> (x, y, z)."""
    return (msg.x, msg.y, msg.z)


# -- task allocation ------------------------------------------------------------------------

def task_args(msg):
    """Task.msg -> the positional arguments of Tasking.on_task."""
    p = msg.position
    return (int(msg.id), int(msg.parent), [int(c) for c in msg.children], float(msg.weight),
            bool(msg.metatask), (float(p.x), float(p.y), float(p.z)), msg.stamp.to_sec())


def task_msg(sender, task, seconds):
    """A mission.Task (as taskfeed releases it) -> Task.msg stamped ``seconds``."""
    return Task(sender=sender, id=task.id, stamp=stamp(seconds), parent=message_parent(task),
                children=list(task.children), metatask=task.metatask, weight=task.weight,
                position=Point(*(task.position or (0.0, 0.0, 0.0))))


def status_record(msg):
    """TaskStatus.msg -> status.StatusRecord."""
    return StatusRecord(int(msg.id), str(msg.status), str(msg.sender), str(msg.owner),
                        float(msg.authority), float(msg.bid), msg.stamp.to_sec())


def status_msg(record):
    """status.StatusRecord -> TaskStatus.msg."""
    return TaskStatus(sender=record.sender, id=record.task, stamp=stamp(record.stamp),
                      status=record.status, owner=record.owner, authority=record.authority, bid=record.bid)


def bid_record(msg):
    """Bid.msg -> auction.Bid."""
    return Bid(int(msg.id), str(msg.sender), float(msg.bid), int(msg.auction), msg.stamp.to_sec())


def bid_msg(bid):
    """auction.Bid -> Bid.msg."""
    return BidMsg(sender=bid.bidder, id=bid.task, stamp=stamp(bid.stamp), auction=bid.round, bid=bid.value)


def conflict_msg(c):
    """An arbitration conflict record -> Conflict.msg (both decisions, with their stamps)."""
    return Conflict(stamp=stamp(c.stamp), agent=c.agent, task=c.task,
                    winner_owner=c.winner_owner, winner_decider=c.winner_decider,
                    winner_authority=c.winner_authority, winner_bid=c.winner_bid,
                    loser_owner=c.loser_owner, loser_decider=c.loser_decider,
                    loser_authority=c.loser_authority, loser_bid=c.loser_bid,
                    winner_stamp=stamp(c.winner_stamp), loser_stamp=stamp(c.loser_stamp))


# -- state synchronisation ------------------------------------------------------------------

def state_record(msg):
    """StateRelay.msg -> state_sync.State."""
    return State(id=msg.id, stamp=msg.stamp.to_sec(), battery=msg.battery, pos=point(msg.pos),
                 destination=point(msg.destination), task=msg.task, sender=msg.sender)


def state_msg(state):
    """state_sync.State -> StateRelay.msg."""
    return StateRelay(sender=state.sender, id=state.id, stamp=stamp(state.stamp), battery=state.battery,
                      pos=Point(*state.pos), destination=Point(*state.destination), task=state.task)


def stamp_pairs(msg):
    """IdStampArray.msg -> [(id, seconds)] in message order."""
    return [(e.id, e.stamp.to_sec()) for e in msg.data]


def stamp_array(sender, seconds, stamps):
    """{id: seconds} -> IdStampArray.msg from ``sender`` stamped ``seconds``, sorted by id."""
    return IdStampArray(sender=sender, stamp=stamp(seconds),
                        data=[IdStamp(id=a, stamp=stamp(t)) for a, t in sorted(stamps.items())])


# -- trust and PageRank ---------------------------------------------------------------------

def idval_pairs(msg):
    """IdValArray.msg -> [(id, value)] in message order (duplicates kept, for validation)."""
    return [(e.id, e.value) for e in msg.data]


def idval_array(owner, values):
    """{id: value} -> IdValArray.msg of ``owner``, sorted by id."""
    return IdValArray(id=owner, data=[IdVal(id=a, value=v) for a, v in sorted(values.items())])


# -- vehicles -------------------------------------------------------------------------------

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
