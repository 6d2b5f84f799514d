"""Issue 13, option 4 (thesis 9.3): BASE's pre-assignment (seed_plan) and the finish-time bids it
needs (bid_rule finish_time); also the numbers of the stale-claim wrong winner that finish times
remove (report3_13)."""
import itertools
import math

import pytest
from geometry_msgs.msg import Point
from std_msgs.msg import String

import rospy
from adaptive_autonomy.msg import StateRelay
from task_allocation.convert import task_msg
from task_allocation import routing
from task_allocation.auction import Bid
from task_allocation.auctioneer import Auctioneer
from task_allocation.authority import DecisionTable
from task_allocation.bidding import Bidder
from task_allocation.mission import load_mission
from task_allocation.status import ASSIGNED, StatusRecord
from unit.nodectx import SMALL, make

ROBOTS = ['robot1', 'robot2', 'robot3']


def _view(points):
    return {t: (p, 1.0) for t, p in points.items()}


def test_seed_allocation_balances_the_longest_route_on_a_line():
    """Two robots at x = 0 and x = 100, tasks every 10 m between: min-max insertion splits the line
    in the middle, each robot takes the half on its side, and every task is given exactly once."""
    positions = {'robot1': (0.0, 0.0, 0.0), 'robot2': (100.0, 0.0, 0.0)}
    tasks = _view({i: (10.0 * i, 0.0, 0.0) for i in range(1, 10)})
    out = routing.seed_allocation(positions, {}, tasks)
    owner = {t: r for t, r, _ in out}
    assert sorted(owner) == sorted(tasks)
    assert {t for t, r in owner.items() if r == 'robot1'} == {1, 2, 3, 4, 5}
    assert {t for t, r in owner.items() if r == 'robot2'} == {6, 7, 8, 9}
    # the reported length is the robot's route after each step (never shrinking)
    last = {}
    for _, robot, length in out:
        assert length >= last.get(robot, 0.0) - 1e-9
        last[robot] = length
    assert last == {'robot1': pytest.approx(50.0), 'robot2': pytest.approx(40.0)}


def test_seed_allocation_is_never_worse_than_twice_the_best_split_on_small_cases():
    """Random 3-robot, 6-task cases against brute force over every assignment (routes brute force
    too): the seeded makespan stays within 2x the optimum, and keeps what robots already have."""
    import random
    rnd = random.Random(4)
    for _ in range(15):
        positions = {r: (rnd.uniform(-20, 20), rnd.uniform(-20, 20), -5.0) for r in ROBOTS}
        tasks = _view({i: (rnd.uniform(-50, 50), rnd.uniform(-50, 50), -5.0) for i in range(6)})

        def best_route(robot, ids):
            return min((routing.route_length(positions[robot], tasks, p) for p in itertools.permutations(ids)),
                       default=0.0)
        best = min(max(best_route(r, [t for t, a in zip(tasks, assign) if a == r]) for r in ROBOTS)
                   for assign in itertools.product(ROBOTS, repeat=len(tasks)))
        out = routing.seed_allocation(positions, {}, tasks)
        makespan = max(length for _, _, length in out)
        assert best - 1e-9 <= makespan <= 2.0 * best
    held = {'robot1': _view({50: (1.0, 0.0, -5.0)})}
    out = routing.seed_allocation({'robot1': (0.0, 0.0, -5.0)}, held, _view({51: (2.0, 0.0, -5.0)}))
    assert out == [(51, 'robot1', pytest.approx(math.dist((0, 0, -5), (2, 0, -5))))]


