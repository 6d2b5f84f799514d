"""Task, TaskStatus, Bid and Conflict messages <-> core records (task_allocation.convert), and
task_allocation.messages.BoundedTasking."""
import os
from types import SimpleNamespace as NS

import pytest

from task_allocation import convert
from task_allocation.auction import Bid
from task_allocation.convert import bid_record, status_record, task_args
from task_allocation.messages import BoundedTasking, TOO_MANY_TASKS
from task_allocation.mission import load_mission
from task_allocation.status import StatusRecord
from unit import REPO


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
    with pytest.raises(TypeError, match='NoneType'):   # int(None): a field the message lacks
        task_args(NS(id=None, parent=1, children=[], weight=2.0, metatask=False,
                     position=NS(x=1.0, y=2.0, z=-5.0), stamp=Stamp(3.5)))


def test_bounded_tasking():
    t = BoundedTasking(2)
    t.on_task(0, 0, [1], 1.0, True, None, 0.0)
    with pytest.raises(ValueError, match='weight not finite and > 0'):
        t.on_task(5, 0, [], float('nan'), False, (0, 0, 0), 0.0)    # invalid: not counted
    t.on_task(1, 0, [], 1.0, False, (0, 0, 0), 0.0)
    with pytest.raises(ValueError, match=TOO_MANY_TASKS):
        t.on_task(2, 0, [], 1.0, False, (0, 0, 0), 0.0)
    assert t.on_task(1, 0, [], 3.0, False, (0, 0, 0), 1.0)           # known: updated


def test_records_survive_a_round_trip_through_messages():
    status = StatusRecord(10, 'assigned', 'BASE', 'robot1', 0.4, 0.25, 4.5)
    assert convert.status_record(convert.status_msg(status)) == status
    bid = Bid(10, 'robot2', 0.5, 3, 5.25)
    assert convert.bid_record(convert.bid_msg(bid)) == bid
    c = NS(stamp=6.0, agent='robot3', task=10, winner_owner='robot2', winner_decider='robot2',
           winner_authority=0.4, winner_bid=0.6, loser_owner='robot1', loser_decider='robot1',
           loser_authority=0.2, loser_bid=0.5, winner_stamp=4.0, loser_stamp=3.0)
    m = convert.conflict_msg(c)
    assert (m.winner_stamp.to_sec(), m.loser_stamp.to_sec(), m.stamp.to_sec()) == (4.0, 3.0, 6.0)


def test_a_mission_task_becomes_a_task_message():
    tree = load_mission(os.path.join(REPO, 'config', 'missions', 'small.yaml'))
    root = convert.task_msg('BASE', tree.tasks[0], 2.0)
    assert (root.id, root.parent, list(root.children), root.metatask) == (0, 0, [1, 2], True)
    leaf = convert.task_args(convert.task_msg('BASE', tree.tasks[10], 2.0))
    assert leaf == (10, 1, [], 1.0, False, (8.0, 0.0, -5.0), 2.0)
