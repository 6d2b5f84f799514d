"""Received ROS messages -> the core's plain records, by duck typing (no ROS import here).

Each function reads the attributes of a Task, TaskStatus or Bid message (``stamp`` needs only a
``to_sec()``), so the nodes share one conversion and unit tests can pass simple stand-ins. They
do not validate: a record still goes through the core's check (tasking.check_task_message via
Tasking.on_task, status.check_status, auction.check_bid). A field of the wrong shape raises
ValueError, TypeError or AttributeError; nodes drop such a message and count it.

``BoundedTasking`` is a ``tasking.Tasking`` that holds at most ``max_tasks`` tasks, so Task
messages from other agents cannot grow an agent's memory without bound.
"""
from task_allocation.auction import Bid
from task_allocation.status import StatusRecord
from task_allocation.tasking import Tasking

TOO_MANY_TASKS = 'too many tasks'


def task_args(msg):
    """Task.msg -> the positional arguments of Tasking.on_task."""
    p = msg.position
    return (int(msg.id), int(msg.parent), [int(c) for c in msg.children], float(msg.weight),
            bool(msg.metatask), (float(p.x), float(p.y), float(p.z)), msg.stamp.to_sec())


def status_record(msg):
    """TaskStatus.msg -> status.StatusRecord."""
    return StatusRecord(int(msg.id), str(msg.status), str(msg.sender), str(msg.owner),
                        float(msg.authority), float(msg.bid), msg.stamp.to_sec())


def bid_record(msg):
    """Bid.msg -> auction.Bid."""
    return Bid(int(msg.id), str(msg.sender), float(msg.bid), int(msg.auction), msg.stamp.to_sec())


class BoundedTasking(Tasking):
    """Tasking with at most `max_tasks` known tasks: a Task message for a new id beyond that
    raises ValueError(TOO_MANY_TASKS); known ids are still updated."""

    def __init__(self, max_tasks):
        super().__init__()
        self.max_tasks = max_tasks
        self._count = 0

    def on_task(self, task_id, parent, children, weight, metatask, position, stamp):
        new = not self.is_known(task_id)
        if new and self._count >= self.max_tasks:
            raise ValueError(TOO_MANY_TASKS)
        changed = super().on_task(task_id, parent, children, weight, metatask, position, stamp)
        if new and self.is_known(task_id):
            self._count += 1
        return changed
