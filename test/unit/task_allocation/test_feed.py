"""The taskfeed node's core (task_allocation.feed.TaskFeed, thesis 7.5, 7.6)."""
import pytest

from swarm_runtime.params import ParamError
from task_allocation.feed import TaskFeed
from task_allocation.mission import MissionError, load_mission

MISSION = {'name': 't', 'root': 0, 'tasks': [
    {'id': 0, 'weight': 1.0, 'children': [1, 2]},
    {'id': 1, 'weight': 2.0, 'children': [10, 11, 12]},
    {'id': 2, 'weight': 1.0, 'children': [20, 3]},
    {'id': 3, 'weight': 1.0, 'children': [30]},
    {'id': 10, 'weight': 1.0, 'position': [1, 0, -5]},
    {'id': 11, 'weight': 1.0, 'position': [2, 0, -5]},
    {'id': 12, 'weight': 1.0, 'position': [3, 0, -5]},
    {'id': 20, 'weight': 1.0, 'position': [4, 0, -5]},
    {'id': 30, 'weight': 1.0, 'position': [5, 0, -5]},
]}


def feed(per_round=1):
    return TaskFeed(load_mission(MISSION), per_round)


def test_release_one_simple_task_per_meta_task_per_round():
    f = feed()
    assert f.release_round(0, 0.0) == [0, 1, 2, 3, 10, 20, 30]
    assert f.release_round(0, 1.0) == []
    assert f.release_round(1, 20.0) == [11]
    # A missed round still counts: rounds 2 and 3 at once (3 has nothing left).
    assert f.release_round(3, 60.0) == [12]
    assert f.stamp(11) == 20.0 and f.stamp(0) == 0.0


def test_release_everything_at_once():
    f = feed(per_round=0)
    assert sorted(f.release_round(0, 0.0)) == [0, 1, 2, 3, 10, 11, 12, 20, 30]


def test_bad_per_round():
    with pytest.raises(ParamError, match=r'^parameter per_round: invalid value -1 \(must be >= 0\)'):
        TaskFeed(load_mission(MISSION), -1)


def test_broadcast_new_first_then_round_robin_of_what_still_matters():
    f = feed(per_round=0)
    assert f.next_broadcast() is None                 # nothing released yet
    f.release_round(0, 0.0)
    first = [f.next_broadcast() for _ in range(9)]
    assert first == [0, 1, 2, 3, 10, 11, 12, 20, 30]
    for t in (10, 11, 12, 20, 30):
        f.mark_assigned(t)                            # nothing open: the full cycle only
    assert [f.next_broadcast() for _ in range(2)] == [0, 1]
    for t in (10, 11, 12, 30):
        f.mark_completed(t)
    # Meta 1 and 3 have nothing left to do; 20 and its ancestors 2 and 0 still matter.
    assert [f.next_broadcast() for _ in range(4)] == [2, 20, 0, 2]
    f.mark_completed(20)
    assert f.next_broadcast() is None and f.done()


def test_open_tasks_every_second_broadcast():
    f = feed(per_round=0)
    f.release_round(0, 0.0)
    for _ in range(9):
        f.next_broadcast()
    for t in (10, 12, 20):
        f.mark_assigned(t)
    assert f.open_tasks() == [11, 30]
    sent = [f.next_broadcast() for _ in range(8)]
    assert sent[1::2] == [11, 30, 11, 30]
    assert sent[0::2] == [0, 1, 2, 3]
    f.mark_released(12)                               # re-auctioned: open again
    f.mark_completed(11)
    assert f.open_tasks() == [12, 30]


def test_add_branch_resends_the_root_and_releases_by_the_same_rule():
    f = feed()
    f.release_round(0, 0.0)
    for _ in range(7):
        f.next_broadcast()                        # the first round's tasks are out
    changed = f.add_branch([{'id': 4, 'weight': 3.0, 'children': [40, 41]},
                            {'id': 40, 'weight': 1.0, 'position': [0, 9, -5]},
                            {'id': 41, 'weight': 1.0, 'position': [0, 8, -5]}], 30.0)
    assert changed == [0, 4]
    assert f.stamp(0) == 30.0 and f.tree.tasks[0].children == (1, 2, 4)
    assert f.next_broadcast() == 0 and f.next_broadcast() == 4
    assert f.release_round(1, 40.0) == [11, 40]
    assert f.tree.effective_value(40) == 3.0
    with pytest.raises(MissionError, match='task 10: duplicate id'):
        f.add_branch([{'id': 10, 'weight': 1.0, 'position': [0, 0, -5]}], 50.0)
    assert 10 in f.tree.tasks and f.tree.tasks[0].children == (1, 2, 4)


def test_has_unsent_until_every_new_task_went_out_once():
    f = feed(per_round=0)
    assert not f.has_unsent()
    f.release_round(0, 0.0)
    for _ in range(8):
        f.next_broadcast()
        assert f.has_unsent()
    f.next_broadcast()
    assert not f.has_unsent()
    f.add_branch([{'id': 40, 'weight': 1.0, 'position': [6, 0, -5]}], 5.0)   # the root changed
    assert f.has_unsent()
