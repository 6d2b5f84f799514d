"""Issue 13's options (beyond the thesis): the total order of arbitration, continuous trust, the
release of every task at once, makespan (insertion) bids, self-claiming auctions, and the mode
overlay that the `mode:=improved` preset uses."""
import itertools
import math
import random

import pytest

from pagerank_trust.trust_table import TrustTable
from swarm_runtime import options as modes
from swarm_runtime.fake_runtime import FakeContext
from swarm_runtime.params import ParamError
from task_allocation import routing
from task_allocation.arbitration import Arbiter
from task_allocation.auction import Bid
from task_allocation.auctioneer import Auctioneer
from task_allocation.authority import Decision, DecisionTable, order_key
from task_allocation.bidding import Bidder
from task_allocation.feed import TaskFeed
from task_allocation.mission import load_mission
from task_allocation.status import ASSIGNED, StatusRecord
from unit import REPO

ROBOTS = ['robot1', 'robot2', 'robot3']
DECIDERS = ['BASE'] + ROBOTS

def _random_decisions(rnd, n):
    """n distinct decisions from small value sets, so that equal bids and equal authorities occur."""
    pool = set()
    while len(pool) < n:
        pool.add(Decision(rnd.choice(ROBOTS), rnd.choice(DECIDERS), rnd.choice([0.1, 0.25, 0.4]),
                          rnd.choice([-30.0, -12.5, 0.5, 2.0]), rnd.choice([0.0, 5.0, 10.0])))
    return sorted(pool, key=repr)


def test_every_agent_ends_with_the_best_decision_whatever_the_arrival_order():
    """500 random decision sets (seeded), each delivered to every agent in its own random order
    (with repeats): every table holds the same decision, the one with the smallest order_key
    (best bid; authority only on equal bids), and no conflict has its winner below its loser."""
    rnd = random.Random(13)
    for _ in range(500):
        decisions = _random_decisions(rnd, rnd.randint(1, 8))
        best = min(decisions, key=order_key)
        for agent in DECIDERS:
            table = DecisionTable(agent, rule='bid')
            order = decisions + rnd.sample(decisions, rnd.randint(0, len(decisions)))
            rnd.shuffle(order)
            for d in order:
                table.propose(7, d.owner, d.decider, d.authority, d.bid, d.stamp)
            assert table.decision(7) == best
            assert all(c.winner_bid >= c.loser_bid for c in table.conflicts)


def test_the_order_resolves_every_pair_the_same_way():
    """Every pair of distinct decisions: exactly one ranks above the other, the higher bid wins,
    and authority decides only equal bids."""
    rnd = random.Random(7)
    decisions = _random_decisions(rnd, 60)
    for a, b in itertools.combinations(decisions, 2):
        assert (order_key(a) < order_key(b)) != (order_key(b) < order_key(a))
        winner = min((a, b), key=order_key)
        loser = b if winner is a else a
        assert winner.bid >= loser.bid
        if winner.bid == loser.bid:
            assert winner.authority >= loser.authority


def test_bid_rule_ignores_pagerank_where_bids_differ_and_authority_rule_does_not():
    thesis, bid = DecisionTable('robot3'), DecisionTable('robot3', rule='bid')
    for table in (thesis, bid):
        table.propose(1, 'robot1', 'robot1', 0.2, 5.0, 1.0)
        table.propose(1, 'robot2', 'robot2', 0.3, 3.0, 2.0)   # higher PageRank, worse bid
    assert thesis.owner(1) == 'robot2'
    assert bid.owner(1) == 'robot1' and bid.conflicts == []


def test_bid_rule_through_the_arbiter_no_refresh_to_a_worse_bid():
    arb = Arbiter('robot1', rule='bid')
    arb.receive(StatusRecord(4, ASSIGNED, 'robot2', 'robot2', 0.2, 3.0, 1.0))
    arb.receive(StatusRecord(4, ASSIGNED, 'robot2', 'robot3', 0.2, 1.0, 2.0))   # same decider, worse
    assert arb.owner(4) == 'robot2'
    out = arb.receive(StatusRecord(4, ASSIGNED, 'robot3', 'robot3', 0.1, 4.0, 3.0))
    assert arb.owner(4) == 'robot3'
    assert [(c.winner_bid, c.loser_bid) for c in out.conflicts] == [(4.0, 3.0)]


