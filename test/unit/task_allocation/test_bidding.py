"""The bidding node's core (task_allocation.bidding.Bidder, thesis B.2.5), hand-computed."""
import math

import pytest

from task_allocation.bidding import Bidder
from task_allocation.messages import TOO_MANY_TASKS
from task_allocation.status import ASSIGNED, COMPLETED, RELEASED, StatusRecord

HERE = (0.0, 0.0, 0.0)


def bidder(max_tasks=4096):
    """Root 0 (w 1) -> meta 1 (w 2) -> simple 10 at (4, 0, 0) and 11 at (0, 2, 0), w 1 each:
    effective value 2.0 for both."""
    b = Bidder('robot1', max_tasks=max_tasks)
    b.tasking.on_task(0, 0, [1], 1.0, True, None, 0.0)
    b.tasking.on_task(1, 0, [10, 11], 2.0, True, None, 0.0)
    b.tasking.on_task(10, 1, [], 1.0, False, (4.0, 0.0, 0.0), 0.0)
    b.tasking.on_task(11, 1, [], 1.0, False, (0.0, 2.0, 0.0), 0.0)
    return b


def assign(b, task, owner, stamp=1.0):
    b.on_status(StatusRecord(task, ASSIGNED, 'BASE', owner, 0.5, 1.0, stamp))


def test_first_bids_are_value_over_distance():
    b = bidder()
    assert b.bids(0, HERE) == [(10, pytest.approx(2.0 / 4.0)), (11, pytest.approx(2.0 / 2.0))]
    # One bid per task per round: asking again in the same round gives nothing new.
    assert b.bids(0, HERE) == []
    # A new round bids again.
    assert [t for t, _ in b.bids(1, HERE)] == [10, 11]


def test_bid_is_the_marginal_plan_utility():
    b = bidder()
    assign(b, 11, 'robot1')
    # Plan {11}: 2/2 = 1.0. Plan {10, 11}: 11 first (1.0), then 10 at 2 + sqrt(20) m:
    # 2 / 6.47214 = 0.30902. The bid for 10 is 0.30902.
    (task, value), = b.bids(0, HERE)
    assert task == 10 and value == pytest.approx(2.0 / (2.0 + math.sqrt(20.0)))
    order, utility, utilities = b.plan(HERE)
    assert order == [11] and utility == pytest.approx(1.0)
    # CostToSell of 11 when both are ours: U({10, 11}) - U({10}) = 1.30902 - 0.5.
    assign(b, 10, 'robot1')
    assert b.cost_to_sell(11, HERE) == pytest.approx(1.0 + 2.0 / (2.0 + math.sqrt(20.0)) - 0.5)
    assert b.cost_to_sell(99, HERE) == 0.0
    assert b.plan(HERE)[0] == [11, 10]


def test_assigned_and_completed_tasks_leave_the_market():
    b = bidder()
    assign(b, 10, 'robot2')
    b.on_status(StatusRecord(11, COMPLETED, 'robot3', 'robot3', 0.0, 0.0, 2.0))
    assert b.bids(0, HERE) == []
    b.on_status(StatusRecord(10, RELEASED, 'robot2', 'robot2', 0.0, 0.0, 3.0))
    assert [t for t, _ in b.bids(1, HERE)] == [10]


def test_non_positive_bids_are_not_placed():
    """The case of test_planning.test_bid_can_be_negative: three own tasks at (10, 0, 0), value
    10 each (U = 3); task 9 at (0, -5, 0), value 5.1, would go first and lengthen every other
    trip: U = 1.02 + 3 * 10 / (5 + sqrt(125)) = 2.8741 < 3, a bid of -0.1259: not placed."""
    b = Bidder('robot1')
    b.tasking.on_task(0, 0, [1, 2, 3, 9], 1.0, True, None, 0.0)
    for t in (1, 2, 3):
        b.tasking.on_task(t, 0, [], 10.0, False, (10.0, 0.0, 0.0), 0.0)
        assign(b, t, 'robot1')
    b.tasking.on_task(9, 0, [], 5.1, False, (0.0, -5.0, 0.0), 0.0)
    assert list(b.tasking.market()) == [9]
    assert b.bids(0, HERE) == []


def test_challenge_once_after_losing_a_task():
    b = bidder()
    assign(b, 10, 'robot1')
    b.bids(0, HERE)                               # round 0 bids (11 only)
    # Authority took 10 away: robot2 won the conflict.
    assign(b, 10, 'robot2', stamp=2.0)
    b.on_conflict(10, 'robot2', 'robot1')
    b.on_conflict(11, 'robot3', 'robot2')         # not our loss: no challenge
    bids = b.bids(1, HERE)
    assert (10, pytest.approx(0.5)) in bids and [t for t, _ in bids] == [11, 10]
    assert b.bids(2, HERE) == [(11, pytest.approx(1.0))]     # exactly one challenge
    # A challenge for a task that came back or got completed is dropped.
    assign(b, 11, 'robot2', stamp=3.0)
    b.on_conflict(11, 'robot2', 'robot1')
    b.on_status(StatusRecord(11, COMPLETED, 'robot2', 'robot2', 0.0, 0.0, 4.0))
    assert b.bids(3, HERE) == []


def test_known_tasks_are_bounded():
    b = bidder(max_tasks=4)
    with pytest.raises(ValueError, match=TOO_MANY_TASKS):
        b.tasking.on_task(12, 1, [], 1.0, False, (1.0, 1.0, 0.0), 0.0)
    assert b.tasking.on_task(11, 1, [], 1.0, False, (0.0, 3.0, 0.0), 1.0)   # known id: updated
