"""Task allocation's messages (Task, TaskStatus, Bid, Conflict) <-> its plain records, both ways
(see swarm_runtime.convert for the conventions); ``receive_task`` feeds a Task message to a market."""
from geometry_msgs.msg import Point

from adaptive_autonomy.msg import Bid as BidMsg, Conflict, Task, TaskStatus
from swarm_runtime.convert import stamp
from task_allocation.auction import Bid
from task_allocation.mission import message_parent
from task_allocation.status import StatusRecord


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


def receive_task(tasking, drops, msg):
    """A Task message into ``tasking`` (bidding, auction, execution); a bad one is counted."""
    try:
        tasking.on_task(*task_args(msg))
    except (ValueError, TypeError, AttributeError) as err:
        drops.drop('task: %s' % err)
