"""The auction node's core (task_allocation.auctioneer.Auctioneer, thesis B.2.6)."""
import pytest

from task_allocation.auction import Bid
from task_allocation.auctioneer import Auctioneer
from task_allocation.status import ASSIGNED, COMPLETED, RELEASED, StatusRecord


def auctioneer(**kw):
    a = Auctioneer('robot1', **kw)
    a.tasking.on_task(0, 0, [10, 11, 12], 1.0, True, None, 0.0)
    for t in (10, 11, 12):
        a.tasking.on_task(t, 0, [], 1.0, False, (float(t), 0.0, 0.0), 0.0)
    return a


def bid(task, bidder, value, round_number=0, stamp=1.0):
    return Bid(task, bidder, value, round_number, stamp)


def test_decide_gives_each_market_task_to_its_best_bid():
    a = auctioneer()
    for b in (bid(10, 'robot1', 0.5), bid(10, 'robot2', 0.7), bid(11, 'robot3', 0.2),
              bid(11, 'robot2', 0.2), bid(12, 'robot2', 0.9, round_number=1)):
        a.on_bid(b)
    winners = a.decide(0)
    # 10: highest bid; 11: tie 0.2 / 0.2 -> robot2 sorts before robot3; 12: bid of another round.
    assert {t: w.bidder for t, w in winners.items()} == {10: 'robot2', 11: 'robot2'}
    assert winners[10].value == 0.7


def test_assigned_or_completed_tasks_are_not_decided_again():
    a = auctioneer()
    a.on_bid(bid(10, 'robot2', 0.7))
    a.on_bid(bid(11, 'robot2', 0.7))
    a.on_status(StatusRecord(10, ASSIGNED, 'BASE', 'robot3', 0.5, 0.9, 0.5))
    a.on_status(StatusRecord(11, COMPLETED, 'robot3', 'robot3', 0.0, 0.0, 0.5))
    assert a.decide(0) == {}
    a.on_status(StatusRecord(10, RELEASED, 'robot3', 'robot3', 0.0, 0.0, 0.6))
    assert list(a.decide(0)) == [10]


def test_relay_queue_keeps_only_bids_that_can_win_and_drops_stale_rounds():
    a = auctioneer(max_outbox=3)
    assert a.on_bid(bid(10, 'robot2', 0.7))
    assert not a.on_bid(bid(10, 'robot3', 0.5))          # cannot win against 0.7
    assert not a.on_bid(bid(10, 'robot2', 0.7))          # a repeat
    assert a.on_bid(bid(11, 'robot3', 0.5, round_number=1))
    assert a.next_relay(1).task == 11                    # round-0 bid is stale by round 1
    assert a.next_relay(1) is None
    for t in (10, 11, 12):
        a.on_bid(bid(t, 'robot3', 0.9, round_number=2, stamp=2.0))
    a.on_bid(bid(12, 'robot2', 1.0, round_number=2, stamp=2.0))
    # The queue holds 3: the oldest (10) went.
    assert [a.next_relay(2).task for _ in range(3)] == [11, 12, 12]


def test_reauction_query_for_own_tasks_once_per_better_bid():
    a = auctioneer()
    a.on_status(StatusRecord(10, ASSIGNED, 'BASE', 'robot1', 0.5, 0.3, 0.5))
    assert not a.reauction_query(bid(11, 'robot2', 0.9))      # not ours
    assert not a.reauction_query(bid(10, 'robot1', 0.9))      # our own bid
    assert a.reauction_query(bid(10, 'robot2', 0.4))
    assert not a.reauction_query(bid(10, 'robot3', 0.4))      # not better than checked
    assert a.reauction_query(bid(10, 'robot3', 0.6))
    assert a.reauction_query(bid(10, 'robot3', 0.4, round_number=1))   # a new round
    a.on_status(StatusRecord(10, COMPLETED, 'robot1', 'robot1', 0.0, 0.0, 0.9))
    assert not a.reauction_query(bid(10, 'robot2', 5.0, round_number=2))


def test_bad_bid_raises():
    a = auctioneer()
    with pytest.raises(ValueError, match='empty bidder'):
        a.on_bid(bid(10, '', 0.5))
    with pytest.raises(ValueError, match='bid not finite'):
        a.on_bid(bid(10, 'robot2', float('nan')))