def test_finish_time_bids_by_hand():
    """Robot at the origin owning task 10 at (4, 0, 0); task 11 at (0, 2, 0) costs 2 + sqrt(20) m of
    route; at 0.5 m/s and t = 100 s the bid is -(100 + 2 * (2 + sqrt(20)))."""
    b = Bidder('robot1', bid_rule='finish_time', speed=0.5)
    b.tasking.on_task(0, 0, [1], 1.0, True, None, 0.0)
    b.tasking.on_task(1, 0, [10, 11], 2.0, True, None, 0.0)
    b.tasking.on_task(10, 1, [], 1.0, False, (4.0, 0.0, 0.0), 0.0)
    b.tasking.on_task(11, 1, [], 1.0, False, (0.0, 2.0, 0.0), 0.0)
    b.on_status(StatusRecord(10, ASSIGNED, 'BASE', 'robot1', 0.5, -1.0, 1.0))
    assert b.bids(0, (0.0, 0.0, 0.0), 100.0) == [(11, pytest.approx(-(100.0 + 2.0 * (2.0 + math.sqrt(20.0)))))]
    assert b.cost_to_sell(10, (0.0, 0.0, 0.0), 100.0) == pytest.approx(-(100.0 + 8.0))
    assert b.cost_to_sell(11, (0.0, 0.0, 0.0), 100.0) == routing.NOT_OWNED
    assert b.plan((0.0, 0.0, 0.0))[0] == [10]
    assert routing.finish_bid(10.0, 4.0, 0.5) == pytest.approx(-24.0)


def test_finish_times_keep_an_early_claim_that_route_lengths_gave_to_a_late_one():
    """Test 2 seed 4, task 302 (preset with makespan bids): robot2 claimed it at 44 s with a route
    of 57.6 m and completed it at 140 s; robot3, which never heard of that, claimed it at 179 s
    with a route of 52.0 m. Route lengths rank the late claim first (a conflict at BASE, and a wrong
    winner by 8.4's counting when robot2's completion arrives); finish times (0.5 m/s) do not:
    44 + 115.3 = 159.3 s against 179 + 104.0 = 283.0 s."""
    for rule, bid2, bid3, owner in (('makespan', -57.626, -52.011, 'robot3'),
                                    ('finish_time', routing.finish_bid(57.626, 44.0, 0.5),
                                     routing.finish_bid(52.011, 179.0, 0.5), 'robot2')):
        table = DecisionTable('BASE', rule='bid')
        table.propose(302, 'robot2', 'robot2', 0.04, bid2, 44.0)
        table.propose(302, 'robot3', 'robot3', 0.20, bid3, 179.0)
        assert table.owner(302) == owner, rule


def _base(seed_plan=10.0):
    auc = Auctioneer('BASE', award='self_claim', base='BASE', peers=ROBOTS, seed_plan=seed_plan)
    auc.tasking.market = lambda: _view({10: (1.0, 0.0, -5.0), 11: (40.0, 0.0, -5.0), 12: (0.0, 40.0, -5.0)})
    auc.tasking.assigned_to = lambda robot: {}
    return auc


def test_base_seeds_only_while_it_holds_a_fresh_state_of_every_robot():
    def bid_of(length, now):
        return routing.finish_bid(length, now, 0.5)
    auc = _base()
    auc.robot_state('robot1', (0.0, 0.0, -5.0), 1.0)
    auc.robot_state('robot2', (40.0, 0.0, -5.0), 1.0)
    assert auc.seed(4.0, bid_of) == {}                         # robot3 never heard
    auc.robot_state('robot3', (0.0, 40.0, -5.0), 2.0)
    auc.robot_state('robot3', (9.0, 9.0, -5.0), 1.5)           # older state: ignored
    seeds = auc.seed(4.0, bid_of)
    assert {t: r for t, (r, _) in seeds.items()} == {10: 'robot1', 11: 'robot2', 12: 'robot3'}
    assert seeds[10][1] == pytest.approx(-(4.0 + 1.0 / 0.5))
    assert auc.seed(12.0, bid_of) == {}                        # robot1/2's states are 11 s old
    assert _base(seed_plan=0.0).seed(4.0, bid_of) == {}
    robot = Auctioneer('robot1', award='self_claim', base='BASE', peers=ROBOTS, seed_plan=10.0)
    for r in ROBOTS:
        robot.robot_state(r, (0.0, 0.0, -5.0), 1.0)
    robot.tasking.market = lambda: _view({10: (1.0, 0.0, -5.0)})
    assert robot.seed(4.0, bid_of) == {}                       # only BASE seeds