def test_unknown_rule_is_refused():
    with pytest.raises(ValueError, match="rule must be one of authority, bid, got 'pagerank'"):
        DecisionTable('robot1', rule='pagerank')


# -- option 1: continuous trust

def _tables(fade):
    t = TrustTable('robot1', reward_expiration=30.0, contact_timeout=5.0, contact_fade=fade)
    for agent in ('robot2', 'robot3'):
        for k in range(10):
            t.add_reward(agent, 0.5 + 0.01 * k, k * 1.0)
    t.contact('robot2', 9.0)
    t.contact('robot3', 6.0)
    return t


def test_continuous_trust_equals_the_thesis_in_contact_and_is_continuous_after():
    thesis, fading = _tables(0.0), _tables(10.0)
    step = 0.01
    previous = None
    for i in range(0, 3000):
        now = 9.0 + i * step
        raw_f = fading.raw(now)
        if fading.in_contact('robot2', now) and fading.in_contact('robot3', now):
            assert raw_f == thesis.raw(now)
        if previous is not None:
            for agent in ('robot2', 'robot3'):
                # the only jumps left are rewards expiring (30 s), not the contact timeout
                if not any(abs(now - k - 30.0) <= step for k in range(10)):
                    assert abs(raw_f.get(agent, 0.0) - previous.get(agent, 0.0)) < 0.05
        previous = raw_f
    # the thesis drops robot3 at once after 6 + 5 s; the fading table halves it 5 s later
    assert 'robot3' not in thesis.raw(11.01)
    assert fading.contact_weight('robot3', 16.0) == pytest.approx(0.5)
    assert fading.contact_weight('robot3', 21.0) == 0.0 and 'robot3' not in fading.raw(21.0)


def test_no_fade_is_the_thesis_table_at_every_instant():
    a, b = _tables(0.0), TrustTable('robot1', 30.0, 5.0)
    for agent in ('robot2', 'robot3'):
        for k in range(10):
            b.add_reward(agent, 0.5 + 0.01 * k, k * 1.0)
    b.contact('robot2', 9.0)
    b.contact('robot3', 6.0)
    for i in range(400):
        assert a.table(9.0 + i * 0.1) == b.table(9.0 + i * 0.1)


# -- option 3: release and allocation

def _tree():
    return load_mission({'name': 'm', 'root': 0, 'tasks': [
        {'id': 0, 'weight': 1.0, 'children': [1, 2]},
        {'id': 1, 'weight': 1.0, 'children': [10, 11, 12]},
        {'id': 2, 'weight': 1.0, 'children': [20, 21]},
        {'id': 10, 'weight': 1.0, 'position': [1, 0, -1]}, {'id': 11, 'weight': 1.0, 'position': [2, 0, -1]},
        {'id': 12, 'weight': 1.0, 'position': [3, 0, -1]}, {'id': 20, 'weight': 1.0, 'position': [0, 1, -1]},
        {'id': 21, 'weight': 1.0, 'position': [0, 2, -1]}]})


def test_release_all_releases_every_task_at_the_first_round_and_nothing_later():
    feed = TaskFeed(_tree(), per_round=0)
    assert sorted(feed.release_round(0, 0.0)) == [0, 1, 2, 10, 11, 12, 20, 21]
    assert feed.release_round(5, 100.0) == []
    one = TaskFeed(_tree(), per_round=1)
    assert sorted(one.release_round(0, 0.0)) == [0, 1, 2, 10, 20]


