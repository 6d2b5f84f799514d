"""Message -> record conversion shared by the task-allocation nodes (task_allocation.messages)."""
from types import SimpleNamespace as NS

import pytest

from task_allocation.auction import Bid
from task_allocation.messages import BoundedTasking, TOO_MANY_TASKS, bid_record, status_record, task_args
from task_allocation.status import StatusRecord


class Stamp:
    def __init__(self, t):
        self.t = t

    def to_sec(self):
        return self.t


def test_conversions():
    task = NS(id=10, parent=1, children=[], weight=2.0, metatask=False,
              position=NS(x=1.0, y=2.0, z=-5.0), stamp=Stamp(3.5))
    assert task_args(task) == (10, 1, [], 2.0, False, (1.0, 2.0, -5.0), 3.5)
    status = NS(id=10, status='assigned', sender='BASE', owner='robot1', authority=0.4, bid=0.25,
                stamp=Stamp(4.0))
    assert status_record(status) == StatusRecord(10, 'assigned', 'BASE', 'robot1', 0.4, 0.25, 4.0)
    bid = NS(id=10, sender='robot2', bid=0.5, auction=3, stamp=Stamp(5.0))
    assert bid_record(bid) == Bid(10, 'robot2', 0.5, 3, 5.0)
    with pytest.raises(TypeError):
        task_args(NS(id=None, parent=1, children=[], weight=2.0, metatask=False,
                     position=NS(x=1.0, y=2.0, z=-5.0), stamp=Stamp(3.5)))


def test_bounded_tasking():
    t = BoundedTasking(2)
    t.on_task(0, 0, [1], 1.0, True, None, 0.0)
    with pytest.raises(ValueError):
        t.on_task(5, 0, [], float('nan'), False, (0, 0, 0), 0.0)    # invalid: not counted
    t.on_task(1, 0, [], 1.0, False, (0, 0, 0), 0.0)
    with pytest.raises(ValueError, match=TOO_MANY_TASKS):
        t.on_task(2, 0, [], 1.0, False, (0, 0, 0), 0.0)
    assert t.on_task(1, 0, [], 3.0, False, (0, 0, 0), 1.0)           # known: updated
