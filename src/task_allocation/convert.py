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


def consensus_msg(m):
    """A task_allocation.cbba.Message -> adaptive_autonomy/Consensus."""
    from adaptive_autonomy.msg import Consensus
    tasks = sorted(m.winners)
    agents = sorted(m.times)
    return Consensus(sender=m.sender, stamp=stamp(m.stamp), tasks=tasks, bids=[m.bids[t] for t in tasks],
                     winners=[m.winners[t] or '' for t in tasks], done=sorted(m.done),
                     agents=agents, times=[stamp(m.times[a]) for a in agents])


def consensus_record(msg):
    """adaptive_autonomy/Consensus -> task_allocation.cbba.Message; ValueError if the lists do not
    pair up or a task is listed twice (the rest is cbba.check_message's)."""
    from task_allocation.cbba import BAD_LENGTHS, DUPLICATE_TASK, Message
    tasks, bids, winners = list(msg.tasks), list(msg.bids), list(msg.winners)
    agents, times = list(msg.agents), list(msg.times)
    if len(tasks) != len(bids) or len(tasks) != len(winners) or len(agents) != len(times):
        raise ValueError(BAD_LENGTHS)
    if len(set(tasks)) != len(tasks) or len(set(agents)) != len(agents):
        raise ValueError(DUPLICATE_TASK)
    return Message(str(msg.sender), float(msg.stamp.to_sec()), {int(t): float(y) for t, y in zip(tasks, bids)},
                   {int(t): (str(w) or None) for t, w in zip(tasks, winners)}, frozenset(int(t) for t in msg.done),
                   {str(a): float(t.to_sec()) for a, t in zip(agents, times)})