def test_with_seed_plan_a_robot_claims_a_task_only_after_it_waited_on_the_market():
    auc = Auctioneer('robot1', award='self_claim', base='BASE', peers=ROBOTS, seed_plan=10.0)
    auc.tasking.market = lambda: _view({10: (1.0, 0.0, -5.0)})
    for rnd, t in ((0, 4.0), (1, 9.0), (2, 14.0)):
        auc.book.add(Bid(10, 'robot1', -5.0, rnd, t))
    assert auc.decide(0, 4.0) == {}        # first seen on the market at 4 s
    assert auc.decide(1, 9.0) == {}
    assert list(auc.decide(2, 14.0)) == [10]
    # Decided, off the market, then released at 40 s: back on the market it is claimed at once.
    auc.tasking.market = lambda: {}
    assert auc.decide(3, 19.0) == {}
    auc.tasking.market = lambda: _view({10: (1.0, 0.0, -5.0)})
    auc.book.add(Bid(10, 'robot1', -6.0, 8, 40.0))
    assert list(auc.decide(8, 40.0)) == [10]
    plain = Auctioneer('robot1', award='self_claim', base='BASE', peers=ROBOTS)
    plain.tasking.market = lambda: _view({10: (1.0, 0.0, -5.0)})
    plain.book.add(Bid(10, 'robot1', -5.0, 0, 4.0))
    assert list(plain.decide(0, 4.0)) == [10]


def test_seed_wait_sets_the_wait_apart_from_the_freshness_of_seeding():
    auc = Auctioneer('robot1', award='self_claim', base='BASE', peers=ROBOTS, seed_plan=10.0, seed_wait=20.0)
    auc.tasking.market = lambda: _view({10: (1.0, 0.0, -5.0)})
    for rnd, t in ((0, 4.0), (2, 14.0), (4, 24.0)):
        auc.book.add(Bid(10, 'robot1', -5.0, rnd, t))
    assert auc.decide(0, 4.0) == {} and auc.decide(2, 14.0) == {}     # 10 s would have claimed here
    assert list(auc.decide(4, 24.0)) == [10]


def _state(robot, x, y, t):
    return StateRelay(sender=robot, id=robot, stamp=rospy.Time.from_sec(t), battery=100,
                      pos=Point(x, y, -5.0), task=-1)


def test_base_auction_node_seeds_the_market_as_finish_time_suggestions():
    """The auction node of BASE with seed_plan: once it has a state of every robot, the auction
    phase sends one `assigned` suggestion per market task, decided by BASE, whose bid is the owner's
    finish time; without a state of every robot, or with the option off, nothing."""
    tree = load_mission(SMALL)
    overlay = {'/scenario/mode': 'improved', '/scenario/improved/seed_plan': 10.0,
               '/scenario/improved/award': 'self_claim', '/scenario/improved/bid_rule': 'finish_time'}
    ctx, _ = make('auction', agent='BASE', params=overlay)
    for task in tree.tasks.values():
        ctx.deliver('task', task_msg('BASE', task, 0.0))
    ctx.set_time(1.0)
    for i, robot in enumerate(ROBOTS[:2]):
        ctx.deliver('states', _state(robot, 0.0, 3.0 * i, 1.0))
    ctx.deliver('/Biddingstate', String(data='auction 0'))
    assert ctx.published('suggestion') == []
    ctx.deliver('states', _state('robot3', 0.0, 6.0, 1.0))
    ctx.deliver('/Biddingstate', String(data='auction 0'))
    seeds = ctx.published('suggestion')
    simple = sorted(t for t in tree.simple_tasks())
    assert sorted(m.id for m in seeds) == simple
    assert all(m.status == ASSIGNED and m.sender == 'BASE' and m.owner in ROBOTS for m in seeds)
    assert all(m.bid < -1.0 for m in seeds)                  # -(now + length / speed), now = 1 s
    off, _ = make('auction', agent='BASE')
    assert 'states' not in off.subscriptions