def test_insertion_bid_by_hand():
    here = (0.0, 0.0, 0.0)
    tasks = {1: ((10.0, 0.0, 0.0), 1.0)}
    assert routing.insertion_bid(here, tasks, (2, ((5.0, 0.0, 0.0), 1.0))) == pytest.approx(-10.0)
    assert routing.insertion_bid(here, tasks, (2, ((20.0, 0.0, 0.0), 1.0))) == pytest.approx(-20.0)
    assert routing.insertion_bid(here, {}, (2, ((3.0, 4.0, 0.0), 1.0))) == pytest.approx(-5.0)
    assert routing.makespan_cost_to_sell(here, tasks, 1) == pytest.approx(-10.0)
    assert routing.makespan_cost_to_sell(here, tasks, 9) == routing.NOT_OWNED


def test_route_is_a_permutation_never_worse_than_nearest_neighbour_and_near_optimal():
    rnd = random.Random(3)
    for _ in range(30):
        tasks = {i: ((rnd.uniform(-50, 50), rnd.uniform(-50, 50), -5.0), 1.0) for i in range(6)}
        here = (0.0, 0.0, -5.0)
        order = routing.route(here, tasks)
        assert sorted(order) == sorted(tasks)
        length = routing.route_length(here, tasks, order)
        nn = routing.route_length(here, tasks, routing._nearest_neighbour(here, tasks))
        best = min(routing.route_length(here, tasks, p) for p in itertools.permutations(tasks))
        assert best - 1e-9 <= length <= nn + 1e-9
        assert length <= 1.25 * best


def test_makespan_bidder_places_negative_bids_and_plans_the_route():
    """Tasks 10 at (4, 0, 0), 11 at (0, 2, 0), 12 at (8, 0, 0); 10 is robot1's. Bids are the route
    length with the task inserted, negated: 11 -> 2 + sqrt(20) = 6.47, 12 -> 8; the thesis's
    rule would not place 12's bid the same way (a value, not a length)."""
    b = Bidder('robot1', bid_rule='makespan')
    b.tasking.on_task(0, 0, [1], 1.0, True, None, 0.0)
    b.tasking.on_task(1, 0, [10, 11, 12], 2.0, True, None, 0.0)
    b.tasking.on_task(10, 1, [], 1.0, False, (4.0, 0.0, 0.0), 0.0)
    b.tasking.on_task(11, 1, [], 1.0, False, (0.0, 2.0, 0.0), 0.0)
    b.tasking.on_task(12, 1, [], 1.0, False, (8.0, 0.0, 0.0), 0.0)
    b.on_status(StatusRecord(10, ASSIGNED, 'BASE', 'robot1', 0.5, 1.0, 1.0))
    assert b.bids(0, (0.0, 0.0, 0.0)) == [(11, pytest.approx(-(2.0 + math.sqrt(20.0)))), (12, pytest.approx(-8.0))]
    assert b.plan((0.0, 0.0, 0.0))[0] == [10]
    assert b.cost_to_sell(10, (0.0, 0.0, 0.0)) == pytest.approx(-4.0)
    b.on_status(StatusRecord(12, ASSIGNED, 'BASE', 'robot1', 0.5, 1.0, 1.0))
    b.on_status(StatusRecord(11, ASSIGNED, 'BASE', 'robot1', 0.5, 1.0, 1.0))
    assert b.plan((0.0, 0.0, 0.0))[0] == [11, 10, 12]      # the shortest route, not value/distance


def test_self_claim_awards_one_own_task_per_round():
    auc = Auctioneer('robot1', award='self_claim')
    view = {10: ((0, 0, 0), 1.0), 11: ((1, 0, 0), 1.0), 12: ((2, 0, 0), 1.0)}
    auc.tasking.market = lambda: view
    for task, mine, theirs in ((10, -5.0, -9.0), (11, -4.0, -9.0), (12, -6.0, -1.0)):
        auc.book.add(Bid(task, 'robot1', mine, 3, 1.0))
        auc.book.add(Bid(task, 'robot2', theirs, 3, 1.0))
    out = auc.decide(3)
    assert list(out) == [11] and out[11].bidder == 'robot1'      # best own bid that is best known
    base = Auctioneer('BASE', award='self_claim')
    base.tasking.market = lambda: view
    base.book.add(Bid(10, 'robot1', -5.0, 3, 1.0))
    assert base.decide(3) == {}


