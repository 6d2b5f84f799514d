"""Energy-aware bidding (task_allocation.bidding.Bidder with an energy Budget): the bid filter,
the energy margin in the bid, coming home. Hand-computed against swarm_main.world.energy."""
import pytest

from swarm_main.world.energy import WH, Budget, PowerModel
from task_allocation.bidding import Bidder
from task_allocation.status import ASSIGNED, StatusRecord

BASE = (0.0, 0.0, 0.0)
# 1 J per metre at 1 m/s: P = 1 W of hotel load, no drag, so predictions are metres
MODEL = PowerModel(capacity_wh=1.0, drag_coefficient=0.0, hotel_power=1.0)


def bidder(rule='utility', reserve_wh=0.0, error=1.0, rejoin=float('inf')):
    """Tasks 10 at (40, 0, 0) and 11 at (0, 10, 0), effective value 2 each."""
    b = Bidder('robot1', bid_rule=rule, speed=1.0, energy=Budget(MODEL, 1.0, reserve_wh, error), base=BASE,
               home_radius=5.0, rejoin=rejoin)
    b.tasking.on_task(0, 0, [1], 1.0, True, None, 0.0)
    b.tasking.on_task(1, 0, [10, 11], 2.0, True, None, 0.0)
    b.tasking.on_task(10, 1, [], 1.0, False, (40.0, 0.0, 0.0), 0.0)
    b.tasking.on_task(11, 1, [], 1.0, False, (0.0, 10.0, 0.0), 0.0)
    return b


def test_no_bids_before_the_energy_is_known():
    assert bidder().bids(0, BASE) == []


def test_filter_drops_tasks_whose_way_back_does_not_fit():
    """Task 10: 40 m out + 40 m back = 80 J; task 11: 20 J. With 50 J only 11 fits."""
    b = bidder()
    b.on_energy(50.0)
    bids = dict(b.bids(0, BASE))
    assert list(bids) == [11]
    # utility bid x margin: (2 / 10) x (50 - 20) / 50
    assert bids[11] == pytest.approx(0.2 * 0.6)


def test_reserve_and_estimate_error_move_the_limit():
    b = bidder(reserve_wh=30.0 / WH)          # 30 J reserve: 11 needs 20 + 30 > 49
    b.on_energy(49.0)
    assert b.bids(0, BASE) == []
    low = bidder(error=0.5)                  # predicts half: 10 looks like 40 J
    low.on_energy(50.0)
    assert sorted(dict(low.bids(0, BASE))) == [10, 11]
    high = bidder(error=3.0)                 # 11 looks like 60 J
    high.on_energy(50.0)
    assert high.bids(0, BASE) == []


def test_finish_time_bid_stretches_the_route_by_the_margin():
    b = bidder(rule='finish_time')
    b.on_energy(100.0)
    bids = dict(b.bids(0, BASE, now=5.0))
    # 11: route 10 m at 1 m/s, margin (100 - 20) / 100: -(5 + 10 / 0.8); 10: 80 J, margin 0.2
    assert bids[11] == pytest.approx(-(5.0 + 10.0 / 0.8))
    assert bids[10] == pytest.approx(-(5.0 + 40.0 / 0.2))


def test_the_filter_counts_the_tasks_already_held():
    b = bidder(rule='makespan')
    b.on_status(StatusRecord(10, ASSIGNED, 'BASE', 'robot1', 0.5, 1.0, 1.0))
    b.on_energy(85.0)        # holding 10 (80 J); adding 11: 40 + ~41.2 + 10 > 85
    assert b.bids(0, BASE) == []


def test_coming_home_releases_own_tasks_and_stops_bidding():
    b = bidder(rule='makespan', rejoin=0.9 * WH)
    b.on_status(StatusRecord(10, ASSIGNED, 'BASE', 'robot1', 0.5, 1.0, 1.0))
    here = (30.0, 0.0, 0.0)
    b.on_energy(31.0)
    assert not b.update_home(here) and b.to_release() == []
    b.on_energy(30.0)        # the way home is 30 J
    assert b.update_home(here) and b.homing
    assert b.to_release() == [10]
    b.on_energy(0.95 * WH)        # recharged above rejoin (0.9 Wh)
    assert b.bids(0, here) == []             # homing: no bids at all
    assert not b.update_home(here)           # not back yet
    assert b.update_home((1.0, 0.0, 0.0)) and not b.homing


def test_without_the_option_the_bids_are_the_thesis():
    b = Bidder('robot1')
    b.tasking.on_task(0, 0, [1], 1.0, True, None, 0.0)
    b.tasking.on_task(1, 0, [10], 2.0, True, None, 0.0)
    b.tasking.on_task(10, 1, [], 1.0, False, (4.0, 0.0, 0.0), 0.0)
    assert b.bids(0, BASE) == [(10, pytest.approx(0.5))]
    assert not b.update_home(BASE) and b.to_release() == []