def test_one_per_bidder_gives_each_robot_one_task():
    auc = Auctioneer('BASE', award='one_per_bidder')
    view = {10: ((0, 0, 0), 1.0), 11: ((1, 0, 0), 1.0)}
    auc.tasking.market = lambda: view
    auc.book.add(Bid(10, 'robot1', -1.0, 0, 1.0))
    auc.book.add(Bid(11, 'robot1', -2.0, 0, 1.0))
    auc.book.add(Bid(11, 'robot2', -3.0, 0, 1.0))
    out = auc.decide(0)
    assert {t: b.bidder for t, b in out.items()} == {10: 'robot1', 11: 'robot2'}


# -- the mode overlay

def _ctx(params):
    ctx = FakeContext('authority', 'robot1', params)
    return ctx


def test_option_reads_the_private_value_and_the_preset_overrides_it():
    ctx = _ctx({'/robot1/authority/arbitration': 'authority'})
    assert modes.option(ctx, 'arbitration', kind=str) == 'authority'
    ctx = _ctx({'/robot1/authority/arbitration': 'authority', '/scenario/mode': 'improved',
                '/scenario/improved/arbitration': 'bid'})
    assert modes.option(ctx, 'arbitration', kind=str) == 'bid'


def test_a_bad_mode_or_bad_preset_value_is_one_param_error():
    with pytest.raises(ParamError, match='/scenario/mode'):
        modes.option(_ctx({'/robot1/authority/arbitration': 'authority', '/scenario/mode': 'improvd'}),
                     'arbitration', kind=str)
    with pytest.raises(ParamError, match='arbitration'):
        modes.option(_ctx({'/robot1/authority/arbitration': 'authority', '/scenario/mode': 'improved',
                           '/scenario/improved/arbitration': 'best'}), 'arbitration', kind=str,
                     choices=('authority', 'bid'))


def test_improved_yaml_keys_are_options_of_the_faithful_configs():
    from swarm_runtime.fake_runtime import config
    preset = config('improved.yaml')
    faithful = dict(config('mission.yaml'))
    faithful.update(config('trust.yaml'))
    assert set(preset) <= set(faithful)
    assert faithful['arbitration'] == 'authority' and faithful['bid_rule'] == 'utility'
    assert faithful['award'] == 'per_task' and faithful['contact_fade'] == 0.0
    assert math.isclose(faithful['bid_period'], 15.0)


def test_option_files_hold_options_and_reauction_is_the_preset_with_reauction_on():
    import glob
    import os
    from swarm_runtime.fake_runtime import config
    faithful = dict(config('mission.yaml'))
    faithful.update(config('trust.yaml'))
    faithful.update(config('cbba.yaml'))
    faithful.update(config('state_sync.yaml'))   # field timing: relay_threshold, stamps_timeout
    faithful.update(config('energy.yaml'))
    for path in glob.glob(os.path.join(REPO, 'config', 'options', '*.yaml')):
        assert set(config(os.path.join('options', os.path.basename(path)))) <= set(faithful), path
    preset = config('improved.yaml')
    assert preset['reauction'] is False
    assert config('options/reauction.yaml') == dict(preset, reauction=True)


# -- option 6: battery as a second reward source

def test_battery_rewards_follow_the_newest_level_and_skip_base():
    from pagerank_trust.battery import BatteryRewards
    b = BatteryRewards(2.0, 'BASE')
    b.on_state('robot2', 10.0, 50)
    b.on_state('robot2', 5.0, 100)          # older state: ignored
    b.on_state('robot3', 1.0, 130)          # clamped to 100 %
    b.on_state('BASE', 1.0, 100)
    assert b.rewards() == {'robot2': pytest.approx(1.0), 'robot3': pytest.approx(2.0)}
    assert BatteryRewards(0.0).rewards() == {}


def test_trust_node_turns_battery_levels_into_rewards_on_reward():
    """With ~battery_reward > 0 the trust node publishes each robot's battery reward on `reward`
    once a trust period; a robot with a low battery ends with less trust than a full one."""
    from unit.nodectx import make
    from adaptive_autonomy.msg import StateRelay
    from pagerank_trust.convert import idval_array
    import rospy
    ctx, node = make('trust', private={'battery_reward': 1.0}, loopback=True)
    for robot, level in (('robot2', 10), ('robot3', 100)):
        ctx.deliver('in/TrustTable', idval_array(robot, {}))
        ctx.deliver('states', StateRelay(sender=robot, id=robot, stamp=rospy.Time(0.5), battery=level))
    ctx.advance(2.0)
    rewards = {m.id: m.value for m in ctx.published('reward')}
    assert rewards == {'robot2': pytest.approx(0.1), 'robot3': pytest.approx(1.0)}
    table = {e.id: e.value for e in ctx.published('TrustTable')[-1].data}
    assert table['robot3'] > table['robot2'] > 0
    off_ctx, _ = make('trust')
    assert 'states' not in off_ctx.subscriptions and off_ctx.published('reward') == []


# -- option 5 and the other award rules

def test_claim_contact_an_isolated_robot_claims_nothing_until_it_hears_every_robot():
    auc = Auctioneer('robot1', award='self_claim', claim_contact=10.0, peers=ROBOTS)
    auc.tasking.market = lambda: {10: ((0, 0, 0), 1.0)}
    auc.book.add(Bid(10, 'robot1', -5.0, 0, 1.0))
    auc.heard('robot2', 0.0)
    assert auc.decide(0, 5.0) == {}                     # robot3 never heard
    auc.heard('robot3', 4.0)
    assert list(auc.decide(0, 5.0)) == [10]
    assert auc.decide(0, 10.5) == {}                    # robot2 last heard 10.5 s ago


def test_base_sequential_only_base_decides():
    view = {10: ((0, 0, 0), 1.0)}
    for agent, expect in (('robot1', {}), ('BASE', {10: 'robot2'})):
        auc = Auctioneer(agent, award='base_sequential', base='BASE')
        auc.tasking.market = lambda: view
        auc.book.add(Bid(10, 'robot2', -5.0, 0, 1.0))
        assert {t: b.bidder for t, b in auc.decide(0).items()} == expect


def test_claim_hold_keeps_a_fresh_claim_out_of_the_plan_only():
    b = Bidder('robot1', bid_rule='makespan', claim_hold=10.0)
    b.tasking.on_task(0, 0, [10], 1.0, True, None, 0.0)
    b.tasking.on_task(10, 0, [], 1.0, False, (4.0, 0.0, 0.0), 0.0)
    b.on_status(StatusRecord(10, ASSIGNED, 'robot1', 'robot1', 0.5, -4.0, 100.0))
    assert b.plan((0.0, 0.0, 0.0), 105.0)[0] == []
    assert b.plan((0.0, 0.0, 0.0), 110.0)[0] == [10]
    assert b.cost_to_sell(10, (0.0, 0.0, 0.0)) == pytest.approx(-4.0)


@pytest.mark.parametrize('argv', [['mode:=improved'], ['mode:=OPTION']])
def test_the_batch_tree_loads_the_preset_as_roslaunch_does(argv):
    """scenario.launch's mode arg and the batch runner's parameter tree agree key by key."""
    import os
    pytest.importorskip('roslaunch.config')
    from unit.swarm_runtime.test_batch_paramtree import live_tree, normalised
    from swarm_runtime import launch_args as scenario_args
    from swarm_runtime.batch.cli import scenario_values
    from swarm_runtime.batch.paramtree import scenario_tree
    argv = [a.replace('OPTION', os.path.join(scenario_args.PACKAGE_DIR, 'config', 'options', 'trust.yaml')) for a in argv]
    live, _ = live_tree(argv)
    tree, _ = scenario_tree(scenario_values(argv))
    mine = tree.flat()
    mine.pop('/scenario/runtime')
    assert normalised(mine) == normalised(live)
    assert any(k.startswith('/scenario/improved/') for k in live)
